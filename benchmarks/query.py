# SPDX-License-Identifier: Apache-2.0
"""Query benchmark: agronav's online planner next to the grid planners, in the same run.

1. Presets. For each orchard preset (built from its synthetic point cloud by the whole offline
   pipeline), random serpentine routes over three corridors of its block (the 8 x 40 block,
   4.0 m x 2.5 m, of ``default`` and ``lio_sam``; the 4 x 45 block, 3.75 m x 1.4 m, of ``slam``):
   two via points per corridor choose it and its direction, start and goal lie in the headlands.
   Every route is planned by ``method="agronav"``, ``"thetastar"`` and ``"astar"`` through the
   same Planner (same map, cost map, obstacle model and via points), and by pyastar2d on the same
   cost map (NavFn cell weights, leg by leg) when it is installed. Prints p50/p90/p99/max, agronav's
   stage breakdown, the ratios, the map build time per million points and the peak RSS.
   ``lio_sam`` is the SLAM-like feature map; ``lio_sam_sparse_ground`` is that cloud with 70 % of
   its ground points dropped (points within 0.15 m of the lowest point of their 1 m cell), so
   that much of the ground is unknown; ``slam`` is a LIO-SAM map of an apple block as saved
   (sparse ground with empty cells, noisy trunks, far structures). The SLAM-like maps are planned
   with ``allow_unknown`` on, as Nav2 users run them.
2. Scaling. Maps from tree positions (``build_map_from_trees``): blocks of 8, 32 and 128 rows of
   40 trees, and a farm of 16 blocks of 8 rows (4 x 4, 12 m apart, columns shifted by 1.7 m).
   Each is queried with a three-corridor serpentine (fixed route length) and a serpentine over
   every corridor of one block (growing route length): the query time follows the route, not the
   orchard's area.

    python benchmarks/query.py [--queries 300] [--grid-queries 20]
                               [--presets default,lio_sam,slam] [--no-scaling] [--seed 1]
"""

from __future__ import annotations

import argparse
import resource
import time
from dataclasses import dataclass

import numpy as np

import agronav

ROW_SP, TREE_SP, TREES = 4.0, 2.5, 40
GROUND_KEPT = 0.3  # fraction of the ground points lio_sam_sparse_ground keeps
PRESETS = ("default", "flat", "lio_sam", "lio_sam_sparse_ground", "slam")
SLAM_LIKE = ("lio_sam", "lio_sam_sparse_ground", "slam")  # planned with allow_unknown
STAGES = ("snap_ms", "graph_search_ms", "entry_exit_ms", "smoothing_ms", "grid_search_ms")

try:
    import pyastar2d
except ImportError:  # optional third-party baseline
    pyastar2d = None


def rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def pct(values, q) -> float:
    return float(np.percentile(values, q)) if len(values) else float("nan")


@dataclass(frozen=True)
class Block:
    """A straight block along +x: its number of rows, row spacing [m] and row length [m]."""

    rows: int = 8
    row_sp: float = ROW_SP
    length: float = (TREES - 1) * TREE_SP


def preset_block(name: str) -> Block:
    base = "lio_sam" if name == "lio_sam_sparse_ground" else name
    b = agronav.orchard_preset(base).blocks[0]
    assert b.heading_rad == 0.0 and b.curve_radius_m == 0.0, "serpentine needs straight +x rows"
    return Block(b.rows, b.row_spacing_m, (b.trees_per_row - 1) * b.tree_spacing_m)


def serpentine(rng, first: int, count: int, origin=(0.0, 0.0), out=(2.5, 4.5), block=Block()):
    """Two jittered via points per corridor first .. first + count - 1, alternating direction;
    start before the first corridor's entry, goal beyond the last one's exit (out [m] beyond the
    rows' ends)."""
    x0, y0 = origin
    length = block.length
    via = []
    for k in range(count):
        y = y0 + (first + k + 0.5) * block.row_sp
        a, b = rng.uniform(0.1, 0.3), rng.uniform(0.7, 0.9)
        if k % 2 == 1:
            a, b = b, a
        via += [
            (x0 + a * length, y + rng.uniform(-0.4, 0.4)),
            (x0 + b * length, y + rng.uniform(-0.4, 0.4)),
        ]
    y_start = y0 + (first + 0.5) * block.row_sp
    y_goal = y0 + (first + count - 0.5) * block.row_sp
    start = (x0 - rng.uniform(*out), y_start + rng.uniform(-0.8, 0.8), 0.0)
    x_goal = x0 + length + rng.uniform(*out) if count % 2 == 1 else x0 - rng.uniform(*out)
    goal = (x_goal, y_goal + rng.uniform(-0.8, 0.8), 0.0)
    return start, goal, np.array(via)


