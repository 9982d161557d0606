# SPDX-License-Identifier: Apache-2.0
"""agronav.Planner from Python, against a tree layout whose true rows we know here."""

from __future__ import annotations

import json
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import agronav

ROWS, TREES, ROW_SP, TREE_SP = 6, 16, 4.0, 2.5
LENGTH = (TREES - 1) * TREE_SP


def corridor_y(c: int) -> float:
    return (c + 0.5) * ROW_SP


@pytest.fixture(scope="module")
def orchard_map():
    x, y = np.meshgrid(np.arange(TREES) * TREE_SP, np.arange(ROWS) * ROW_SP)
    trees = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
    return agronav.build_map_from_trees(trees)


@pytest.fixture(scope="module")
def planner(orchard_map):
    return agronav.Planner(orchard_map)


def serpentine(first: int, count: int = 3):
    """Two via points per corridor choose it and its direction; start and goal in the headlands."""
    via = []
    for k in range(count):
        y = corridor_y(first + k)
        a, b = (0.2, 0.8) if k % 2 == 0 else (0.8, 0.2)
        via += [(a * LENGTH, y + 0.3), (b * LENGTH, y - 0.2)]
    start = (-2.5, corridor_y(first) - 0.5, 0.0)
    gx = LENGTH + 2.5 if count % 2 == 1 else -2.5
    goal = (gx, corridor_y(first + count - 1) + 0.4, np.pi)
    return start, goal, np.array(via)


def distance_to_path(q: np.ndarray, path: np.ndarray) -> float:
    a, b = path[:-1, :2], path[1:, :2]
    d = b - a
    l2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-12)
    t = np.clip(np.einsum("ij,ij->i", q - a, d) / l2, 0, 1)
    return float(np.min(np.linalg.norm(q - (a + t[:, None] * d), axis=1)))


def test_serpentine_is_row_centered_and_exact_at_the_ends(planner):
    start, goal, via = serpentine(1)
    r = planner.plan(start, goal, via)
    assert r.ok, r.message
    assert r.status == agronav.PlanStatus.OK
    assert r.poses.ndim == 2 and r.poses.shape[1] == 3 and r.poses.dtype == np.float64
    assert np.hypot(*(r.poses[0, :2] - start[:2])) < 0.01
    assert np.hypot(*(r.poses[-1, :2] - goal[:2])) < 0.01
    steps = np.linalg.norm(np.diff(r.poses[:, :2], axis=0), axis=1)
    assert steps.max() <= 0.05 + 1e-6
    assert r.length == pytest.approx(steps.sum(), rel=1e-9)
    assert r.fallback_legs == []
    errors = [
        distance_to_path(np.array([f * LENGTH, corridor_y(c)]), r.poses)
        for c in (1, 2, 3)
        for f in np.linspace(0, 1, 11)
    ]
    assert np.mean(errors) <= 0.05
    assert np.max(errors) <= 0.20
    # Never between two trees of a row: |y - row| stays away from every row line inside the block.
    inside = (r.poses[:, 0] > 0) & (r.poses[:, 0] < LENGTH)
    y = r.poses[inside, 1] / ROW_SP
    row_dist = np.abs(y - np.round(y)) * ROW_SP
    assert row_dist.min() >= ROW_SP / 2 - 0.25
    assert r.times.total_ms > 0 and r.times.graph_search_ms > 0
    assert "OK" in repr(r) and "poses" in repr(r)


def test_each_status(planner, orchard_map):
    start, goal, via = serpentine(0, 2)
    trunk = tuple(orchard_map.trunks[5, :2])
    assert planner.plan((-500.0, 0.0, 0.0), goal).status == agronav.PlanStatus.START_OUTSIDE_MAP
    assert planner.plan(start, (0.0, 900.0, 0.0)).status == agronav.PlanStatus.GOAL_OUTSIDE_MAP
    assert planner.plan((*trunk, 0.0), goal).status == agronav.PlanStatus.START_OCCUPIED
    r = planner.plan(start, (*trunk, 0.0))
    assert r.status == agronav.PlanStatus.GOAL_OCCUPIED and not r.ok
    assert r.poses.shape == (0, 3)
    assert "GOAL_OCCUPIED" in repr(r)
    bad_via = np.vstack([via, [[-500.0, 0.0]]])
    assert planner.plan(start, goal, bad_via).status == agronav.PlanStatus.INVALID_VIA
    r = planner.plan(start, goal, via, method="ransac")
    assert r.ok or r.status == agronav.PlanStatus.NO_VALID_PATH


def test_baselines_through_the_same_via_points(planner):
    start, goal, via = serpentine(0, 2)
    for method in ("astar", "thetastar"):
        r = planner.plan(start, goal, via, method=method)
        assert r.ok, r.message
        assert np.hypot(*(r.poses[-1, :2] - goal[:2])) < 0.01
        for v in via:
            assert distance_to_path(v, r.poses) < 0.05
        assert r.times.grid_search_ms > 0


