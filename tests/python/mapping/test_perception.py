# SPDX-License-Identifier: Apache-2.0
"""Synthetic orchards, the ground model and trunk detection from Python, against ground truth."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import agronav

ROOT = Path(__file__).resolve().parents[3]


def score(found: np.ndarray, trees: np.ndarray, gate: float = 0.3):
    """One-to-one matching (closest pairs first): recall, precision, centre RMSE [m]."""
    if len(found) == 0:
        return 0.0, 1.0, 0.0
    d = np.linalg.norm(found[:, None, :2] - trees[None, :, :2], axis=2)
    pairs = sorted(zip(*np.nonzero(d <= gate)), key=lambda ij: d[ij])
    used_f, used_t, errs = set(), set(), []
    for i, j in pairs:
        if i in used_f or j in used_t:
            continue
        used_f.add(i)
        used_t.add(j)
        errs.append(d[i, j])
    m = len(errs)
    rmse = float(np.sqrt(np.mean(np.square(errs)))) if m else 0.0
    return m / len(trees), m / len(found), rmse


def scene(preset: str, spacing: float = 0.1, **overrides) -> agronav.OrchardSpec:
    spec = agronav.orchard_preset(preset)
    spec.point_spacing_m = spacing
    for k, v in overrides.items():
        setattr(spec, k, v)
    return spec


def half_default(**overrides) -> agronav.OrchardSpec:
    """4 rows x 20 trees of the default orchard (slope, undulation, clutter, outliers)."""
    spec = scene("default", **overrides)
    block = spec.blocks[0]
    block.rows, block.trees_per_row = 4, 20
    spec.blocks = [block]
    return spec


def rotated_small() -> agronav.OrchardSpec:
    spec = scene("rotated")
    block = spec.blocks[0]
    block.rows, block.trees_per_row = 5, 20
    spec.blocks = [block]
    return spec


@pytest.mark.parametrize(
    "name,spec",
    [
        ("full", half_default()),
        ("density70", half_default(density=0.7)),
        ("rotated", rotated_small()),
    ],
)
def test_trunks_match_the_truth(name, spec):
    orchard = agronav.simulate_orchard(spec)
    assert orchard.cloud.dtype == np.float32 and orchard.cloud.shape[1] == 3
    trunks, stats = agronav.detect_trunks(orchard.cloud, return_stats=True)
    assert trunks.shape[1] == 4
    recall, precision, rmse = score(trunks, orchard.truth.trees)
    assert recall >= 0.98, name
    assert precision >= 0.98, name
    assert rmse <= 0.05, name
    assert stats.input_points == len(orchard.cloud)
    assert np.all(trunks[:, 3] > 0)


def test_same_seed_same_orchard():
    spec = agronav.orchard_preset("small")
    a = agronav.simulate_orchard(spec)
    b = agronav.simulate_orchard(spec)
    np.testing.assert_array_equal(a.cloud, b.cloud)
    np.testing.assert_array_equal(a.truth.trees, b.truth.trees)
    spec.seed = 99
    c = agronav.simulate_orchard(spec)
    assert c.cloud.shape != a.cloud.shape or not np.array_equal(c.cloud, a.cloud)


def test_truth_rows_and_corridors():
    orchard = agronav.simulate_orchard(agronav.orchard_preset("small"))
    t = orchard.truth
    assert len(t.rows) == 4 and len(t.corridors) == 3
    for c in t.corridors:
        a, b = t.rows[c.row_a].line, t.rows[c.row_b].line
        np.testing.assert_allclose(c.centerline, 0.5 * (a + b), atol=1e-9)
        assert c.spacing_m == pytest.approx(4.0)
    # every tree lies on its row (straight rows: distance to the line through both ends)
    for (x, y, _), (_blk, row) in zip(t.trees, t.tree_block_row):
        p0, p1 = t.rows[row].line
        d = p1 - p0
        dist = abs(d[0] * (y - p0[1]) - d[1] * (x - p0[0])) / np.linalg.norm(d)
        assert dist < 1e-6
    assert json.loads(t.to_json())["trunks"][0]["radius"] == pytest.approx(t.trees[0, 2])
    assert t.tree_list[0].radius_m == pytest.approx(t.trees[0, 2])


def test_ground_follows_the_terrain():
    spec = half_default(ground_slope=0.1, undulation_m=0.3)
    orchard = agronav.simulate_orchard(spec)
    ground = agronav.estimate_ground(orchard.cloud)
    xs, ys = np.meshgrid(np.linspace(0, 47, 25), np.linspace(0, 12, 9))
    err = [
        ground.height_at(x, y) - agronav.orchard_ground_height(spec, x, y)
        for x, y in zip(xs.ravel(), ys.ravel())
    ]
    assert float(np.sqrt(np.mean(np.square(err)))) < 0.05


def test_detection_on_a_shared_ground_model():
    orchard = agronav.simulate_orchard(half_default())
    ground = agronav.estimate_ground(orchard.cloud)
    trunks, stats = agronav.detect_trunks(orchard.cloud, ground=ground, return_stats=True)
    assert stats.ground_ms == 0.0
    recall, precision, rmse = score(trunks, orchard.truth.trees)
    assert recall >= 0.98 and precision >= 0.98 and rmse <= 0.05


def test_defaults_come_from_cpp():
    c = agronav.TrunkDetectorConfig()
    assert isinstance(c, agronav._core.TrunkDetectorConfig)
    assert 0.0 < c.band_min_m < c.band_max_m
    assert isinstance(c.ground, agronav.GroundConfig)
    c.band_max_m = 1.0
    assert "band_max_m=1" in repr(c)
    assert agronav.OrchardSpec().blocks[0].rows == 8


def test_nan_points_are_dropped_and_counted():
    orchard = agronav.simulate_orchard(agronav.orchard_preset("small"))
    cloud = orchard.cloud.copy()
    cloud[::101, 2] = np.nan
    cloud[1::211, 0] = np.inf
    expected = int(np.count_nonzero(~np.isfinite(cloud).all(axis=1)))
    trunks, stats = agronav.detect_trunks(cloud, return_stats=True)
    assert stats.dropped_points == expected
    recall, precision, _ = score(trunks, orchard.truth.trees)
    assert recall >= 0.95 and precision >= 0.95


def test_bad_input_raises_value_error_naming_it():
    with pytest.raises(ValueError, match="cloud"):
        agronav.detect_trunks(np.zeros((0, 3), np.float32))
    with pytest.raises(ValueError, match="cloud"):
        agronav.detect_trunks(np.zeros((10, 2), np.float32))
    with pytest.raises(ValueError, match="nope"):
        agronav.orchard_preset("nope")
    spec = agronav.orchard_preset("small")
    spec.density = 2.0
    with pytest.raises(ValueError, match="density"):
        agronav.simulate_orchard(spec)


def test_two_threads_detect_at_once():
    orchard = agronav.simulate_orchard(agronav.orchard_preset("small"))
    results = [None, None]

    def run(i):
        results[i] = agronav.detect_trunks(orchard.cloud)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    np.testing.assert_array_equal(results[0], results[1])


# ---- the simulate command --------------------------------------------------------------------


@pytest.fixture
def cli() -> Path:
    candidates = [
        os.environ.get("AGRONAV_PLAN"),
        ROOT / "install" / "bin" / "agronav_plan",
        ROOT / "build" / "agronav_plan",
        shutil.which("agronav_plan"),
    ]
    for c in candidates:
        if c and Path(c).exists():
            return Path(c)
    pytest.skip("agronav_plan not found (set AGRONAV_PLAN or run scripts/setup.sh)")


def test_simulate_writes_cloud_and_truth(cli, tmp_path):
    out = tmp_path / "orchard"
    r = subprocess.run(
        [cli, "simulate", "-o", out, "--preset", "small", "--seed", "5"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    cloud = agronav.read_cloud(out / "cloud.pcd")
    assert agronav.inspect_cloud(out / "cloud.pcd").format == "pcd/binary"
    spec = agronav.orchard_preset("small")
    spec.seed = 5
    expected = agronav.simulate_orchard(spec)
    np.testing.assert_array_equal(cloud, expected.cloud)
    truth = json.loads((out / "truth.json").read_text())
    assert len(truth["trunks"]) == 40 and len(truth["rows"]) == 4 and len(truth["corridors"]) == 3


@pytest.mark.parametrize(
    "args",
    [
        [],
        ["-o"],
        ["--preset", "nope", "-o", "x"],
        ["-o", "x", "--density", "2"],
        ["-o", "x", "--bogus"],
    ],
)
def test_simulate_usage_errors_exit_2(cli, tmp_path, args):
    r = subprocess.run([cli, "simulate", *args], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip()


def test_configs_take_keyword_fields():
    spec = agronav.OrchardSpec(density=0.5, seed=3, blocks=[agronav.OrchardBlockSpec(rows=2)])
    assert spec.density == 0.5 and spec.seed == 3 and spec.blocks[0].rows == 2
    assert spec.blocks[0].trees_per_row == agronav.OrchardBlockSpec().trees_per_row
    config = agronav.TrunkDetectorConfig(band_min_m=0.2, ground=agronav.GroundConfig(cell_m=2.0))
    assert config.band_min_m == 0.2 and config.ground.cell_m == 2.0
    with pytest.raises(ValueError, match="band_mni_m"):
        agronav.TrunkDetectorConfig(band_mni_m=0.2)


# ---- SLAM-density clouds ------------------------------------------------------------------------


def test_trunks_on_a_half_density_slam_map_with_sparse_ground():
    matched = found = total = 0
    sq = 0.0
    for seed in (11, 12, 13):
        spec = agronav.orchard_preset("slam_half")
        spec.seed = seed
        spec.ground_points_per_m2 = 8.0
        orchard = agronav.simulate_orchard(spec)
        every, stats = agronav.detect_trunks(orchard.cloud, return_stats=True)
        assert stats.circle_trunks + stats.blob_trunks + stats.row_trunks == len(every)
        # Precision over the orchard (the trees' extent and 2 m): the far structures' posts
        # and corners are poles, not trees of the truth.
        trees = orchard.truth.trees[:, :2]
        lo, hi = trees.min(axis=0) - 2.0, trees.max(axis=0) + 2.0
        t = every[np.all((every[:, :2] >= lo) & (every[:, :2] <= hi), axis=1)]
        recall, precision, rmse = score(t, orchard.truth.trees)
        m = round(recall * len(orchard.truth.trees))
        matched, found, total = matched + m, found + len(t), total + len(orchard.truth.trees)
        sq += rmse**2 * m
        assert stats.rejected == stats.rejected_size + stats.rejected_shape + stats.rejected_fit
    # The aim is 0.95 for recall too; at density 0.5 it is 0.93-0.95 pooled over 20 seeds
    # (benchmarks/slam_realism.py), so the floor here is 0.94.
    assert matched / total >= 0.94
    assert matched / found >= 0.95
    assert np.sqrt(sq / matched) <= 0.08


def test_slam_cloud_stats_match_the_real_map():
    real = agronav.lio_sam_apple_reference().to_dict()
    spec = agronav.orchard_preset("slam")
    spec.seed = 21
    orchard = agronav.simulate_orchard(spec)
    stats = agronav.cloud_stats(orchard.cloud, orchard.truth.trees).to_dict()
    for name, ref in real.items():
        if name in ("points", "trunks") or ref == 0.0:
            continue
        assert ref / 1.5 <= stats[name] <= ref * 1.5, (name, stats[name], ref)
    with pytest.raises(ValueError, match="trunks"):
        agronav.cloud_stats(orchard.cloud, np.zeros((3, 1)))


def test_info_stats_prints_the_figures_beside_the_real_map(cli, tmp_path):
    out = tmp_path / "slam"
    r = subprocess.run(
        [cli, "simulate", "-o", out, "--preset", "slam_half", "--ground-density", "8"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    r = subprocess.run(
        [cli, "info", out / "cloud.pcd", "--stats", "--truth", out / "truth.json"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "90 trunks (from" in r.stdout
    assert "ground points per m2" in r.stdout and "real map" in r.stdout
    r = subprocess.run(
        [cli, "info", out / "cloud.pcd", "--truth", out / "truth.json"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "--stats" in r.stderr
