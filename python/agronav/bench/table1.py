# SPDX-License-Identifier: Apache-2.0
"""Table I of the AGRO-Nav paper, reproduced and extended.

Scenes are synthetic orchards (``agronav.simulate_orchard``), mapped by ``agronav.build_map``
from their point clouds, and planned on by ``agronav.Planner`` with the four methods
(``agronav``, ``astar``, ``thetastar``, ``ransac``) for the same routes. Metrics are those of
``agronav.metrics`` against the ground truth of the simulator.

Routes: serpentine, through three adjacent corridors each, like the paper's Fig. 5. The start
lies in the headland before the first corridor (0.8 m off its centerline), one via point per
corridor on its true centerline (at 90 %, 50 % and 10 % of its length in the direction of
travel, so that the shortest route through them runs the whole of every corridor), and the goal
in the headland after the third. The three corridors are the route's traversed corridors for the
metrics (11 reference points each). Statistics pool the reference points of all routes; length
is the mean per route; time is the mean wall time of one query (``Planner.plan`` called from
Python) over the repetitions and routes.

Everything is deterministic (fixed seeds) except the timings.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

import agronav

from ..eval import metrics as am

METHODS = ("astar", "thetastar", "ransac", "agronav")
METHOD_LABELS = {"astar": "A*", "thetastar": "Theta*", "ransac": "RANSAC", "agronav": "AGRO-Nav"}

# The paper's Table I (simulation), for the side-by-side comparison in the README.
PAPER = {
    "paper100": {
        "astar": (0.95, 0.43, 1.94, 509.66, 1.96, 0.38, 1.26, 61.95),
        "thetastar": (0.79, 0.54, 2.22, 499.33, 2.07, 0.42, 1.01, 69.16),
        "ransac": (0.18, 0.10, 0.47, 524.30, 2.58, 0.27, 1.86, 33.74),
        "agronav": (0.14, 0.10, 0.42, 527.29, 2.57, 0.25, 1.93, 14.24),
    },
    "paper70": {
        "astar": (0.90, 0.55, 2.31, 515.56, 1.98, 0.34, 1.24, 62.30),
        "thetastar": (0.94, 0.66, 2.45, 506.17, 1.96, 0.49, 1.02, 68.94),
        "ransac": (0.24, 0.16, 0.54, 530.74, 2.49, 0.27, 1.86, 34.54),
        "agronav": (0.14, 0.10, 0.44, 533.19, 2.57, 0.24, 2.03, 13.48),
    },
}


# --------------------------------------------------------------------------------------------
# Scenes and routes


@dataclass
class Route:
    """One query: start and goal poses (x, y, yaw), via points (K, 2), traversed corridors."""

    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    via: np.ndarray
    corridors: list[int]


@dataclass
class Scene:
    """A synthetic orchard, its map, a planner on it and the routes to plan."""

    name: str
    title: str
    density: float
    truth: Any
    orchard_map: Any
    planner: Any
    routes: list[Route]
    repeats: int
    build_s: float = 0.0
    lethal_from: int = 253


@dataclass
class RunResult:
    """One method on one route: the path, its metrics, its query times [ms]."""

    method: str
    route: int
    ok: bool
    status: str
    poses: np.ndarray
    metrics: am.PathMetrics | None
    times_ms: list[float] = field(default_factory=list)
    clearance_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    clearance: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _centerline(truth: Any, i: int) -> np.ndarray:
    return am.path_xy(np.asarray(truth.corridors[i].centerline, dtype=np.float64))


def _point_at_fraction(line: np.ndarray, f: float) -> np.ndarray:
    seg = np.linalg.norm(np.diff(line, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = f * cum[-1]
    return np.array([np.interp(s, cum, line[:, 0]), np.interp(s, cum, line[:, 1])])


def _end_frame(line: np.ndarray, at_start: bool) -> tuple[np.ndarray, np.ndarray]:
    """The end point of a centerline and the unit direction pointing out of the corridor."""
    if at_start:
        p, q = line[0], line[min(1, len(line) - 1)]
    else:
        p, q = line[-1], line[max(len(line) - 2, 0)]
    d = p - q
    return p, d / np.linalg.norm(d)


def serpentine_routes(
    truth: Any, count: int, lead_m: float = 3.0, offset_m: float = 0.8
) -> list[Route]:
    """``count`` serpentine routes through three adjacent corridors of one block each."""
    by_block: dict[int, list[int]] = {}
    for i, c in enumerate(truth.corridors):
        by_block.setdefault(int(c.block), []).append(i)
    triples: list[list[int]] = []
    for ids in by_block.values():
        ids = sorted(ids)
        for k in range(len(ids) - 2):
            triples.append(ids[k : k + 3])
    if not triples:
        raise ValueError("scene: no block with three adjacent corridors")
    # Spread the routes over the blocks and corridors, alternating the direction of travel.
    picks = np.rint(np.linspace(0, len(triples) - 1, count)).astype(int) if count > 1 else [0]
    order = [triples[int(i)] for i in picks]
    routes = []
    for k, trip in enumerate(order):
        forward = k % 2 == 0
        lines = [_centerline(truth, i) for i in trip]
        if not forward:
            lines = [line[::-1] for line in lines]
        p0, out0 = _end_frame(lines[0], at_start=True)
        n0 = np.array([-out0[1], out0[0]])
        start_xy = p0 + lead_m * out0 + offset_m * n0
        start = (float(start_xy[0]), float(start_xy[1]), float(math.atan2(-out0[1], -out0[0])))
        # Travel alternates along the three corridors: the first and third run along `line`,
        # the second against it.
        via = np.array(
            [
                _point_at_fraction(lines[0], 0.9),
                _point_at_fraction(lines[1], 0.5),
                _point_at_fraction(lines[2], 0.1),
            ]
        )
        p2, out2 = _end_frame(lines[2], at_start=False)
        n2 = np.array([-out2[1], out2[0]])
        goal_xy = p2 + lead_m * out2 - offset_m * n2
        goal = (float(goal_xy[0]), float(goal_xy[1]), float(math.atan2(out2[1], out2[0])))
        routes.append(Route(start, goal, via, list(trip)))
    return routes


def _spec(
    rows: int,
    trees: int,
    density: float,
    seed: int,
    curve_radius_m: float = 0.0,
    blocks: int = 1,
) -> Any:
    spec = agronav.OrchardSpec()
    block_list = []
    for b in range(blocks):
        blk = agronav.OrchardBlockSpec()
        blk.rows = rows
        blk.trees_per_row = trees
        blk.row_spacing_m = 4.0
        blk.tree_spacing_m = 2.5
        blk.curve_radius_m = curve_radius_m
        if b == 1:
            # A second block beyond the first's far headland, its rows turned by 20 degrees.
            blk.heading_rad = math.radians(20.0)
            blk.origin_m = np.array([(trees - 1) * 2.5 + 16.0, 0.0])
        block_list.append(blk)
    spec.blocks = block_list
    spec.density = density
    spec.trunk_position_noise_m = 0.05  # planted trees never stand exactly on the layout
    spec.seed = seed
    return spec


def lethal_from(orchard_map: Any, robot_radius_m: float) -> int:
    """The first blocked cost value for a round robot of the given radius on a linear cost map.

    The map's cost is 254·(1 − d/d_max) at distance d from an obstacle, so cells nearer than the
    robot's radius (Nav2's inscribed radius) cost more than 254·(1 − r/d_max).
    """
    d_max = float(orchard_map.config.grid.d_max_m)
    if robot_radius_m <= 0.0:
        return 253
    return int(min(253, max(1, round(254.0 * (1.0 - robot_radius_m / d_max)))))


def build_scene(
    name: str,
    title: str,
    *,
    density: float,
    rows: int,
    trees: int,
    routes: int,
    repeats: int,
    seed: int = 7,
    curve_radius_m: float = 0.0,
    blocks: int = 1,
    robot_radius_m: float = 0.5,
) -> Scene:
    """Simulates the orchard, builds its map from the cloud and sets up the routes."""
    t0 = time.perf_counter()
    orchard = agronav.simulate_orchard(_spec(rows, trees, density, seed, curve_radius_m, blocks))
    orchard_map = agronav.build_map(orchard.cloud)
    lethal = lethal_from(orchard_map, robot_radius_m)
    pcfg = agronav.PlannerConfig(obstacles=agronav.ObstacleModel(lethal_from=lethal))
    planner = agronav.Planner(orchard_map, pcfg)
    build_s = time.perf_counter() - t0
    return Scene(
        name=name,
        title=title,
        density=density,
        truth=orchard.truth,
        orchard_map=orchard_map,
        planner=planner,
        routes=serpentine_routes(orchard.truth, routes),
        repeats=repeats,
        build_s=build_s,
        lethal_from=lethal,
    )


# --------------------------------------------------------------------------------------------
# Running the planners


def _trunks(truth: Any) -> np.ndarray:
    return am.truth_trunks(truth)[0]


def run_method(scene: Scene, method: str, k: int, repeats: int) -> RunResult:
    """Plans route ``k`` of the scene with ``method`` ``repeats`` times; metrics of the path."""
    r = scene.routes[k]
    times = []
    result = None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        # The baselines run on the planner's obstacle model (lethal_from of the scene).
        result = scene.planner.plan(r.start, r.goal, r.via, method=method)
        times.append((time.perf_counter() - t0) * 1e3)
    assert result is not None
    ok = bool(result.ok)
    poses = np.asarray(result.poses, dtype=np.float64) if ok else np.zeros((0, 3))
    run = RunResult(method, k, ok, str(result.status), poses, None, times)
    if ok and len(poses) >= 2:
        run.metrics = am.evaluate_path(poses, scene.truth, corridors=r.corridors)
        xy = poses[:, :2]
        run.clearance = am.clearance_profile(xy, _trunks(scene.truth))
        run.clearance_s = np.concatenate(
            [[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))]
        )
    return run


def run_scene(scene: Scene, methods: Sequence[str] = METHODS) -> dict[str, list[RunResult]]:
    """Every method on every route of a scene."""
    return {
        m: [run_method(scene, m, k, scene.repeats) for k in range(len(scene.routes))]
        for m in methods
    }


@dataclass
class Row:
    """One line of a results table: pooled figures of a method over a scene's routes."""

    method: str
    ok: int
    routes: int
    error: Any
    clearance: Any
    length_m: float
    time_ms: float
    crossings: int
    min_trunk_m: float


