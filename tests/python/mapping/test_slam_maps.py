# SPDX-License-Identifier: Apache-2.0
"""The map stage on SLAM-density clouds and on random orchards.

SLAM-like clouds are made here from a simulated orchard the way LIO-SAM maps look (REFERENCES.md):
ground kept at random at a few points per m² with 1 m holes in a quarter of the cells, a voxel
downsample, and far structures and stray returns 50-80 m away that stretch the cloud's bounds.
"""

from __future__ import annotations

import numpy as np
import pytest

import agronav
from agronav.bench.orchards import check_build, random_layout, sweep_config


def _voxel(pts: np.ndarray, leaf: float) -> np.ndarray:
    keys = np.floor(pts / leaf).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return pts[np.sort(first)]


def _slam_like(seed: int, ground_per_m2: float) -> tuple[np.ndarray, agronav.SyntheticOrchard]:
    spec = agronav.orchard_preset("default")
    spec.point_spacing_m = 0.12  # coarse: a test, not a benchmark
    spec.seed = seed
    orchard = agronav.simulate_orchard(spec)
    pts = orchard.cloud.astype(np.float64)
    rng = np.random.default_rng(seed)
    zg = np.array([agronav.orchard_ground_height(spec, x, y) for x, y in pts[:, :2]])
    ground = pts[:, 2] - zg < 0.1
    others = pts[~ground]
    lo, hi = pts[:, :2].min(axis=0), pts[:, :2].max(axis=0)
    area = float(np.prod(hi - lo))
    n = int(ground_per_m2 * area)
    g = np.column_stack([rng.uniform(lo[0], hi[0], n), rng.uniform(lo[1], hi[1], n)])
    cell = np.floor(g).astype(np.int64)
    holes = rng.random((int(hi[0] - lo[0]) + 3, int(hi[1] - lo[1]) + 3)) < 0.25
    keep = ~holes[cell[:, 0] - int(np.floor(lo[0])), cell[:, 1] - int(np.floor(lo[1]))]
    g = g[keep]
    gz = np.array([agronav.orchard_ground_height(spec, x, y) for x, y in g])
    gz += rng.normal(0.0, 0.02, len(gz))
    cloud = np.vstack([others, np.column_stack([g, gz])])
    cloud = _voxel(cloud, 0.1)
    # Far structures: a building 60 m beyond the block, a fence, stray returns 50-80 m away.
    c = 0.5 * (lo + hi)
    bx = rng.uniform(-5, 5, 3000) + c[0] + 60.0 + (hi[0] - lo[0]) / 2
    by = rng.uniform(-8, 8, 3000) + c[1]
    building = np.column_stack([bx, by, rng.uniform(0, 6, 3000)])
    fx = np.linspace(lo[0], hi[0], 2000)
    fence = np.column_stack([fx, np.full_like(fx, hi[1] + 55.0), rng.uniform(0, 1.5, 2000)])
    ang = rng.uniform(0, 2 * np.pi, 300)
    r = rng.uniform(50, 80, 300)
    stray = np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang),
                             rng.uniform(-2, 10, 300)])
    cloud = np.vstack([cloud, building, fence, stray]).astype(np.float32)
    return cloud, orchard


# Below about 12 ground points per m2 the ground estimate under the trees rises onto the trunks
# (a tree's 1 m cell holds a few ground points among hundreds of others) and trunks are lost;
# the free-space figures hold there too, but the rows this test checks first do not.
@pytest.mark.parametrize("ground_per_m2", [12.0, 25.0])
def test_sparse_ground_reads_free_inside_the_orchard_and_the_grid_ignores_outliers(
    ground_per_m2: float,
):
    cloud, orchard = _slam_like(3, ground_per_m2)
    m = agronav.build_map(cloud)
    rep = m.report
    truth = orchard.truth
    assert len(m.rows) == len(truth.rows)
    # Unknown means unsurveyed: at most 1 % of the orchard (the hull of its rows' trunks and the
    # graph).
    assert rep.unknown_inside <= 0.01, rep.unknown_inside
    # A start in the headland, 4 m before the rows' start, is free (not START_OCCUPIED).
    geo = m.occupancy.geometry
    x0 = truth.trees[:, 0].min() - 4.0
    ys = np.linspace(truth.trees[:, 1].min(), truth.trees[:, 1].max(), 9)
    occ = m.occupancy.data
    cells = [geo.world_to_cell(x0, y) for y in ys]
    assert all(occ[r, c] == 0 for c, r in cells)
    # The grid covers the orchard, not the far structures; the report says what was cropped.
    tlo, thi = truth.trees[:, :2].min(axis=0), truth.trees[:, :2].max(axis=0)
    glo, ghi = np.array(rep.grid_extent_m[:2]), np.array(rep.grid_extent_m[2:])
    reach = m.config.grid.crop_margin_m + m.config.grid.margin_m + 3.0
    assert np.all(glo >= tlo - reach) and np.all(ghi <= thi + reach)
    assert rep.cropped_points >= 5000  # the building, the fence and the stray returns
    clo, chi = np.array(rep.cloud_extent_m[:2]), np.array(rep.cloud_extent_m[2:])
    assert np.all(chi - clo > ghi - glo + 40.0)
    assert rep.ground_spacing_m > 0.15


