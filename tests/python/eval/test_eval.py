# SPDX-License-Identifier: Apache-2.0
"""The paper's metrics, the RANSAC midline baseline and the Table I benchmark, from Python."""

from __future__ import annotations

import math

import numpy as np
import pytest

import agronav
from agronav import metrics as am

TREES_X = np.arange(0.0, 25.01, 2.5)


def _rows(ys=(0.0, 4.0, 8.0), xs=TREES_X) -> np.ndarray:
    return np.array([[x, y] for y in ys for x in xs])


def _line(x0, y0, x1, y1, n=200) -> np.ndarray:
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return np.hstack([x0 + t * (x1 - x0), y0 + t * (y1 - y0)])


CENTER0 = np.array([[0.0, 2.0], [25.0, 2.0]])
CENTER1 = np.array([[0.0, 6.0], [25.0, 6.0]])
ROW_LINES = [np.array([[0.0, y], [25.0, y]]) for y in (0.0, 4.0, 8.0)]


def test_offset_path_has_the_offset_as_error_at_every_reference_point() -> None:
    m = am.evaluate_path_arrays(_line(-5, 2.3, 30, 2.3), [CENTER0], _rows(), None, ROW_LINES)
    assert m.errors_m.shape == (11,)
    np.testing.assert_allclose(m.errors_m, 0.3, atol=1e-9)
    np.testing.assert_allclose(m.clearances_m, 1.7, atol=1e-9)  # to the trunk at y = 4
    assert m.error.mean == pytest.approx(0.3)
    assert m.error.std == pytest.approx(0.0, abs=1e-9)
    assert m.length_m == pytest.approx(35.0)
    assert m.min_trunk_distance_m == pytest.approx(1.7)
    assert m.row_crossings == 0
    np.testing.assert_allclose(m.reference_points[:, 0], np.arange(0.0, 25.01, 2.5))


def test_poses_and_points_give_the_same_metrics() -> None:
    pts = _line(0, 1, 25, 3, 50)
    yaw = np.full((len(pts), 1), math.atan2(2, 25))
    a = am.evaluate_path_arrays(pts, [CENTER0], _rows(), None, ROW_LINES)
    b = am.evaluate_path_arrays(np.hstack([pts, yaw]), [CENTER0], _rows(), None, ROW_LINES)
    np.testing.assert_array_equal(a.errors_m, b.errors_m)
    # The lateral offset at tree k is |0.2 k - 1|, the distance that times cos(atan(2/25)).
    expected = np.abs(0.2 * np.arange(11) - 1.0) * math.cos(math.atan(2 / 25))
    np.testing.assert_allclose(a.errors_m, expected, atol=1e-9)


def test_crossings_coverage_and_clearance_profile() -> None:
    assert am.count_crossings(_line(5.1, 2, 5.1, 10), ROW_LINES) == 2
    serpentine = np.array([[-3.0, 2.0], [28.0, 2.0], [28.0, 6.0], [-3.0, 6.0]])
    assert am.count_crossings(serpentine, ROW_LINES) == 0
    assert am.traversed_corridors(serpentine, [CENTER0, CENTER1], [4.0, 4.0]) == [0, 1]
    assert am.traversed_corridors(_line(-3, 0, -3, 8), [CENTER0, CENTER1], [4.0, 4.0]) == []
    prof = am.clearance_profile([[0.0, 3.0], [5.0, 0.0]], [[0.0, 0.0], [10.0, 0.0]])
    np.testing.assert_allclose(prof, [3.0, 5.0])
    s = am.summarize([1.0, 2.0, 3.0, 4.0])
    assert (s.mean, s.min, s.max, s.count) == (2.5, 1.0, 4.0, 4)
    assert s.std == pytest.approx(math.sqrt(1.25))


def test_bad_input_raises_value_error_naming_it() -> None:
    with pytest.raises(ValueError, match="path"):
        am.evaluate_path_arrays(np.zeros((4, 5)), [CENTER0], _rows())
    with pytest.raises(ValueError, match="trunks"):
        am.clearance_profile(_line(0, 0, 1, 1), np.zeros((0, 2)))
    cfg = am.PathMetricsConfig()
    cfg.points_per_corridor = 0
    with pytest.raises(ValueError, match="points_per_corridor"):
        am.evaluate_path_arrays(_line(0, 2, 25, 2), [CENTER0], _rows(), config=cfg)


def test_ransac_recovers_the_midline_of_an_ideal_row_pair() -> None:
    trunks = _rows(ys=(0.0, 4.0), xs=np.arange(0.0, 50.01, 2.5))
    for y in (1.3, 2.0, 2.6):
        est = am.estimate_midline(trunks, (20.0, y, 0.15))
        assert est.ok
        assert abs(est.point[1] - 2.0) < 0.1
        assert est.half_width_m == pytest.approx(2.0, abs=0.1)
    # Beyond the end of the rows there is no midline.
    assert not am.estimate_midline(trunks, (60.0, 2.0, 0.0)).ok


def test_metrics_against_a_simulated_orchard_truth() -> None:
    orchard = agronav.simulate_orchard(agronav.orchard_preset("small"))
    truth = orchard.truth
    c = np.asarray(truth.corridors[2].centerline, dtype=np.float64)
    on_center = am.evaluate_path(c, truth, corridors=[2])
    assert on_center.error.max < 1e-9
    assert on_center.row_crossings == 0
    assert on_center.clearance.min >= 0.5 * truth.corridors[2].spacing_m - 1e-6
    # Found corridors: the centerline itself is traversed, and only its own corridor.
    assert am.evaluate_path(c, truth).corridors == [2]


def test_bench_quick_smoke(tmp_path) -> None:
    pytest.importorskip("matplotlib")
    from agronav.bench.__main__ import main

    md = tmp_path / "table1.md"
    assert main(["table1", "--quick", "--markdown", str(md), "--plots", str(tmp_path)]) == 0
    text = md.read_text()
    for label in ("A*", "Theta*", "RANSAC", "AGRO-Nav", "density 1.0", "density 0.5"):
        assert label in text
    assert (tmp_path / "error_vs_density.png").stat().st_size > 10_000
    assert (tmp_path / "scene_paper100.png").exists()
    assert (tmp_path / "clearance_paper100.png").exists()