def test_bad_input_raises_value_error(planner, orchard_map):
    with pytest.raises(ValueError, match="method"):
        planner.plan((0, 0, 0), (1, 1, 0), method="dijkstra")
    with pytest.raises(ValueError, match="start"):
        planner.plan((np.nan, 0, 0), (1, 1, 0))
    with pytest.raises(ValueError, match="via"):
        planner.plan((0, 0, 0), (1, 1, 0), via=np.zeros((2, 4)))  # (N, 3) are via poses
    cfg = agronav.PlannerConfig()
    cfg.smoothing.control_spacing_m = -1.0
    with pytest.raises(ValueError, match="smoothing.control_spacing_m"):
        agronav.Planner(orchard_map, cfg)
    with pytest.raises(ValueError, match="did you mean 'max_snap_distance_m'"):
        agronav.PlannerConfig(max_snap_distance=3.0)
    with pytest.raises(ValueError, match="smoothing.cost_margin"):
        agronav.PlannerConfig(smoothing={"cost_margin": "wide"})


def test_config_defaults_come_from_cpp(orchard_map):
    cfg = agronav.PlannerConfig()
    assert cfg.smoothing.resample_step_m == pytest.approx(0.05)
    cfg.smoothing.resample_step_m = 0.1
    by_keyword = agronav.PlannerConfig(smoothing={"resample_step_m": 0.1})
    assert by_keyword.smoothing.resample_step_m == 0.1
    p = agronav.Planner(orchard_map, cfg)
    start, goal, via = serpentine(0, 1)
    r = p.plan(start, goal, via)
    assert r.ok
    assert np.linalg.norm(np.diff(r.poses[:, :2], axis=0), axis=1).max() <= 0.1 + 1e-6
    assert "resample_step_m=0.1" in repr(p.config)


def test_two_threads_plan_at_once_like_serially(planner):
    queries = [serpentine(f) for f in (0, 1, 2)]
    serial = [planner.plan(*q).poses for q in queries]
    results: dict[int, list[np.ndarray]] = {0: [], 1: []}
    barrier = threading.Barrier(2)

    def work(k: int) -> None:
        barrier.wait()
        for _ in range(5):
            for q in queries:
                results[k].append(planner.plan(*q).poses)

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in (0, 1):
        assert len(results[k]) == 15
        for i, poses in enumerate(results[k]):
            np.testing.assert_array_equal(poses, serial[i % 3])


def test_grid_planners_on_a_cost_map():
    geo = agronav.GridGeometry(40, 30, 0.1)
    data = np.zeros((30, 40), dtype=np.uint8)
    data[0:25, 20] = 254  # a wall open at the top
    cost = agronav.CostMap(geo, data)
    for fn in (agronav.astar, agronav.theta_star):
        cells = fn(cost, (5, 5), (35, 5))
        assert cells is not None and cells.shape[1] == 2
        assert tuple(cells[0]) == (5, 5) and tuple(cells[-1]) == (35, 5)
        assert cells[:, 1].max() >= 25  # went over the wall's end
    data[:, 20] = 254
    assert agronav.astar(agronav.CostMap(geo, data), (5, 5), (35, 5)) is None
    with pytest.raises(ValueError, match="goal"):
        agronav.theta_star(cost, (5, 5), (99, 5))


def test_cross_block_route_follows_the_connector_the_map_built():
    # Two 4 x 10 blocks, the second 20 m east of the first and turned by 30 degrees: the map joins
    # them by a connector, so the route between them is a graph route.
    x, y = np.meshgrid(np.arange(10) * TREE_SP, np.arange(4) * ROW_SP)
    a = np.column_stack([x.ravel(), y.ravel()])
    th = np.radians(30.0)
    rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    b = a @ rot.T + np.array([45.0, 0.0])
    trees = np.vstack([a, b])
    m = agronav.build_map_from_trees(np.column_stack([trees, np.full(len(trees), 0.1)]))
    assert m.report.components == 1
    assert m.report.connectors == 1
    assert np.asarray(m.graph.edge_connector).sum() > 0
    p = agronav.Planner(m)
    u = rot[:, 0]
    n = rot[:, 1]
    len_b = 9 * TREE_SP
    via = [
        (0.2 * 22.5, corridor_y(0)),
        (0.8 * 22.5, corridor_y(0)),
        tuple(np.array([45.0, 0.0]) + 0.2 * len_b * u + corridor_y(1) * n),
        tuple(np.array([45.0, 0.0]) + 0.8 * len_b * u + corridor_y(1) * n),
    ]
    r = p.plan((-1.5, corridor_y(0), 0.0), (*via[-1], 0.0), via=via)
    assert r.ok, r.message
    assert r.fallback_legs == []
    assert r.cusps == 0
    assert np.hypot(*(r.poses[-1, :2] - np.array(via[-1]))) < 0.01


def _cli() -> Path:
    root = Path(__file__).resolve().parents[3]
    for exe in (root / "build" / "agronav_plan", root / "install" / "bin" / "agronav_plan"):
        if exe.is_file():
            return exe
    pytest.skip("agronav_plan is not built in ./build nor installed in ./install")