def test_canopy_above_the_robot_leaves_a_corridor_passable():
    # Ground every 5 cm over 6 x 4 m; two trunks at y = 0 and y = 4; a canopy slab at 1.7-2.5 m
    # overhanging the whole corridor between them.
    xs, ys = np.meshgrid(np.arange(0, 6, 0.05), np.arange(0, 4, 0.05))
    ground = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)])
    trunk = np.array([[3.0, y, z] for y in (0.0, 4.0) for z in np.arange(0.3, 1.4, 0.05)])
    canopy = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 1.8)])
    cloud = np.vstack([ground, trunk, canopy]).astype(np.float32)
    gm = agronav.estimate_ground(cloud)
    cfg = agronav.GridConfig()
    assert cfg.obstacle_max_m < 1.8  # the default band ends below that canopy
    occ = agronav.build_occupancy(cloud, gm, cfg)
    geo = occ.geometry
    for y in np.arange(0.5, 3.5, 0.25):
        c, r = geo.world_to_cell(3.0, y)
        assert occ.data[r, c] == 0, y
    c, r = geo.world_to_cell(3.0, 0.0)
    assert occ.data[r, c] == 100
    # A robot taller than the canopy's underside (band up to 2.0 m) sees the corridor blocked.
    cfg.obstacle_max_m = 2.0
    low = agronav.build_occupancy(cloud, gm, cfg)
    c, r = geo.world_to_cell(3.0, 2.0)
    assert low.data[r, c] == 100


def test_random_orchards_give_their_rows_corridors_and_one_component_per_block():
    results = [check_build(random_layout(seed), sweep_config()) for seed in range(1000, 1040)]
    bad = [r for r in results if not r["ok"]]
    # The benchmark (benchmarks/orchard_sweep.py) gives the rate over 300 and more; this guards
    # it: 2 of these 40 fail today (rows split or merged on sparse, curved blocks).
    assert len(bad) <= 2, "\n".join(f"{r['layout']}: {r['why']}" for r in bad)
    # Each of the others tells its user, who has no truth, that something is wrong: a warning in
    # the map's report, or a build that fails with its reason.
    for r in bad:
        told = r.get("warnings") or r["why"].startswith("build failed")
        assert told, f"{r['layout']}: {r['why']}, and the map's report warns of nothing"


def test_map_report_warns_about_what_a_field_user_should_check():
    rng = np.random.default_rng(7)
    rows = []
    for i in range(4):
        x = np.arange(0.0, 60.0, 2.0)
        if i == 1:
            x = x[(x < 20.0) | (x > 34.0)]  # a long gap
        if i == 3:
            x = x[:6]  # a short row
        rows.append(np.column_stack([x, np.full_like(x, 4.0 * i)]))
    trees = np.vstack(rows) + rng.normal(0, 0.03, (sum(len(r) for r in rows), 2))
    m = agronav.build_map_from_trees(trees)
    w = "\n".join(m.report.warnings)
    assert "row 1 has a gap of" in w
    assert "row 3 has 6 trunks" in w
    assert m.report.unknown_inside == 0.0
    assert "unknown" not in w and "components" not in w
    assert "one line" not in w and "share no corridor" not in w


