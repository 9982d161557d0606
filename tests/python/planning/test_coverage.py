# SPDX-License-Identifier: Apache-2.0
"""Coverage routes on simulated orchards, checked against their ground truth: every corridor
driven once end to end, no row crossed, the turning radius kept, no reversal, turns in free
space."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import agronav

PRESETS = ["default", "curved", "two_blocks", "slam"]


@functools.cache
def built(preset: str):
    orchard = agronav.simulate_orchard(agronav.orchard_preset(preset))
    return orchard, agronav.build_map(orchard.cloud)


def start_of(m) -> np.ndarray:
    """3 m out in the headland before the first corridor of the first block, facing it."""
    c = m.graph.corridors[agronav.corridor_blocks(m.graph)[0][0]]
    nodes = np.asarray(m.graph.nodes)[c.nodes]
    d = nodes[5] - nodes[0]
    d /= np.linalg.norm(d)
    p = nodes[0] - 3.0 * d
    return np.array([p[0], p[1], np.arctan2(d[1], d[0])])


def crossings(path: np.ndarray, lines) -> int:
    """Path steps that cross a true tree-row line."""
    n = 0
    p, q = path[:-1, :2], path[1:, :2]
    for line in lines:
        line = np.asarray(line)
        for a, b in zip(line[:-1], line[1:]):

            def side(u, s, t):
                return (t[..., 0] - s[..., 0]) * (u[..., 1] - s[..., 1]) - (
                    t[..., 1] - s[..., 1]
                ) * (u[..., 0] - s[..., 0])

            d1, d2 = side(p, a, b), side(q, a, b)
            d3, d4 = side(a, p, q), side(b, p, q)
            n += int(np.count_nonzero((d1 * d2 < 0) & (d3 * d4 < 0)))
    return n


def reversals(path: np.ndarray) -> int:
    """Consecutive steps more than 90 degrees apart."""
    d = np.diff(path[:, :2], axis=0)
    return int(np.count_nonzero(np.einsum("ij,ij->i", d[:-1], d[1:]) < 0))


def tightest_radius(path: np.ndarray, window: float = 0.3) -> float:
    """Arc length over the change of heading across each window of path [m]."""
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path[:, :2], axis=0).T))])
    yaw = np.unwrap(path[:, 2])
    j = np.searchsorted(s, s + window)
    ok = j < len(s)
    ds = s[j[ok]] - s[ok]
    dyaw = np.abs(yaw[j[ok]] - yaw[ok])
    with np.errstate(divide="ignore"):
        r = np.where(dyaw > 1e-9, ds / dyaw, np.inf)
    return float(r.min())


def driven_once(m, r) -> None:
    """Each corridor's centerline points lie within 0.05 m of its row poses, and the route comes
    near the corridor's midpoint in one pass only."""
    poses = r.poses
    for c in r.order:
        cor = m.graph.corridors[c]
        row = poses[r.pose_corridor == c]
        assert len(row) > 0, c
        nodes = np.asarray(m.graph.nodes)[cor.nodes]
        for p in np.asarray(cor.centerline):
            # reference points of the corridor that its nodes span (the centerline may reach a
            # little beyond the outermost node where a row runs on)
            along = (p - nodes[0]) @ (nodes[-1] - nodes[0]) / np.sum((nodes[-1] - nodes[0]) ** 2)
            if not 0.0 <= along <= 1.0:
                continue
            assert np.hypot(*(row[:, :2] - p).T).min() <= 0.05, (c, p)
        mid = nodes[len(nodes) // 2]
        near = np.hypot(*(poses[:, :2] - mid).T) < 0.5 * cor.spacing_m
        passes = np.count_nonzero(np.diff(near.astype(int)) == 1) + int(near[0])
        assert passes == 1, (c, passes)


def turns_in_free_space(planner, r) -> None:
    cost = planner.planning_cost()
    g = cost.geometry
    data = np.asarray(cost.data).reshape(g.height, g.width)
    turn = r.poses[r.pose_kind == int(agronav.SegmentKind.TURN)]
    col = np.floor((turn[:, 0] - g.origin_x_m) / g.resolution_m).astype(int)
    row = np.floor((turn[:, 1] - g.origin_y_m) / g.resolution_m).astype(int)
    assert (
        (col >= 0).all() and (col < g.width).all() and (row >= 0).all() and (row < g.height).all()
    )
    values = data[row, col]
    assert (values < planner.config.obstacles.lethal_from).all()
    assert not (values == 255).any()


def inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd rule for many points in one polygon."""
    x, y = points[:, 0][:, None], points[:, 1][:, None]
    a, b = polygon, np.roll(polygon, -1, axis=0)
    crosses = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return np.count_nonzero(crosses & (x < at), axis=1) % 2 == 1


def turns_outside_corridors(orchard, r) -> None:
    """No turn pose lies between the two true tree rows of any corridor."""
    turn = r.poses[r.pose_kind == int(agronav.SegmentKind.TURN), :2]
    rows = orchard.truth.rows
    for c in orchard.truth.corridors:
        a, b = np.asarray(rows[c.row_a].line), np.asarray(rows[c.row_b].line)
        if np.dot(a[-1] - a[0], b[-1] - b[0]) > 0:
            b = b[::-1]
        polygon = np.vstack([a, b])
        assert not inside(turn, polygon).any(), (c.row_a, c.row_b)


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("order", ["snake", "skip:1", "shortest"])
def test_forward_coverage_drives_every_corridor_once(preset: str, order: str) -> None:
    orchard, m = built(preset)
    planner = agronav.Planner(m)
    radius = 1.5
    r = planner.cover(start_of(m), order=order, min_turning_radius_m=radius)
    assert r.ok, r.message
    assert sorted(r.order) == list(range(len(m.graph.corridors)))
    driven_once(m, r)
    assert crossings(r.poses, [row.line for row in orchard.truth.rows]) == 0
    assert r.cusps == 0 and reversals(r.poses) == 0
    assert tightest_radius(r.poses) >= 0.95 * radius
    assert r.metrics.min_turn_radius_m >= 0.95 * radius
    turns_in_free_space(planner, r)
    turns_outside_corridors(orchard, r)
    assert r.metrics.turns + r.metrics.transits == len(r.order)  # + the way from the start
    np.testing.assert_allclose(
        r.metrics.row_length_m + r.metrics.turn_length_m + r.metrics.transit_length_m,
        r.length,
        rtol=0.01,
    )
    kinds = set(np.unique(r.pose_kind).tolist())
    assert kinds <= {0, 1, 2} and 0 in kinds and 1 in kinds


@pytest.mark.parametrize("preset", PRESETS)
def test_reversing_turns_are_allowed_only_when_asked(preset: str) -> None:
    orchard, m = built(preset)
    planner = agronav.Planner(m)
    r = planner.cover(start_of(m), min_turning_radius_m=3.0, allow_reverse=True)
    assert r.ok, r.message
    driven_once(m, r)
    assert crossings(r.poses, [row.line for row in orchard.truth.rows]) == 0
    turns_in_free_space(planner, r)
    assert r.cusps > 0  # three-point turns: 3 m does not turn round in a 4-5 m headland pass


def test_a_3_m_radius_blocks_snake_with_4_m_rows_and_skip_1_succeeds() -> None:
    orchard, m = built("default")
    spacing = np.median([c.spacing_m for c in m.graph.corridors])
    assert 3.5 < spacing < 4.5
    planner = agronav.Planner(m)
    snake = planner.cover(start_of(m), order="snake", min_turning_radius_m=3.0)
    assert not snake.ok
    n = len(m.graph.corridors)
    assert f"{n - 1} turn(s) cannot be driven" in snake.message  # every turn of the snake
    assert (
        "corridor 1 to corridor 0" in snake.message or "corridor 0 to corridor 1" in snake.message
    )
    skip = planner.cover(start_of(m), order="skip:1", min_turning_radius_m=3.0)
    assert skip.ok, skip.message
    assert all(abs(a - b) >= 2 for a, b in zip(skip.order, skip.order[1:]))
    driven_once(m, skip)
    assert skip.cusps == 0 and reversals(skip.poses) == 0
    assert tightest_radius(skip.poses) >= 0.95 * 3.0
    assert crossings(skip.poses, [row.line for row in orchard.truth.rows]) == 0


def test_selection_goal_and_given_order() -> None:
    _, m = built("two_blocks")
    planner = agronav.Planner(m)
    blocks = agronav.corridor_blocks(m.graph)
    assert len(blocks) == 2 and sum(map(len, blocks)) == len(m.graph.corridors)
    start = start_of(m)
    r = planner.cover(start, blocks=[1], min_turning_radius_m=1.5)
    assert r.ok, r.message
    assert sorted(r.order) == sorted(blocks[1])
    given = [blocks[0][2], blocks[0][0], blocks[0][1]]
    goal = (start[0], start[1], start[2] + np.pi)
    g = planner.cover(start, corridors=given, order="given", goal=goal)
    assert g.ok, g.message
    assert g.order == given
    np.testing.assert_allclose(g.poses[-1], goal, atol=1e-6)
    # A region around the first block's midpoints selects that block.
    mids = np.array(
        [np.asarray(m.graph.nodes)[m.graph.corridors[c].nodes].mean(axis=0) for c in blocks[0]]
    )
    lo, hi = mids.min(axis=0) - 1.0, mids.max(axis=0) + 1.0
    region = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    assert sorted(planner.cover(start, region=region).order) == sorted(blocks[0])
    with pytest.raises(ValueError, match="corridor 99 does not exist"):
        planner.cover(start, corridors=[99])
    with pytest.raises(ValueError, match="block 5 does not exist"):
        planner.cover(start, blocks=[5])
    with pytest.raises(ValueError, match="'zigzag' is not one of"):
        planner.cover(start, order="zigzag")
    with pytest.raises(ValueError, match="min_turning_radius_m"):
        planner.cover(start, min_turning_radius_m=-1.0)
    with pytest.raises(ValueError, match="not finite"):
        planner.cover((np.nan, 0.0, 0.0))


def test_shortest_heuristic_is_near_the_exact_order() -> None:
    for rows, seed in [(5, 1), (7, 2), (9, 3), (11, 4)]:
        rng = np.random.default_rng(seed)
        spacing = rng.uniform(3.0, 5.0)
        x, y = np.meshgrid(np.arange(14) * 2.0, np.arange(rows) * spacing)
        trees = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.1)])
        m = agronav.build_map_from_trees(trees)
        planner = agronav.Planner(m)
        start = (-4.0, 0.5 * spacing, 0.0)
        radius = float(rng.uniform(1.0, 3.0))
        exact = planner.cover(
            start, order="shortest", min_turning_radius_m=radius, exact_max_corridors=16
        )
        heuristic = planner.cover(
            start, order="shortest", min_turning_radius_m=radius, exact_max_corridors=0
        )
        assert exact.ok and heuristic.ok, (exact.message, heuristic.message)
        assert exact.metrics.order_cost_m <= heuristic.metrics.order_cost_m + 1e-9
        assert heuristic.metrics.order_cost_m <= 1.05 * exact.metrics.order_cost_m, (rows, radius)


def test_render_colours_the_turns(tmp_path) -> None:
    _, m = built("default")
    r = agronav.Planner(m).cover(start_of(m), min_turning_radius_m=1.5)
    image = agronav.render(m, r, output=tmp_path / "cover.png", legend=False)
    plain = agronav.render(m, path=r.poses, start=r.poses[0], goal=r.poses[-1], legend=False)
    assert image.shape == plain.shape
    cyan = np.all(image == np.array([20, 170, 230], dtype=np.uint8), axis=-1)
    assert (
        cyan.sum() > 100
        and np.all(plain == np.array([20, 170, 230], dtype=np.uint8), axis=-1).sum() == 0
    )
    assert (tmp_path / "cover.png").stat().st_size > 1000


def test_the_corridor_check_sees_a_turn_inside_a_corridor() -> None:
    orchard, _ = built("default")
    rows = orchard.truth.rows
    c = orchard.truth.corridors[0]
    a, b = np.asarray(rows[c.row_a].line), np.asarray(rows[c.row_b].line)
    mid = 0.25 * (a[0] + a[-1] + b[0] + b[-1])
    polygon = np.vstack([a, b[::-1] if np.dot(a[-1] - a[0], b[-1] - b[0]) > 0 else b])
    assert inside(np.array([mid, mid + 1000.0]), polygon).tolist() == [True, False]


def test_riseholme_polytunnel_is_covered_leg_by_leg(real) -> None:
    # The real polytunnel map (LCAS Riseholme): 8 corridors between 9 leg lines of poles, about
    # 3 m apart. Start below the tunnels facing them.
    grid, _ = agronav.read_nav2_map(real("polytunnel_maps/riseholme.yaml"))
    m = agronav.build_map_from_occupancy(grid)
    assert len(m.graph.corridors) == 8
    planner = agronav.Planner(m)
    r = planner.cover((42.0, 31.0, 1.6), order="snake", min_turning_radius_m=1.0)
    assert r.ok, r.message
    assert sorted(r.order) == list(range(8))
    driven_once(m, r)
    assert r.cusps == 0 and reversals(r.poses) == 0
    turns_in_free_space(planner, r)
    # A 2 m radius needs 4 m between corridors driven one after another: the snake cannot, and
    # says which turn.
    wide = planner.cover((42.0, 31.0, 1.6), order="snake", min_turning_radius_m=2.0)
    assert not wide.ok and "cannot be driven" in wide.message
