# SPDX-License-Identifier: Apache-2.0
"""Coverage benchmark: every corridor of a block in one route, by order and turning radius.

1. Orders. Blocks of 8 and 64 rows (40 trees 2.5 m apart, rows 4 m apart, maps from tree
   positions). For each order (snake, skip:1, shortest) and turning radius (0, 1.5 and 3 m,
   forward only; 3 m with reversing) prints the route length, the share in rows, the turns,
   the tightest turn, and the median time of the query over repeated runs. A radius of 3 m cannot
   make a U-turn into the next corridor over 4 m rows: snake then loops round (bulb turns) where
   the headland is deep enough, and fails naming its turns where it is not.
2. Shortest against the exact answer. Blocks of 4 to 15 corridors with random row spacing and
   radius: the heuristic (exact_max_corridors=0) against Held-Karp (exact up to 16), by the
   order cost both minimise; prints the ratio and both times.
3. Against hand-placed via points. The same snake done the way a user does it without cover():
   one plan() through two via points per corridor. Prints both lengths and times and whether
   the plan() route reverses inside a corridor.

    python benchmarks/coverage.py [--repeats 5] [--rows 8,64] [--seed 1]
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

import agronav

ROW_SP, TREE_SP, TREES = 4.0, 2.5, 40


def block_map(rows: int, row_sp: float = ROW_SP, trees: int = TREES):
    x, y = np.meshgrid(np.arange(trees) * TREE_SP, np.arange(rows) * row_sp)
    xyr = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
    return agronav.build_map_from_trees(xyr)


def timed(fn, repeats: int):
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return result, float(np.median(times))


def orders_table(rows_list: list[int], repeats: int) -> None:
    print("## Orders (blocks of 40 trees, rows 4 m apart)\n")
    cols = ["rows", "order", "radius [m]", "reverse", "ok", "length [m]", "in rows", "turns"]
    print("| " + " | ".join([*cols, "tightest [m]", "time [ms]"]) + " |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for rows in rows_list:
        m = block_map(rows)
        planner = agronav.Planner(m)
        start = (-5.0, 0.5 * ROW_SP, 0.0)
        cases = [(o, r, False) for o in ("snake", "skip:1", "shortest") for r in (0.0, 1.5, 3.0)]
        cases.append(("snake", 3.0, True))
        for order, radius, reverse in cases:

            def query(order=order, radius=radius, reverse=reverse, planner=planner, start=start):
                return planner.cover(
                    start, order=order, min_turning_radius_m=radius, allow_reverse=reverse
                )

            r, ms = timed(query, repeats)
            if r.ok:
                mt = r.metrics
                print(
                    f"| {rows} | {order} | {radius:g} | {'yes' if reverse else 'no'} | yes | "
                    f"{r.length:.0f} | {100 * mt.row_share:.1f} % | {mt.turns} | "
                    f"{mt.min_turn_radius_m:.2f} | {ms:.1f} |"
                )
            else:
                blocked = r.message.split(":")[1].strip() if ":" in r.message else r.message
                print(
                    f"| {rows} | {order} | {radius:g} | {'yes' if reverse else 'no'} | no: "
                    f"{blocked[:40]} | | | | | {ms:.1f} |"
                )
    print()


def shortest_table(seed: int) -> None:
    print("## shortest: heuristic against the exact order\n")
    cols = ["corridors", "spacing [m]", "radius [m]", "exact cost [m]", "heuristic cost [m]"]
    print("| " + " | ".join([*cols, "ratio", "exact [ms]", "heuristic [ms]"]) + " |")
    print("|---|---|---|---|---|---|---|---|")
    rng = np.random.default_rng(seed)
    ratios = []
    for corridors in (4, 6, 8, 10, 12, 14, 15):
        spacing = float(rng.uniform(3.0, 6.0))
        radius = float(rng.uniform(1.0, 4.0))
        m = block_map(corridors + 1, spacing, 16)
        planner = agronav.Planner(m)
        start = (-5.0, 0.5 * spacing, 0.0)

        def run(limit: int, radius: float = radius, planner=planner, start=start):
            return planner.cover(
                start, order="shortest", min_turning_radius_m=radius, exact_max_corridors=limit
            )

        exact, t_exact = timed(lambda: run(16), 1)
        heur, t_heur = timed(lambda: run(0), 3)
        if not (exact.ok and heur.ok):
            print(f"| {corridors} | {spacing:.2f} | {radius:.2f} | {exact.message[:40]} | | | | |")
            continue
        ratio = heur.metrics.order_cost_m / exact.metrics.order_cost_m
        ratios.append(ratio)
        print(
            f"| {corridors} | {spacing:.2f} | {radius:.2f} | {exact.metrics.order_cost_m:.1f} | "
            f"{heur.metrics.order_cost_m:.1f} | {ratio:.3f} | {t_exact:.0f} | {t_heur:.1f} |"
        )
    if ratios:
        print(f"\nheuristic / exact: median {np.median(ratios):.3f}, worst {max(ratios):.3f}\n")


def via_table(rows_list: list[int], repeats: int) -> None:
    print("## cover() against plan() through hand-placed via points (snake, radius 0)\n")
    print("| rows | cover length [m] | cover [ms] | plan length [m] | plan [ms] | plan reversals |")
    print("|---|---|---|---|---|---|")
    for rows in rows_list:
        m = block_map(rows)
        planner = agronav.Planner(m)
        length = (TREES - 1) * TREE_SP
        start = (-5.0, 0.5 * ROW_SP, 0.0)
        via = []
        for c in range(rows - 1):
            y = (c + 0.5) * ROW_SP
            a, b = (0.2 * length, 0.8 * length) if c % 2 == 0 else (0.8 * length, 0.2 * length)
            via += [(a, y), (b, y)]
        end_x = length + 5.0 if (rows - 1) % 2 == 1 else -5.0
        goal = (end_x, (rows - 1.5) * ROW_SP, 0.0 if end_x > 0 else np.pi)
        cov, t_cov = timed(
            lambda planner=planner, start=start, goal=goal: planner.cover(start, goal=goal), repeats
        )
        pl, t_pl = timed(
            lambda planner=planner, start=start, goal=goal, via=via: planner.plan(
                start, goal, np.array(via)
            ),
            repeats,
        )
        print(
            f"| {rows} | {cov.length:.0f} | {t_cov:.1f} | {pl.length:.0f} | {t_pl:.1f} | "
            f"{pl.cusps} |"
        )
    print()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--rows", default="8,64")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rows_list = [int(r) for r in args.rows.split(",")]
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    print(f"# agronav {agronav.__version__} coverage benchmark (load average {load})\n")
    orders_table(rows_list, args.repeats)
    shortest_table(args.seed)
    via_table(rows_list, args.repeats)
    print(f"peak RSS: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