def preset_cloud(name: str):
    base = "lio_sam" if name == "lio_sam_sparse_ground" else name
    spec = agronav.orchard_preset(base)
    cloud = np.asarray(agronav.simulate_orchard(spec).cloud)
    if name == "lio_sam_sparse_ground":
        # Ground points: within 0.15 m of the lowest point of their 1 m cell.
        cell = np.floor(cloud[:, :2] - cloud[:, :2].min(axis=0)).astype(np.int64)
        key = cell[:, 0] * (cell[:, 1].max() + 1) + cell[:, 1]
        lowest = np.full(key.max() + 1, np.inf)
        np.minimum.at(lowest, key, cloud[:, 2])
        on_ground = cloud[:, 2] < lowest[key] + 0.15
        keep = ~on_ground | (np.random.default_rng(0).random(len(cloud)) < GROUND_KEPT)
        cloud = np.ascontiguousarray(cloud[keep])
    return cloud


class PyAStar:
    """pyastar2d on the same cost map: NavFn cell weights (50 + 0.8 c) / 50, blocked cells inf."""

    def __init__(self, orchard_map, allow_unknown: bool):
        cost = np.asarray(orchard_map.cost.data)
        w = (50.0 + 0.8 * cost.astype(np.float32)) / 50.0
        blocked = cost >= 253
        if allow_unknown:
            w[cost == 255] = 253.0 / 50.0
            blocked &= cost != 255
        w[blocked] = np.inf
        self.weights = np.ascontiguousarray(w, dtype=np.float32)
        self.geo = orchard_map.cost.geometry

    def cell(self, p):
        g = self.geo
        return (
            int((p[1] - g.origin_y_m) // g.resolution_m),
            int((p[0] - g.origin_x_m) // g.resolution_m),
        )

    def plan(self, start, goal, via) -> tuple[bool, float]:
        pts = [start[:2]] + [tuple(v) for v in via] + [goal[:2]]
        t0 = time.perf_counter()
        for a, b in zip(pts, pts[1:]):
            if (
                pyastar2d.astar_path(self.weights, self.cell(a), self.cell(b), allow_diagonal=True)
                is None
            ):
                return False, 0.0
        return True, (time.perf_counter() - t0) * 1e3


def run_agronav(planner, routes):
    stages: dict[str, list[float]] = {"total_ms": []}
    repairs, failures = 0, 0
    for r in routes:
        res = planner.plan(*r)
        if not res.ok:
            failures += 1
            continue
        stages["total_ms"].append(res.times.total_ms)
        for name in STAGES:
            stages.setdefault(name, []).append(getattr(res.times, name))
        repairs += res.repair_iterations > 0
    return stages, repairs, failures


def bench_preset(name: str, args, rng) -> dict:
    t0 = time.perf_counter()
    cloud = preset_cloud(name)
    t1 = time.perf_counter()
    orchard_map = agronav.build_map(cloud)
    build_s = time.perf_counter() - t1
    slam_like = name in SLAM_LIKE
    config = agronav.PlannerConfig(obstacles={"allow_unknown": slam_like})
    planner = agronav.Planner(orchard_map, config)
    geo = orchard_map.cost.geometry
    print(
        f"\n## {name}: {len(cloud) / 1e6:.2f} M points, map built in {build_s:.2f} s "
        f"({build_s / (len(cloud) / 1e6):.2f} s per M points; cloud made in {t1 - t0:.1f} s), "
        f"cost map {geo.width} x {geo.height}, allow_unknown={slam_like}"
    )
    block = preset_block(name)
    routes = [
        serpentine(rng, int(rng.integers(0, block.rows - 1 - 2)), 3, block=block)
        for _ in range(args.queries)
    ]
    for r in routes[:5]:  # warm-up (page faults, thread-local buffers)
        planner.plan(*r)
    a, repairs, fail = run_agronav(planner, routes)
    rows = {"agronav": a["total_ms"]}
    grid = routes[: args.grid_queries]
    for method in ("thetastar", "astar"):
        rows[method] = [
            res.times.total_ms
            for res in (planner.plan(r[0], r[1], via=r[2], method=method) for r in grid)
            if res.ok
        ]
    if pyastar2d is not None:
        pa = PyAStar(orchard_map, slam_like)
        rows["pyastar2d"] = [ms for ok, ms in (pa.plan(*r) for r in grid) if ok]
    med = {m: pct(v, 50) for m, v in rows.items()}
    print(f"agronav: {len(a['total_ms'])} ok, {fail} failed, {repairs} needed smoothing repairs")
    print("| planner | queries | p50 [ms] | p90 [ms] | p99 [ms] | max [ms] | agronav faster by |")
    print("|---|---|---|---|---|---|---|")
    for m, v in rows.items():
        worst = max(v) if v else float("nan")
        print(
            f"| {m} | {len(v)} | {med[m]:.3f} | {pct(v, 90):.3f} | {pct(v, 99):.3f} | "
            f"{worst:.3f} | {med[m] / med['agronav']:.0f} x |"
        )
    if pyastar2d is None:
        print("(pyastar2d not installed: pip install pyastar2d to add it)")
    print(
        "agronav stages, p50 [ms]: "
        + ", ".join(
            f"{k.removesuffix('_ms')} {pct(v, 50):.4f}" for k, v in a.items() if k != "total_ms"
        )
    )
    print(f"peak RSS so far: {rss_mb():.0f} MB")
    return {
        "p50": med["agronav"],
        "p90": pct(a["total_ms"], 90),
        "p99": pct(a["total_ms"], 99),
        "thetastar": med["thetastar"] / med["agronav"],
        "astar": med["astar"] / med["agronav"],
    }


def tree_block(rows: int, origin=(0.0, 0.0)) -> np.ndarray:
    x, y = np.meshgrid(origin[0] + np.arange(TREES) * TREE_SP, origin[1] + np.arange(rows) * ROW_SP)
    return np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.09)])


