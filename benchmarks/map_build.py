# SPDX-License-Identifier: Apache-2.0
"""Map-build benchmark: `agronav_plan map CLOUD -o DIR --json` on ~1 M and ~10 M point clouds.

Generates the synthetic orchards "default" (~1.1 M points) and "large" (~11 M points), then runs
the map command repeatedly, each run in a fresh child process, and reports the median wall time,
the median time per stage and the peak RSS. The same-run baseline is `agronav_plan info CLOUD`,
which parses the whole file through PCL (the least any map build must do), so the ratio
map / baseline is comparable across machines.

    python benchmarks/map_build.py [--exe build/agronav_plan] [--runs-1m 5] [--runs-10m 3]
                                   [--work DIR] [--json results.json]

Targets on a 2-core machine: 1 M points <= 2 s, 10 M <= 15 s, peak RSS <= 2 GB at 10 M.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]

# A child that runs one command and prints its own children's peak RSS: one fresh process per
# measurement, so that RUSAGE_CHILDREN holds exactly that run.
_RSS_WRAPPER = (
    "import resource, subprocess, sys, time\n"
    "t0 = time.perf_counter()\n"
    "p = subprocess.run(sys.argv[1:], stdout=subprocess.PIPE, stderr=subprocess.PIPE)\n"
    "wall = time.perf_counter() - t0\n"
    "rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss\n"
    "sys.stderr.write(p.stderr.decode())\n"
    "sys.stdout.write(p.stdout.decode())\n"
    "sys.stdout.write('\\n@@ %d %.6f %d\\n' % (p.returncode, wall, rss))\n"
)

SIZES = [("1M", "default", "runs_1m", 2000.0), ("10M", "large", "runs_10m", 15000.0)]


def find_exe(given: str | None) -> Path:
    """The agronav_plan to benchmark: --exe, else the build tree, else the install prefix, else
    PATH."""
    candidates: list[str | Path] = [given] if given else []
    candidates += [ROOT / "build" / "agronav_plan", ROOT / "install" / "bin" / "agronav_plan"]
    for c in candidates:
        if c and Path(c).is_file():
            return Path(c)
    found = shutil.which("agronav_plan")
    if found:
        return Path(found)
    sys.exit("map_build: agronav_plan not found; build it or pass --exe")


def measured(cmd: list[str]) -> tuple[str, float, int]:
    """Run `cmd` in a fresh child; returns (stdout, wall seconds, peak RSS in KiB)."""
    out = subprocess.run([sys.executable, "-c", _RSS_WRAPPER, *cmd], capture_output=True,
                         text=True, check=True)
    body, _, tail = out.stdout.rpartition("\n@@ ")
    code, wall, rss = tail.split()
    if int(code) != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {code}: {out.stderr.strip()}")
    return body, float(wall), int(rss)


def make_cloud(exe: Path, preset: str, work: Path) -> Path:
    """Write the synthetic orchard `preset` as a binary PCD (CLI `simulate`, else Python)."""
    out = work / preset
    cloud = out / "cloud.pcd"
    if cloud.is_file():
        return cloud
    out.mkdir(parents=True, exist_ok=True)
    sim = subprocess.run([str(exe), "simulate", "--preset", preset, "-o", str(out)],
                         capture_output=True, text=True)
    if sim.returncode != 0 or not cloud.is_file():
        import agronav  # the Python package, when the CLI cannot simulate

        orchard = agronav.simulate_orchard(agronav.orchard_preset(preset))
        agronav.write_cloud_pcd(cloud, orchard.cloud)
    return cloud


def median_stages(reports: list[dict[str, Any]]) -> dict[str, float]:
    names = list(reports[0]["stage_ms"])
    return {n: statistics.median(r["stage_ms"][n] for r in reports) for n in names}


def bench(exe: Path, cloud: Path, runs: int, work: Path) -> dict[str, Any]:
    walls, rsss, reports = [], [], []
    for i in range(runs):
        out_dir = work / f"map_{cloud.parent.name}_{i}"
        body, wall, rss = measured([str(exe), "map", str(cloud), "-o", str(out_dir), "--json",
                                    "--quiet"])
        reports.append(json.loads(body.strip().splitlines()[-1])["report"])
        walls.append(wall)
        rsss.append(rss)
        shutil.rmtree(out_dir, ignore_errors=True)
    base_walls = [measured([str(exe), "info", str(cloud)])[1] for _ in range(runs)]
    r0 = reports[0]
    return {
        "cloud": str(cloud),
        "points": r0["input_points"],
        "runs": runs,
        "median_wall_ms": 1e3 * statistics.median(walls),
        "min_wall_ms": 1e3 * min(walls),
        "median_stage_ms": median_stages(reports),
        "peak_rss_mib": max(rsss) / 1024.0,
        "baseline_read_ms": 1e3 * statistics.median(base_walls),
        "ratio_to_baseline": statistics.median(walls) / statistics.median(base_walls),
        "trunks": r0["trunks"],
        "rows": r0["rows"],
        "corridors": r0["corridors"],
        "nodes": r0["nodes"],
        "components": r0["components"],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", help="agronav_plan to run (default: build/ or install/)")
    ap.add_argument("--runs-1m", type=int, default=5)
    ap.add_argument("--runs-10m", type=int, default=3)
    ap.add_argument("--work", help="directory for the clouds (kept; default: a temp dir)")
    ap.add_argument("--json", help="also write the results to this JSON file")
    ap.add_argument("--only", choices=["1M", "10M"], help="run one size only")
    args = ap.parse_args()

    exe = find_exe(args.exe)
    work = Path(args.work) if args.work else Path(tempfile.mkdtemp(prefix="agronav-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {"exe": str(exe), "cpus": os.cpu_count(), "time": time.ctime()}
    ok = True
    for label, preset, runs_attr, target_ms in SIZES:
        if args.only and args.only != label:
            continue
        cloud = make_cloud(exe, preset, work)
        r = bench(exe, cloud, getattr(args, runs_attr), work)
        r["target_ms"] = target_ms
        results[label] = r
        stages = ", ".join(f"{k} {v:.0f}" for k, v in r["median_stage_ms"].items())
        print(f"{label}: {r['points']:,} points, {r['runs']} runs: "
              f"median {r['median_wall_ms']:.0f} ms (target {target_ms:.0f}), "
              f"peak RSS {r['peak_rss_mib']:.0f} MiB; "
              f"baseline read {r['baseline_read_ms']:.0f} ms, ratio {r['ratio_to_baseline']:.2f}")
        print(f"    stages [ms]: {stages}")
        print(f"    map: {r['trunks']} trunks, {r['rows']} rows, {r['corridors']} corridors, "
              f"{r['nodes']} nodes, {r['components']} component(s)")
        ok = ok and r["median_wall_ms"] <= target_ms
        if label == "10M":
            ok = ok and r["peak_rss_mib"] <= 2048.0
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    if not args.work:
        shutil.rmtree(work, ignore_errors=True)
    print("targets met" if ok else "TARGETS MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
