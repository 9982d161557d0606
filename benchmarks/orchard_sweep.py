# SPDX-License-Identifier: Apache-2.0
"""Random-orchard sweep: rows and graph from tree positions on random layouts.

Each layout (``agronav.bench.orchards.random_layout``: 1-2 blocks of 2-20 rows of 5-60 trees,
rows 2.5-6 m apart, trees 1-4 m apart, density 0.3-1.0, any heading, some curved) is built with
the default config by ``agronav.build_map_from_trees`` and checked against its truth: the number
of rows and corridors, one graph component per block, no headland edge across a true row.

    python benchmarks/orchard_sweep.py [--count 300] [--first-seed 0] [--json results.json]

Prints the counts, the median build time, and for each failed build its layout and why.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections import Counter

from agronav.bench.orchards import check_build, random_layout, sweep_config


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, default=300, help="orchards to build")
    ap.add_argument("--first-seed", type=int, default=0, help="seed of the first layout")
    ap.add_argument("--json", help="write every result to this file")
    a = ap.parse_args(argv)
    results, times = [], []
    for seed in range(a.first_seed, a.first_seed + a.count):
        layout = random_layout(seed)
        t0 = time.perf_counter()
        r = check_build(layout, sweep_config())
        times.append(time.perf_counter() - t0)
        results.append(r)
    ok = sum(r["ok"] for r in results)
    kinds: Counter[str] = Counter()
    for r in results:
        if not r["ok"]:
            for part in r["why"].split("; "):
                kinds[part.split(" ")[0] if not part[0].isdigit() else "crossing"] += 1
    print(f"orchards:     {a.count} (seeds {a.first_seed}..{a.first_seed + a.count - 1})")
    print(f"correct:      {ok} ({100.0 * ok / a.count:.1f} %): true rows, corridors, "
          "one component per block, no headland edge across a row")
    print(f"failed:       {a.count - ok}; by kind: " +
          ", ".join(f"{k} {v}" for k, v in kinds.most_common()))
    # A failed build the user is not told of: its map report has no warning (or it did not fail
    # with an error message).
    silent = [r for r in results if not r["ok"] and "warnings" in r and not r["warnings"]]
    print(f"silent:       {len(silent)} of the failed builds have no warning in the map's report")
    print(f"build+check:  median {1e3 * statistics.median(times):.1f} ms")
    for r in results:
        if not r["ok"]:
            told = "; ".join(r.get("warnings", [])[:2]) or "no warning"
            print(f"  {r['layout']}: {r['why']}\n      report: {told}")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
