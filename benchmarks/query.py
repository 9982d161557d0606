# SPDX-License-Identifier: Apache-2.0
"""Query benchmark: agronav's online planner next to the grid planners, in the same run.

On the 8 x 40 block (4.0 m x 2.5 m), random serpentine routes over three corridors: two via
points per corridor choose it and its direction, start and goal lie in the headlands. Every
route is planned by ``method="agronav"``, ``"thetastar"`` and ``"astar"`` through the same
Planner (same map, same cost map, same via points). Prints the medians, the ratios and the peak
RSS of the process.

    python benchmarks/query.py [--queries 200] [--source cloud|trees] [--seed 1]

``--source cloud`` (the default) builds the map from the synthetic point cloud of the "default"
preset (the whole offline pipeline: 8 x 40 trees at 4.0 m x 2.5 m with slope, undulation and
clutter); ``trees`` builds it from the tree positions of the same layout.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import time

import numpy as np

import agronav

ROWS, TREES, ROW_SP, TREE_SP = 8, 40, 4.0, 2.5
LENGTH = (TREES - 1) * TREE_SP


def build(source: str):
    if source == "cloud":
        orchard = agronav.simulate_orchard(agronav.orchard_preset("default"))
        return agronav.build_map(orchard.cloud)
    x, y = np.meshgrid(np.arange(TREES) * TREE_SP, np.arange(ROWS) * ROW_SP)
    trees = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.09)])
    return agronav.build_map_from_trees(trees)


def random_route(rng: np.random.Generator):
    first = int(rng.integers(0, ROWS - 1 - 2))
    via = []
    for k in range(3):
        y = (first + k + 0.5) * ROW_SP
        a, b = rng.uniform(0.1, 0.3), rng.uniform(0.7, 0.9)
        if k % 2 == 1:
            a, b = b, a
        via += [(a * LENGTH, y + rng.uniform(-0.4, 0.4)), (b * LENGTH, y + rng.uniform(-0.4, 0.4))]
    y0, y1 = (first + 0.5) * ROW_SP, (first + 2.5) * ROW_SP
    start = (-rng.uniform(2.5, 4.5), y0 + rng.uniform(-0.8, 0.8), 0.0)
    goal = (LENGTH + rng.uniform(2.5, 4.5), y1 + rng.uniform(-0.8, 0.8), 0.0)
    return start, goal, np.array(via)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", type=int, default=200, help="routes (>= 100)")
    ap.add_argument("--grid-queries", type=int, default=100, help="routes for each grid planner")
    ap.add_argument("--source", choices=["trees", "cloud"], default="cloud")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    t0 = time.perf_counter()
    orchard_map = build(args.source)
    planner = agronav.Planner(orchard_map)
    setup_s = time.perf_counter() - t0
    geo = orchard_map.cost.geometry
    print(f"map ({args.source}): {orchard_map!r}, cost map {geo.width} x {geo.height} cells at "
          f"{geo.resolution_m} m, {planner.usable_edges} usable edges (built in {setup_s:.1f} s)")

    rng = np.random.default_rng(args.seed)
    routes = [random_route(rng) for _ in range(max(args.queries, args.grid_queries))]
    for r in routes[:3]:  # warm-up (page faults, thread-local buffers)
        planner.plan(*r)

    results: dict[str, dict[str, list[float]]] = {}
    for method, n in (("agronav", args.queries), ("thetastar", args.grid_queries),
                      ("astar", args.grid_queries)):
        stages: dict[str, list[float]] = {"total": [], "wall": []}
        failures = 0
        for start, goal, via in routes[:n]:
            w0 = time.perf_counter()
            res = planner.plan(start, goal, via, method=method)
            wall = (time.perf_counter() - w0) * 1e3
            if not res.ok:
                failures += 1
                continue
            t = res.times
            stages["total"].append(t.total_ms)
            stages["wall"].append(wall)
            for name in ("snap_ms", "graph_search_ms", "entry_exit_ms", "smoothing_ms",
                         "grid_search_ms"):
                stages.setdefault(name, []).append(getattr(t, name))
        results[method] = stages
        print(f"{method:>9}: {len(stages['total'])} queries ok, {failures} failed")

    med = {m: statistics.median(s["total"]) for m, s in results.items()}
    print()
    print("| planner | median [ms] | p90 [ms] | median incl. Python [ms] | agronav faster by |")
    print("|---|---|---|---|---|")
    for m, s in results.items():
        p90 = float(np.percentile(s["total"], 90))
        ratio = med[m] / med["agronav"]
        print(f"| {m} | {med[m]:.3f} | {p90:.3f} | {statistics.median(s['wall']):.3f} | "
              f"{ratio:.1f} |")
    a = results["agronav"]
    print()
    print("agronav stages (median ms): " + ", ".join(
        f"{k.removesuffix('_ms')} {statistics.median(v):.3f}"
        for k, v in a.items() if k.endswith("_ms")))
    print("paper (AGRO-Nav, Table I, sim 100 %): 14.24 ms; A* 61.95 ms; Theta* 69.16 ms")
    rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"peak RSS: {rss_mb:.0f} MB")


if __name__ == "__main__":
    main()
