# SPDX-License-Identifier: Apache-2.0
"""Two builds of agronav_plan side by side: is a change slower?

Runs `agronav_plan demo` of each build in turn (A, B, A, B, ...), each in a fresh process, and
reports the median map-build time, the median query time (the demo's median of 50 serpentine
queries) and the peak RSS of each, with the ratios B / A. Alternating the runs spreads the
machine's noise over both builds alike. The demo's figures (path length, row error) are compared
too: a refactor must leave them equal.

    python benchmarks/compare_builds.py --a OLD/agronav_plan --b NEW/agronav_plan [--runs 7]
"""

from __future__ import annotations

import argparse
import re
import resource
import statistics
import subprocess
import tempfile
from pathlib import Path

MAP = re.compile(r"map: .*\((\d+) ms\)")
QUERY = re.compile(r"query: +([\d.]+) ms median")
FIGURES = re.compile(r"(path: .*|row error: .*)")


def run_demo(exe: str, out: Path) -> tuple[float, float, list[str]]:
    text = subprocess.run([exe, "demo", "-o", str(out)], capture_output=True, text=True,
                          check=True).stdout
    map_m, query_m = MAP.search(text), QUERY.search(text)
    if not map_m or not query_m:
        raise SystemExit(f"{exe}: unexpected demo output:\n{text}")
    return float(map_m.group(1)), float(query_m.group(1)), FIGURES.findall(text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a", required=True, help="the baseline agronav_plan")
    ap.add_argument("--b", required=True, help="the changed agronav_plan")
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    times: dict[str, dict[str, list[float]]] = {k: {"map": [], "query": []} for k in "ab"}
    figures: dict[str, list[str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.runs):
            for key in "ab":
                exe = getattr(args, key)
                map_ms, query_ms, figs = run_demo(exe, Path(tmp) / f"{key}{i}")
                times[key]["map"].append(map_ms)
                times[key]["query"].append(query_ms)
                figures[key] = figs
    print(f"{args.runs} alternating runs of `agronav_plan demo` (default orchard, 1.1 M points)")
    print(f"{'':8}{'A median':>12}{'B median':>12}{'B / A':>8}")
    for what, unit in (("map", "ms"), ("query", "ms")):
        a, b = statistics.median(times["a"][what]), statistics.median(times["b"][what])
        print(f"{what:8}{a:>9.3f} {unit}{b:>9.3f} {unit}{b / a:>8.2f}")
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"peak RSS of any run: {peak:.0f} MB")
    same = figures["a"] == figures["b"]
    print("demo figures:", "equal" if same else "DIFFER")
    for key in "ab":
        for f in figures[key]:
            print(f"  {key.upper()}: {f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