def summarize_runs(runs: list[RunResult]) -> Row:
    good = [r.metrics for r in runs if r.metrics is not None]
    errors = np.concatenate([m.errors_m for m in good]) if good else np.zeros(0)
    clear = np.concatenate([m.clearances_m for m in good]) if good else np.zeros(0)
    return Row(
        method=runs[0].method,
        ok=len(good),
        routes=len(runs),
        error=am.summarize(errors),
        clearance=am.summarize(clear),
        length_m=float(np.mean([m.length_m for m in good])) if good else float("nan"),
        time_ms=float(np.mean([np.mean(r.times_ms) for r in runs])),
        crossings=int(sum(m.row_crossings for m in good)),
        min_trunk_m=float(min(m.min_trunk_distance_m for m in good))
        if good
        else float("nan"),
    )


# --------------------------------------------------------------------------------------------
# Peers from PyPI, timed on the same cost map and the same legs


def _cells(scene: Scene, route: Route) -> list[tuple[int, int]]:
    geom = scene.orchard_map.cost.geometry
    pts = [route.start[:2], *[tuple(v) for v in route.via], route.goal[:2]]
    cells = []
    for x, y in pts:
        c = geom.world_to_cell(float(x), float(y))
        if c is None:
            raise ValueError(f"route point ({x}, {y}) lies outside the cost map")
        cells.append((int(c[0]), int(c[1])))  # (col, row)
    return cells