def test_cli_plan_render_and_exit_codes(orchard_map, tmp_path: Path):
    exe = _cli()
    orchard_map.save(str(tmp_path / "m"))
    start, goal, via = serpentine(1)
    args: list[str | Path] = [exe, "plan", tmp_path / "m", "--start", ",".join(map(str, start)),
            "--goal", ",".join(map(str, goal))]
    for v in via:
        args += ["--via", f"{v[0]},{v[1]}"]
    r = subprocess.run([*args, "-o", tmp_path / "p.csv"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "OK" in r.stdout
    csv = np.loadtxt(tmp_path / "p.csv", delimiter=",", skiprows=1)
    assert (tmp_path / "p.csv").read_text().splitlines()[0] == "x,y,yaw,s"
    assert np.hypot(*(csv[0, :2] - start[:2])) < 0.01
    assert np.hypot(*(csv[-1, :2] - goal[:2])) < 0.01
    np.testing.assert_allclose(np.diff(csv[:, 3]),
                               np.linalg.norm(np.diff(csv[:, :2], axis=0), axis=1), atol=2e-4)
    doc = json.loads(subprocess.run([*args, "--json", "--planner", "thetastar"],
                                    capture_output=True, text=True, check=True).stdout)
    assert doc["status"] == "OK" and doc["planner"] == "thetastar" and len(doc["poses"]) > 10
    # No path: exit 1 and the status.
    trunk = orchard_map.trunks[7, :2]
    r = subprocess.run([*args[:6], f"{trunk[0]},{trunk[1]},0"], capture_output=True, text=True)
    assert r.returncode == 1 and "GOAL_OCCUPIED" in r.stdout
    # Bad input: exit 2, one line naming the argument.
    bad_start = list(args)
    bad_start[4] = "1,x"
    for bad, named in ((bad_start, "--start"), ([*args, "--planner", "foo"], "--planner"),
                       ([*args, "--via", "3"], "--via")):
        r = subprocess.run(bad, capture_output=True, text=True)
        assert r.returncode == 2, (bad, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and named in lines[0], r.stderr
    r = subprocess.run([exe, "render", tmp_path / "m", "--path", tmp_path / "p.csv",
                        "-o", tmp_path / "out.png"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_planner_config_yaml_round_trips_and_names_bad_keys(tmp_path):
    cfg = agronav.PlannerConfig(max_snap_distance_m=2.5, obstacles={"allow_unknown": True})
    text = agronav.dump_planner_config(cfg)
    assert "max_snap_distance_m: 2.5" in text and "allow_unknown: true" in text
    path = tmp_path / "planner.yaml"
    path.write_text(text)
    back = agronav.load_planner_config(str(path))
    assert repr(back) == repr(cfg)
    path.write_text("smoothing:\n  control_spacing: 2.0\n")
    with pytest.raises(ValueError, match=r"planner.yaml: smoothing: unknown key 'control_spacing'"):
        agronav.load_planner_config(str(path))
    path.write_text("obstacles:\n  lethal_from: 300\n")
    with pytest.raises(ValueError, match=r"obstacles.lethal_from: must be in \[0, 255\]"):
        agronav.load_planner_config(str(path))
    path.write_text("smoothing:\n  resample_step_m: 0\n")
    with pytest.raises(ValueError, match="resample_step_m must be positive"):
        agronav.load_planner_config(str(path))


def test_serpentines_from_the_headland_take_no_detour_through_another_corridor() -> None:
    """A start in the headland that heads into a corridor, and a goal beyond the last one, often
    lie nearer a headland edge (running 60° across, towards the next corridor) than the corridor
    itself. The route must still enter the corridor the start heads into: before the nearest
    edge along the yaw was tried as well, routes 0 and 4 of Table I's 70 % scene (seed 7) ran
    through two corridors more, 518 and 528 m instead of about 315 m, with no warning."""
    from agronav.bench import table1

    rng = np.random.default_rng(5)
    cases = [(8, 40, 0.7, 7, 3.0, 0.8)]  # Table I's paper70 scene and routes
    for seed in range(10):
        lead, offset = float(rng.uniform(2.0, 4.0)), float(rng.uniform(-1.0, 1.0))
        cases.append((6, 30, float(rng.choice([1.0, 0.7, 0.5])), 20 + seed, lead, offset))
    for rows, trees, density, seed, lead, offset in cases:
        scene = table1.build_scene(
            "s", "s", density=density, rows=rows, trees=trees, routes=1, repeats=1, seed=seed
        )
        for k, route in enumerate(table1.serpentine_routes(scene.truth, 6, lead, offset)):
            res = scene.planner.plan(route.start, route.goal, route.via)
            assert res.ok, (seed, k, res.message)
            lines = [table1._centerline(scene.truth, c) for c in route.corridors]
            corridors = sum(float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum()) for x in lines)
            # Three corridors, two turns between them and the leads: a detour through two more
            # corridors would add twice a corridor's length.
            assert res.length <= corridors + 2 * abs(lead) + 30.0, (
                f"seed {seed}, density {density}, route {k}: {res.length:.1f} m for "
                f"{corridors:.1f} m of corridors"
            )
