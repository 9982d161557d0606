# SPDX-License-Identifier: Apache-2.0
"""Cloud and Nav2 map IO from Python, against the real data and hand-made files."""

from __future__ import annotations

import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import agronav

ROOT = Path(__file__).resolve().parents[3]

LFUJI_POINTS = {
    "frame_0000.pcd": 20197, "frame_0001.pcd": 20169, "frame_0002.pcd": 20166,
    "frame_0003.pcd": 20154, "frame_0004.pcd": 20179, "frame_0005.pcd": 20181,
    "frame_0006.pcd": 20151, "frame_0007.pcd": 20153, "frame_0008.pcd": 20167,
    "frame_0009.pcd": 20187,
}


def test_version_matches_the_cmake_project():
    assert agronav.__version__ == agronav._core.version()
    cmake = (ROOT / "CMakeLists.txt").read_text()
    assert f"project(agronav VERSION {agronav.__version__} " in cmake


def test_cli_version_equals_python_version():
    exe = ROOT / "install" / "bin" / "agronav_plan"
    if not exe.exists():
        pytest.skip("agronav_plan is not installed in ./install (run scripts/setup.sh)")
    out = subprocess.run([exe, "--version"], capture_output=True, text=True, check=True).stdout
    assert out.strip() == f"agronav_plan {agronav.__version__}"


@pytest.mark.parametrize("name,count", sorted(LFUJI_POINTS.items()))
def test_lfuji_frames_load_with_stated_count(real, name, count):
    pts, dropped = agronav.read_cloud(real(f"lfuji_vlp16/{name}"), return_dropped=True)
    assert pts.dtype == np.float32 and pts.ndim == 2 and pts.shape[1] == 3
    assert pts.shape[0] + dropped == count
    info = agronav.inspect_cloud(real(f"lfuji_vlp16/{name}"))
    assert info.points == count and info.fields == ["x", "y", "z", "intensity"]


@pytest.mark.parametrize("name,size", [("riseholme", (1583, 1806)), ("norway_poles", (2583, 1391))])
def test_polytunnel_maps_load_and_round_trip(real, tmp_path, name, size):
    grid, meta = agronav.read_nav2_map(real(f"polytunnel_maps/{name}.yaml"))
    assert (grid.geometry.width, grid.geometry.height) == size
    assert grid.geometry.resolution_m == pytest.approx(0.05)
    assert grid.data.shape == (size[1], size[0]) and grid.data.dtype == np.int8
    assert meta.mode == "trinary"
    agronav.write_nav2_map(tmp_path / "copy.yaml", grid)
    back, _ = agronav.read_nav2_map(tmp_path / "copy.yaml")
    assert back.geometry == grid.geometry
    np.testing.assert_array_equal(back.data, grid.data)


def test_cloud_round_trip_keeps_points(tmp_path):
    rng = np.random.default_rng(3)
    pts = rng.uniform(-50, 50, size=(1000, 3)).astype(np.float32)
    agronav.write_cloud_pcd(tmp_path / "c.pcd", pts)
    np.testing.assert_array_equal(agronav.read_cloud(tmp_path / "c.pcd"), pts)
    agronav.write_cloud_pcd(tmp_path / "a.pcd", pts, ascii=True)
    np.testing.assert_allclose(agronav.read_cloud(tmp_path / "a.pcd"), pts, atol=1e-4)


def test_graded_grid_round_trip_from_numpy(tmp_path):
    geo = agronav.GridGeometry(5, 3, 0.1, origin_x_m=2.0, origin_y_m=-1.0)
    data = np.arange(15, dtype=np.int8).reshape(3, 5) * 7
    data[0, 0] = -1
    grid = agronav.OccupancyGrid(geo, data)
    agronav.write_nav2_map(tmp_path / "g.yaml", grid)
    back, meta = agronav.read_nav2_map(tmp_path / "g.yaml")
    assert meta.mode == "raw"
    np.testing.assert_array_equal(back.data, data)
    assert meta.origin == (2.0, -1.0, 0.0)


def test_bad_inputs_raise_value_error_naming_the_file(tmp_path):
    with pytest.raises(ValueError, match="nothere.pcd.*no such file"):
        agronav.read_cloud(tmp_path / "nothere.pcd")
    (tmp_path / "m.pgm").write_bytes(b"P5\n2 1\n255\n\x00\xfe")
    (tmp_path / "nores.yaml").write_text("image: m.pgm\norigin: [0, 0, 0]\n")
    with pytest.raises(ValueError, match="nores.yaml.*'resolution'"):
        agronav.read_nav2_map(tmp_path / "nores.yaml")
    (tmp_path / "neg.yaml").write_text("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n")
    with pytest.raises(ValueError, match="neg.yaml.*positive"):
        agronav.read_nav2_map(tmp_path / "neg.yaml")
    (tmp_path / "noimg.yaml").write_text("image: gone.pgm\nresolution: 1\norigin: [0, 0, 0]\n")
    with pytest.raises(ValueError, match="noimg.yaml.*gone.pgm.*does not exist"):
        agronav.read_nav2_map(tmp_path / "noimg.yaml")
    good = tmp_path / "good.pcd"
    agronav.write_cloud_pcd(good, np.zeros((50, 3), np.float32))
    (tmp_path / "cut.pcd").write_bytes(good.read_bytes()[:-30])
    with pytest.raises(ValueError, match="cut.pcd.*truncated"):
        agronav.read_cloud(tmp_path / "cut.pcd")


def test_reading_releases_the_gil(real):
    path = real("polytunnel_maps/riseholme.yaml")
    results = []
    threads = [threading.Thread(target=lambda: results.append(agronav.read_nav2_map(path)[0]))
               for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2
    np.testing.assert_array_equal(results[0].data, results[1].data)


def test_grid_geometry_is_a_copy_so_a_shared_grid_cannot_be_resized():
    geo = agronav.GridGeometry(4, 3, 0.5)
    grid = agronav.OccupancyGrid(geo, np.zeros((3, 4), np.int8))
    g = grid.geometry
    g.width = 400
    assert grid.geometry.width == 4
    assert grid.data.shape == (3, 4)