def _navfn_weights(cost: np.ndarray, lethal_from: int) -> tuple[np.ndarray, np.ndarray]:
    """NavFn's cell cost (50 + 0.8 c) / 50 for passable cells, and the blocked mask."""
    blocked = cost >= lethal_from
    w = (50.0 + 0.8 * np.minimum(cost, 252).astype(np.float64)) / 50.0
    return w, blocked


Solver = Callable[[tuple[int, int], tuple[int, int]], bool]


def peer_planners() -> dict[str, Callable[[np.ndarray, int], Solver]]:
    """The installed peers: name → prepare(cost (H, W) uint8, lethal_from) → solve(a, b).

    ``prepare`` converts the cost map into the peer's input once (not timed); ``solve`` plans
    between two cells ``(col, row)`` and says whether it found a path (timed).
    """
    peers: dict[str, Callable[[np.ndarray, int], Solver]] = {}
    try:
        import pyastar2d

        def prep_pyastar2d(cost: np.ndarray, lethal_from: int) -> Solver:
            w, blocked = _navfn_weights(cost, lethal_from)
            w32 = w.astype(np.float32)
            w32[blocked] = np.inf

            def solve(a: tuple[int, int], b: tuple[int, int]) -> bool:
                path = pyastar2d.astar_path(w32, (a[1], a[0]), (b[1], b[0]), allow_diagonal=True)
                return path is not None

            return solve

        peers["pyastar2d (A*)"] = prep_pyastar2d
    except ImportError:
        pass
    try:
        import tcod.path

        def prep_tcod(cost: np.ndarray, lethal_from: int) -> Solver:
            w, blocked = _navfn_weights(cost, lethal_from)
            icost = np.round(w * 50).astype(np.int32)  # integer costs: 50 + 0.8 c
            icost[blocked] = 0
            astar = tcod.path.AStar(icost, diagonal=1.41)

            def solve(a: tuple[int, int], b: tuple[int, int]) -> bool:
                return len(astar.get_path(a[1], a[0], b[1], b[0])) > 0

            return solve

        peers["tcod.path (A*)"] = prep_tcod
    except ImportError:
        pass
    try:
        from pathplanning import plan_discrete
        from pathplanning.core.contracts import DiscreteProblem
        from pathplanning.spaces import TerrainCostGrid2D

        def prep_pathplanning(cost: np.ndarray, lethal_from: int) -> Solver:
            w, blocked = _navfn_weights(cost, lethal_from)
            grid = TerrainCostGrid2D(w, occupancy=blocked)

            def solve(a: tuple[int, int], b: tuple[int, int]) -> bool:
                problem = DiscreteProblem(graph=grid, start=a, goal=b)
                return bool(plan_discrete(problem, planner="theta_star").success)

            return solve

        peers["pathplanning (Theta*)"] = prep_pathplanning
    except ImportError:
        pass
    return peers


