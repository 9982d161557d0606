# SPDX-License-Identifier: Apache-2.0
"""agronav.Planner from Python, against a tree layout whose true rows we know here."""

from __future__ import annotations

import threading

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
    start = (-3.5, corridor_y(first) - 0.5, 0.0)
    gx = LENGTH + 3.5 if count % 2 == 1 else -3.5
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
        planner.plan((0, 0, 0), (1, 1, 0), via=np.zeros((2, 3)))
    cfg = agronav.PlannerConfig()
    cfg.smoothing_spacing_m = -1.0
    with pytest.raises(ValueError, match="smoothing_spacing_m"):
        agronav.Planner(orchard_map, cfg)


def test_config_defaults_come_from_cpp(orchard_map):
    cfg = agronav.PlannerConfig()
    assert cfg.resample_step_m == pytest.approx(0.05)
    cfg.resample_step_m = 0.1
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