def test_map_report_names_rows_in_two_parts_and_rows_that_share_no_corridor():
    def row(x0: float, x1: float, y: float) -> np.ndarray:
        x = np.arange(x0, x1 + 1e-9, 2.0)
        return np.column_stack([x, np.full_like(x, y)])

    # Row 1 in two parts 4 m apart, the second 0.9 m to the side of the first (too far for row
    # fitting to join them); the last two rows side by side 4 m apart, one ending 2 m before the
    # other begins.
    rows = [row(0, 60, 0.0), row(0, 26, 4.0), row(30, 60, 4.9), row(0, 60, 8.0),
            row(0, 30, 12.0), row(32, 60, 16.0)]
    m = agronav.build_map_from_trees(np.vstack(rows))
    w = "\n".join(m.report.warnings)
    assert "lie on one line, 4.1 m apart end to end: one row in two parts?" in w, w
    assert "4.0 m apart but share no corridor: they do not overlap along the rows (their ends are" \
        " 2.0 m apart" in w, w
    assert "belong to no row" not in w, w
    # A last row of 3 trees, too few for a row (min_trunks 4): 3 trunks among the rows in none.
    m = agronav.build_map_from_trees(np.vstack(rows + [row(40, 44, 20.0)]))
    w = "\n".join(m.report.warnings)
    assert "3 trunks among the rows belong to no row: a row of few trees left out?" in w, w


def _serpentine_errors_on_slam_half(seed: int) -> list[float]:
    """Builds the slam preset at density 0.5 with 8 ground points per m² (far structures
    included), checks the map, plans a three-corridor serpentine and returns its row-center
    errors [m]."""
    spec = agronav.orchard_preset("slam_half")
    spec.seed = seed
    spec.ground_points_per_m2 = 8.0
    orchard = agronav.simulate_orchard(spec)
    truth = orchard.truth
    m = agronav.build_map(orchard.cloud)
    rep = m.report
    assert len(m.rows) == len(truth.rows)
    assert len(m.graph.corridors) == len(truth.corridors)
    assert rep.components == 1
    # Unknown means unsurveyed: the far structures' posts (trunks in no row) neither stretch the
    # orchard whose unknown share is reported nor the grid.
    assert rep.unknown_inside <= 0.01, rep.unknown_inside
    trees = truth.trees[:, :2]
    lo, hi = trees.min(axis=0), trees.max(axis=0)
    ext = rep.grid_extent_m
    assert ext[0] >= lo[0] - 20.0 and ext[2] <= hi[0] + 20.0
    assert ext[1] >= lo[1] - 20.0 and ext[3] <= hi[1] + 20.0
    assert rep.cropped_points > 0
    # Recall within 0.3 m.
    found = np.asarray(m.trunks)[:, :2]
    d = np.linalg.norm(trees[:, None, :] - found[None, :, :], axis=2)
    assert np.mean(d.min(axis=1) <= 0.3) >= 0.9  # per seed; 0.93-0.95 pooled (benchmark)
    # A serpentine through corridors 0-2 from the west headland to the east headland, with the
    # default planner: start and goal 4 m beyond the rows' ends are free.
    lines = [np.asarray(c.centerline)[:, :2] for c in truth.corridors[:3]]
    x0, x1 = lo[0] - 4.0, hi[0] + 4.0
    via = []
    for k, line in enumerate(lines):
        a, b = (0.25, 0.75) if k % 2 == 0 else (0.75, 0.25)
        via += [line[0] + a * (line[-1] - line[0]), line[0] + b * (line[-1] - line[0])]
    start = (x0, float(lines[0][0, 1]), 0.0)
    goal = (x1, float(lines[2][-1, 1]), 0.0)
    r = agronav.Planner(m).plan(start, goal, np.array(via))
    assert r.ok, r.message
    metrics = agronav.eval.evaluate_path(r.poses, truth, corridors=[0, 1, 2])
    assert metrics.row_crossings == 0
    # Row-center error where the corridor is a corridor: 11 points along each true centerline
    # over the stretch where both of its rows stand (at density 0.5 a row may start with 4
    # missing trees, and the route rightly turns there).
    extents = agronav.eval.truth_row_extents(truth)
    errors = []
    for k in range(3):
        xa = [extents[j][:, 0] for j in (k, k + 1)]
        xs = np.linspace(max(x.min() for x in xa), min(x.max() for x in xa), 11)
        y = float(lines[k][0, 1])
        for x in xs:
            errors.append(np.min(np.hypot(r.poses[:, 0] - x, r.poses[:, 1] - y)))
    return errors


def test_half_density_slam_maps_with_sparse_ground_plan_a_serpentine_between_headlands():
    errors = {seed: _serpentine_errors_on_slam_half(seed) for seed in range(1, 9)}
    pooled = [e for errs in errors.values() for e in errs]
    # 0.02-0.03 m on 7 of these seeds; seed 2 has 0.05 m with one stretch 0.23 m off.
    assert np.mean(pooled) <= 0.05, {s: np.mean(e) for s, e in errors.items()}
    assert max(pooled) <= 0.3