def time_peers(scene: Scene, repeats: int, lethal_from: int) -> dict[str, tuple[float, int]]:
    """Mean wall time [ms] per route of each installed peer, and how many routes it solved."""
    cost = np.asarray(scene.orchard_map.cost.data)
    out = {}
    for name, prepare in peer_planners().items():
        solve = prepare(cost, lethal_from)
        times, solved = [], 0
        for route in scene.routes:
            cells = _cells(scene, route)
            t_route = []
            ok = True
            for _ in range(max(1, repeats)):
                t0 = time.perf_counter()
                ok = all([solve(a, b) for a, b in zip(cells, cells[1:])])
                t_route.append((time.perf_counter() - t0) * 1e3)
            solved += int(ok)
            times.append(float(np.mean(t_route)))
        out[name] = (float(np.mean(times)), solved)
    return out


# --------------------------------------------------------------------------------------------
# Tables


def _fmt_pm(s: Any, last: str) -> str:
    return f"{s.mean:.2f} (± {s.std:.2f}) / {getattr(s, last):.2f}"


def main_table(rows: list[Row]) -> str:
    """Markdown in the paper's layout, with row crossings and routes solved added."""
    lines = [
        "| Method | Mean (± Std) / Max Error [m] | Length [m] | Mean (± Std) / Min Clearance [m] "
        "| Time [ms] | Row crossings | Solved |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {METHOD_LABELS.get(r.method, r.method)} | {_fmt_pm(r.error, 'max')} | "
            f"{r.length_m:.2f} | {_fmt_pm(r.clearance, 'min')} | {r.time_ms:.2f} | "
            f"{r.crossings} | {r.ok}/{r.routes} |"
        )
    return "\n".join(lines)


def paper_table(name: str) -> str:
    lines = [
        "| Method | Mean (± Std) / Max Error [m] | Length [m] | Mean (± Std) / Min Clearance [m] "
        "| Time [ms] |",
        "|---|---|---|---|---|",
    ]
    for m in METHODS:
        e, es, em, length, c, cs, cm, t = PAPER[name][m]
        lines.append(
            f"| {METHOD_LABELS[m]} | {e:.2f} (± {es:.2f}) / {em:.2f} | {length:.2f} | "
            f"{c:.2f} (± {cs:.2f}) / {cm:.2f} | {t:.2f} |"
        )
    return "\n".join(lines)


def timing_table(rows: list[Row], peers: dict[str, tuple[float, int]]) -> str:
    ref = next(r.time_ms for r in rows if r.method == "agronav")
    lines = ["| Planner | Time per route [ms] | × AGRO-Nav query | Solved |", "|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {METHOD_LABELS.get(r.method, r.method)} | {r.time_ms:.2f} | "
            f"{r.time_ms / ref:.1f} | {r.ok}/{r.routes} |"
        )
    for name, (t, solved) in peers.items():
        lines.append(f"| {name} (PyPI) | {t:.2f} | {t / ref:.1f} | {solved}/{rows[0].routes} |")
    return "\n".join(lines)