def bench_scaling(args, rng) -> None:
    gap = 12.0
    # Each column of blocks is shifted by 1.7 m across the rows, so that rows of neighbouring
    # blocks do not line up into one long row.
    length = Block().length
    farm = [
        (i * (length + gap), j * (7 * ROW_SP + gap) + 1.7 * i) for i in range(4) for j in range(4)
    ]
    layouts = [
        ("block of 8 rows", [(0.0, 0.0)], 8),
        ("block of 32 rows", [(0.0, 0.0)], 32),
        ("block of 128 rows", [(0.0, 0.0)], 128),
        ("farm of 16 blocks x 8 rows", farm, 8),
    ]
    print("\n## Scaling (maps from tree positions; agronav only)")
    print(
        "| orchard | cost map cells | route | length [m] | p50 [ms] | p99 [ms] "
        "| smoothing p50 [ms] |"
    )
    print("|---|---|---|---|---|---|---|")
    for label, origins, rows in layouts:
        trees = np.vstack([tree_block(rows, o) for o in origins])
        orchard_map = agronav.build_map_from_trees(trees)
        planner = agronav.Planner(orchard_map)
        geo = orchard_map.cost.geometry
        # The first block's middle corridors: fixed; all of one block's corridors: growing.
        o = origins[len(origins) // 2] if len(origins) > 1 else origins[0]
        mid = max(0, (rows - 1) // 2 - 1)
        for route_label, first, count in (
            ("3 corridors", mid, 3),
            (f"{rows - 1} corridors", 0, rows - 1),
        ):
            routes = [
                serpentine(rng, first, count, o, (1.5, 3.0)) for _ in range(args.scaling_queries)
            ]
            for r in routes[:3]:
                planner.plan(*r)
            a, _, fail = run_agronav(planner, routes)
            res = planner.plan(*routes[0])
            print(
                f"| {label} | {geo.width * geo.height / 1e6:.1f} M | {route_label} | "
                f"{res.length:.0f} | {pct(a['total_ms'], 50):.3f} | {pct(a['total_ms'], 99):.3f} | "
                f"{pct(a['smoothing_ms'], 50):.3f} |" + (f" ({fail} failed)" if fail else "")
            )
    print(f"peak RSS so far: {rss_mb():.0f} MB")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", type=int, default=300, help="agronav routes per preset")
    ap.add_argument("--grid-queries", type=int, default=20, help="routes for each grid planner")
    ap.add_argument("--scaling-queries", type=int, default=100)
    ap.add_argument("--presets", default=",".join(PRESETS))
    ap.add_argument("--no-scaling", action="store_true")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    with open("/proc/loadavg") as f:
        print(f"load average at start: {' '.join(f.read().split()[:3])}")
    summary = {p: bench_preset(p, args, rng) for p in args.presets.split(",") if p}
    print("\n| preset | p50 [ms] | p90 [ms] | p99 [ms] | vs Theta* | vs A* |")
    print("|---|---|---|---|---|---|")
    for p, s in summary.items():
        print(
            f"| {p} | {s['p50']:.3f} | {s['p90']:.3f} | {s['p99']:.3f} | {s['thetastar']:.0f} x "
            f"| {s['astar']:.0f} x |"
        )
    if not args.no_scaling:
        bench_scaling(args, rng)
    print("paper (AGRO-Nav, Table I, sim 100 %): 14.24 ms; A* 61.95 ms; Theta* 69.16 ms")
    with open("/proc/loadavg") as f:
        print(f"load average at end: {' '.join(f.read().split()[:3])}; peak RSS {rss_mb():.0f} MB")


if __name__ == "__main__":
    main()