def density_table(sweep: dict[float, list[Row]]) -> str:
    dens = sorted(sweep, reverse=True)
    head = "| Method | " + " | ".join(f"density {d:.1f}" for d in dens) + " |"
    lines = [head, "|---|" + "---|" * len(dens)]
    for m in METHODS:
        cells = []
        for d in dens:
            r = next(x for x in sweep[d] if x.method == m)
            cells.append(
                f"{r.error.mean:.2f} / {r.error.max:.2f} / {r.clearance.min:.2f} / {r.crossings}"
            )
        lines.append(f"| {METHOD_LABELS[m]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# The whole benchmark


@dataclass
class Settings:
    """Sizes of the run: the paper's by default, small for --quick."""

    rows: int = 8
    trees: int = 40
    routes: int = 6
    repeats: int = 10  # timing repetitions in the two paper settings
    other_repeats: int = 1  # in the sweep, curved and two-block scenes
    peer_repeats: int = 1
    densities: tuple[float, ...] = (1.0, 0.7, 0.5, 0.3)
    extras: bool = True  # curved rows and two blocks
    robot_radius_m: float = 0.0  # > 0: cells nearer an obstacle are blocked for every planner

    @staticmethod
    def quick() -> Settings:
        return Settings(
            rows=5,
            trees=14,
            routes=2,
            repeats=2,
            other_repeats=1,
            peer_repeats=1,
            densities=(1.0, 0.5),
            extras=False,
        )


@dataclass
class Report:
    scenes: dict[str, Scene]
    runs: dict[str, dict[str, list[RunResult]]]
    rows: dict[str, list[Row]]
    peers: dict[str, tuple[float, int]]
    markdown: str
    seconds: float


def run_table1(settings: Settings | None = None, log: Callable[[str], None] = print) -> Report:
    """Runs every scene and returns the tables (Markdown) and the raw results."""
    s = settings or Settings()
    t_start = time.perf_counter()
    scenes: dict[str, Scene] = {}
    specs: list[tuple[str, str, dict[str, Any]]] = []
    for d in s.densities:
        name = {1.0: "paper100", 0.7: "paper70"}.get(d, f"density{int(round(d * 100))}")
        title = f"straight rows, density {d:.1f}"
        paper = name in ("paper100", "paper70")
        specs.append(
            (name, title, dict(density=d, repeats=s.repeats if paper else s.other_repeats))
        )
    if s.extras:
        specs.append(
            (
                "curved",
                "rows curved at 150 m radius, density 1.0",
                dict(density=1.0, repeats=s.other_repeats, curve_radius_m=150.0),
            )
        )
        specs.append(
            (
                "twoblocks",
                "two blocks (second turned 20°), density 1.0",
                dict(density=1.0, repeats=s.other_repeats, blocks=2),
            )
        )
    runs: dict[str, dict[str, list[RunResult]]] = {}
    rows: dict[str, list[Row]] = {}
    for name, title, kw in specs:
        scene = build_scene(
            name,
            title,
            rows=s.rows,
            trees=s.trees,
            routes=s.routes,
            robot_radius_m=s.robot_radius_m,
            **kw,
        )
        scenes[name] = scene
        runs[name] = run_scene(scene)
        rows[name] = [summarize_runs(runs[name][m]) for m in METHODS]
        log(
            f"{name}: map built in {scene.build_s:.1f} s, {len(scene.routes)} routes planned "
            f"({time.perf_counter() - t_start:.0f} s so far)"
        )
    first = next(iter(scenes))
    peers = time_peers(scenes[first], s.peer_repeats, scenes[first].lethal_from)

    md = []
    geo = f"{s.rows} rows × {s.trees} trees, 4.0 m × 2.5 m"
    for name in scenes:
        sc = scenes[name]
        md.append(
            f"### {name}: {sc.title} ({geo}; {len(sc.routes)} routes, "
            f"{sc.repeats} timing repetitions)\n"
        )
        md.append(main_table(rows[name]) + "\n")
        if name in PAPER and s.rows == 8:
            md.append(f"The paper's figures for this setting:\n\n{paper_table(name)}\n")
    md.append(
        f"### Query time against the grid planners and PyPI peers ({first}, same cost map, "
        "same legs)\n"
    )
    md.append(timing_table(rows[first], peers) + "\n")
    if len(s.densities) > 1:
        md.append("### Density sweep: mean / max error [m] / min clearance [m] / row crossings\n")
        md.append(
            density_table(
                {
                    scenes[n].density: rows[n]
                    for n, _, kw in specs
                    if n in scenes and "curve_radius_m" not in kw and "blocks" not in kw
                }
            )
            + "\n"
        )
    return Report(scenes, runs, rows, peers, "\n".join(md), time.perf_counter() - t_start)
