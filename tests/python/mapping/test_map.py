# SPDX-License-Identifier: Apache-2.0
"""Map construction from Python: configs, the pipeline on hand-made clouds, the map directory."""

from __future__ import annotations

import json
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import agronav


def cylinder_orchard(rows: int = 3, trees: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Flat ground every 10 cm and point-cylinder trunks (r = 0.1 m) in rows 4 m apart along +x,
    trees every 2.5 m. Returns the (N, 3) float32 cloud and the (K, 2) true trunk centres."""
    xl, yl = (trees - 1) * 2.5, (rows - 1) * 4.0
    gx, gy = np.meshgrid(np.arange(-4.0, xl + 4.0, 0.1), np.arange(-4.0, yl + 4.0, 0.1))
    ground = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    centres = np.array([(t * 2.5, r * 4.0) for r in range(rows) for t in range(trees)])
    a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    z = np.arange(0.05, 1.6, 0.04)
    aa, zz = np.meshgrid(a, z)
    ring = np.stack([0.1 * np.cos(aa.ravel()), 0.1 * np.sin(aa.ravel()), zz.ravel()], axis=1)
    trunks = np.concatenate([ring + [cx, cy, 0.0] for cx, cy in centres])
    return np.concatenate([ground, trunks]).astype(np.float32), centres


def test_config_defaults_come_from_cpp_and_round_trip_through_yaml(tmp_path: Path):
    cfg = agronav.MapConfig()
    assert cfg.grid.resolution_m == pytest.approx(0.05)
    assert cfg.grid.d_max_m == pytest.approx(1.0)
    text = agronav.dump_config()
    for section in ("trunks:", "ground:", "rows:", "grid:", "graph:", "poles:"):
        assert f"\n{section}\n" in "\n" + text
    cfg.grid.resolution_m = 0.1 / 3
    cfg.graph.d_node_m = 3.25
    path = tmp_path / "c.yaml"
    path.write_text(agronav.dump_config(cfg))
    back = agronav.load_map_config(path)
    assert back.grid.resolution_m == cfg.grid.resolution_m
    assert back.graph.d_node_m == 3.25
    assert agronav.dump_config(back) == agronav.dump_config(cfg)


def test_config_errors_name_the_key_and_the_file(tmp_path: Path):
    path = tmp_path / "x.yaml"
    path.write_text("graph:\n  d_nod: 2.0\n")
    expected = r"x\.yaml.*'graph\.d_nod'.*did you mean 'graph\.d_node_m'"
    with pytest.raises(ValueError, match=expected):
        agronav.load_map_config(path)
    path.write_text("grid:\n  d_max_m: far\n")
    with pytest.raises(ValueError, match=r"'grid\.d_max_m' must be a number, got 'far'"):
        agronav.load_map_config(path)


def test_cost_formula():
    assert agronav.linear_cost(0.0, 1.0) == 254
    assert agronav.linear_cost(0.5, 1.0) == 127
    assert agronav.linear_cost(0.001, 1.0) == 252  # capped: only occupied cells are lethal
    assert agronav.linear_cost(1.0, 1.0) == 0
    grid = agronav.OccupancyGrid(agronav.GridGeometry(41, 41, 0.05), np.zeros((41, 41), np.int8))
    data = grid.data
    data[20, 20] = 100
    data[0, :] = -1
    cost = agronav.build_costmap(agronav.OccupancyGrid(grid.geometry, data), 1.0).data
    rr, cc = np.mgrid[0:41, 0:41]
    d = np.hypot(rr - 20, cc - 20) * 0.05
    want = np.where(d == 0, 254, np.minimum(252, 254 * (1 - d / 1.0)).clip(0))
    assert np.all(cost[0] == 255)
    assert np.abs(cost[1:].astype(float) - want[1:]).max() <= 1.0


def test_build_map_on_a_hand_made_orchard(tmp_path: Path):
    cloud, centres = cylinder_orchard()
    cloud = np.concatenate([cloud, [[np.nan, 0, 0], [0, np.inf, 0]]]).astype(np.float32)
    steps: list[tuple[str, float, str]] = []
    m = agronav.build_map(cloud, progress=lambda s, f, msg: steps.append((s, f, msg)))
    assert m.report.input_points == len(cloud)
    assert m.report.dropped_points == 2
    assert [s for s, _, _ in steps] == ["filter", "ground", "trunks", "rows", "graph",
                                        "occupancy", "cost", "connectors"]
    assert [f for _, f, _ in steps] == pytest.approx([(i + 1) / 8 for i in range(8)])
    assert steps[3][2] == "3 rows" and steps[2][2].startswith(f"{len(centres)} trunks")
    assert m.trunks.shape == (len(centres), 4)
    dist = np.linalg.norm(m.trunks[:, None, :2] - centres[None], axis=2).min(axis=1)
    assert dist.max() < 0.05
    assert len(m.rows) == 3 and m.report.corridors == 2 and m.report.components == 1
    assert list(m.report.stage_ms) == ["filter", "ground", "trunks", "rows", "graph",
                                       "occupancy", "cost", "connectors"]
    assert "OrchardMap" in repr(m) and "trunks" in repr(m.report)

    out = tmp_path / "orchard"
    m.save(out)
    back = agronav.OrchardMap.load(out)
    assert np.array_equal(back.occupancy.data, m.occupancy.data)
    assert np.array_equal(back.cost.data, m.cost.data)
    assert np.array_equal(back.trunks, m.trunks)
    assert back.report.nodes == m.report.nodes
    assert sorted(p.name for p in tmp_path.iterdir()) == ["orchard"]


def _nav2_map_io(yaml_path: Path) -> np.ndarray:
    """Loads a map_server YAML + PGM as Nav2's map_io does (the Humble..Jazzy rule, in double,
    strict comparisons): p = v/255 (1 - v/255 unless negate), occupied above occupied_thresh,
    free below free_thresh, else trinary unknown or scale rint((p - free) / (occ - free) * 100).
    Returns the (height, width) occupancy in agronav's row order (row 0 at the bottom)."""
    doc = dict(line.split(": ", 1) for line in yaml_path.read_text().splitlines() if line)
    raw = (yaml_path.parent / doc["image"]).read_bytes()
    magic, w, h, maxval, rest = raw.split(maxsplit=4)
    assert magic == b"P5" and maxval == b"255"
    v = np.frombuffer(rest, np.uint8, int(w) * int(h)).reshape(int(h), int(w)).astype(float)
    p = v / 255.0 if doc["negate"] == "1" else 1.0 - v / 255.0
    occ_t, free_t = float(doc["occupied_thresh"]), float(doc["free_thresh"])
    between = np.rint((p - free_t) / (occ_t - free_t) * 100.0) if doc["mode"] == "scale" else -1
    out = np.where(p > occ_t, 100, np.where(p < free_t, 0, between))
    return out[::-1].astype(np.int8)


def test_costmap_yaml_loads_the_cost_map_in_nav2(tmp_path: Path):
    cloud, _ = cylinder_orchard()
    m = agronav.build_map(cloud)
    m.save(tmp_path / "m")
    cost = m.cost.data.astype(int)
    assert {0, 254, 255} <= set(np.unique(cost)) and ((cost > 0) & (cost < 253)).any()
    # Under costmap.yaml's mode a cost c reads round(100 c / 254); lethal and unknown read 100
    # (a PGM has no alpha); the geometry is the occupancy's.
    want = np.where(cost >= 254, 100, np.rint(cost * 100 / 254)).astype(np.int8)
    grid, meta = agronav.read_nav2_map(tmp_path / "m/costmap.yaml")
    assert meta.mode == "scale" and meta.negate
    assert grid.geometry == m.occupancy.geometry
    np.testing.assert_array_equal(grid.data, want)
    np.testing.assert_array_equal(_nav2_map_io(tmp_path / "m/costmap.yaml"), want)
    # Nav2's static layer (trinary_costmap: false, lethal_cost_threshold: 100) turns k into
    # k >= 100 ? 254 : int(k / 100 * 254): agronav's cost within 2, lethal stays lethal.
    k = grid.data.astype(float)
    layer = np.where(k >= 100, 254, (k / 100 * 254).astype(int))
    known = cost < 255
    assert np.abs(layer[known] - cost[known]).max() <= 2
    assert np.array_equal(layer[known] == 254, cost[known] == 254)
    # The map's own map.yaml under the same reader gives its occupancy.
    np.testing.assert_array_equal(_nav2_map_io(tmp_path / "m/map.yaml"), m.occupancy.data)
    assert "\n  costmap_yaml: costmap.yaml" in (tmp_path / "m/agronav.yaml").read_text()


def test_bad_input_raises_value_error(tmp_path: Path):
    with pytest.raises(ValueError, match="empty"):
        agronav.build_map(np.zeros((0, 3), np.float32))
    with pytest.raises(ValueError, match=r"empty \(all 4 points are NaN or infinite\)"):
        agronav.build_map(np.full((4, 3), np.nan, np.float32))
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        agronav.build_map(np.zeros((10, 2), np.float32))
    ground = np.stack(np.meshgrid(np.arange(0, 20, 0.1), np.arange(0, 20, 0.1)), -1).reshape(-1, 2)
    flat = np.concatenate([ground, np.zeros((len(ground), 1))], axis=1)
    with pytest.raises(ValueError, match=r"^row fitting: .*no tree rows found"):
        agronav.build_map(flat)
    one_row, _ = cylinder_orchard(rows=1, trees=10)
    with pytest.raises(ValueError, match=r"^graph: .*no corridor"):
        agronav.build_map(one_row)
    with pytest.raises(ValueError, match="no such directory"):
        agronav.load_map(tmp_path / "missing")


def test_tree_positions_build_a_map():
    trees = np.array([(t * 2.5, r * 4.0) for r in range(4) for t in range(10)])
    m = agronav.build_map_from_trees(trees)
    assert m.report.input_kind == "trees"
    assert len(m.rows) == 4 and m.report.corridors == 3
    assert m.trunks.shape == (40, 4)


def test_two_threads_build_at_once():
    cloud, _ = cylinder_orchard(rows=3, trees=6)
    serial = agronav.build_map(cloud)
    results: list[agronav.OrchardMap] = []
    threads = [threading.Thread(target=lambda: results.append(agronav.build_map(cloud)))
               for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2
    for r in results:
        assert np.array_equal(r.cost.data, serial.cost.data)
        assert r.report.nodes == serial.report.nodes


def _cli() -> Path:
    root = Path(__file__).resolve().parents[3]
    for exe in (root / "build" / "agronav_plan", root / "install" / "bin" / "agronav_plan"):
        if exe.is_file():
            return exe
    pytest.skip("agronav_plan is not built in ./build nor installed in ./install")


def test_cli_map_writes_the_map_directory_and_reports_json(tmp_path: Path):
    exe = _cli()
    cloud, centres = cylinder_orchard()
    agronav.write_cloud_pcd(tmp_path / "c.pcd", cloud)
    out = subprocess.run([exe, "map", tmp_path / "c.pcd", "-o", tmp_path / "m", "--json"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    rep = doc["report"]
    assert rep["input_points"] == len(cloud) and rep["trunks"] == len(centres)
    assert rep["rows"] == 3 and rep["corridors"] == 2 and rep["components"] == 1
    assert list(rep["stage_ms"])[0] == "read" and list(rep["stage_ms"])[-1] == "save"
    assert sorted(p.name for p in (tmp_path / "m").iterdir()) == [
        "agronav.yaml", "costmap.pgm", "costmap.yaml", "graph.geojson", "map.pgm", "map.yaml",
        "planning_graph.geojson", "rows.geojson", "trunks.csv"]
    text = subprocess.run([exe, "map", tmp_path / "c.pcd", "-o", tmp_path / "m"],
                          capture_output=True, text=True, check=True).stdout
    for word in ("points", "trunks:", "rows:", "corridors:", "nodes", "edges", "component",
                 "stages:", "total:"):
        assert word in text


class _Stop(Exception):
    pass


def test_an_exception_in_the_progress_callback_propagates_and_leaves_no_directory(tmp_path: Path):
    cloud, _ = cylinder_orchard()

    def stop_at_rows(stage: str, fraction: float, message: str) -> None:
        if stage == "rows":
            raise _Stop(message)

    with pytest.raises(_Stop, match="3 rows"):
        agronav.build_map(cloud, progress=stop_at_rows)
    m = agronav.build_map(cloud)
    files: list[str] = []
    m.save(tmp_path / "a", progress=lambda name, f, size: files.append(name))
    assert files[-1] == "agronav.yaml" and "graph.geojson" in files and len(files) == 8

    def stop_at_graph(name: str, fraction: float, size: str) -> None:
        if name == "graph.geojson":
            raise _Stop(name)

    with pytest.raises(_Stop):
        agronav.save_map(m, tmp_path / "b", progress=stop_at_graph)
    with pytest.raises(_Stop):  # over an existing map: the old one stays
        m.save(tmp_path / "a", progress=stop_at_graph)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a"]
    assert agronav.OrchardMap.load(tmp_path / "a").report.nodes == m.report.nodes
    with pytest.raises(TypeError, match="callable"):
        agronav.build_map(cloud, progress=3)  # type: ignore[arg-type]


def test_cli_map_prints_a_line_per_stage_on_stderr_unless_quiet(tmp_path: Path):
    exe = _cli()
    cloud, _ = cylinder_orchard()
    agronav.write_cloud_pcd(tmp_path / "c.pcd", cloud)
    r = subprocess.run([exe, "map", tmp_path / "c.pcd", "-o", tmp_path / "m"],
                       capture_output=True, text=True, check=True)
    lines = r.stderr.strip().splitlines()
    stages = ["read", "filter", "ground", "trunks", "rows", "graph", "occupancy", "cost",
              "connectors", "save"]
    assert len(lines) == len(stages), r.stderr
    for i, (line, stage) in enumerate(zip(lines, stages)):
        assert line.startswith(f"agronav_plan map: [{i + 1}/{len(stages)}] {stage}: "), line
        assert line.endswith(" s)"), line
    assert "3 rows" in lines[4] and str(tmp_path / "m") in lines[-1] and " MB" in lines[-1]
    q = subprocess.run([exe, "map", tmp_path / "c.pcd", "-o", tmp_path / "m", "-q"],
                       capture_output=True, text=True, check=True)
    assert q.stderr == "" and "rows:" in q.stdout


def test_cli_bad_input_exits_2_with_one_line(tmp_path: Path):
    exe = _cli()
    bad = tmp_path / "bad.yaml"
    bad.write_text("graph:\n  d_nod: 3\n")
    cloud, _ = cylinder_orchard(rows=2, trees=5)
    agronav.write_cloud_pcd(tmp_path / "c.pcd", cloud)
    cases: list[tuple[list[str | Path], str]] = [
        ([exe, "map", tmp_path / "missing.pcd", "-o", tmp_path / "m"], "missing.pcd"),
        ([exe, "map", tmp_path / "c.pcd", "-o", tmp_path / "m", "--config", bad], "graph.d_nod"),
        ([exe, "map", tmp_path / "c.pcd", "-o", tmp_path / "m", "--input-kind", "trees"], "c.pcd"),
    ]
    for cmd, named in cases:
        r = subprocess.run(cmd, capture_output=True, text=True)
        assert r.returncode == 2, (cmd, r.stdout, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and named in lines[0], r.stderr
    assert not (tmp_path / "m").exists()


def test_cli_dump_config_reads_back(tmp_path: Path):
    exe = _cli()
    text = subprocess.run([exe, "dump-config"], capture_output=True, text=True, check=True).stdout
    assert text == agronav.dump_config()
    (tmp_path / "c.yaml").write_text(text)
    assert agronav.dump_config(agronav.load_map_config(tmp_path / "c.yaml")) == text


def test_synthetic_orchard_map_matches_its_truth(tmp_path: Path):
    spec = agronav.orchard_preset("default")
    spec.point_spacing_m = 0.15  # coarse: a test, not a benchmark
    orchard = agronav.simulate_orchard(spec)
    m = agronav.build_map(orchard.cloud)
    truth = orchard.truth
    d = np.linalg.norm(truth.trees[:, None, :2] - m.trunks[None, :, :2], axis=2)
    recall = np.mean(d.min(axis=1) < 0.3)
    precision = np.mean(d.min(axis=0) < 0.3)
    assert recall >= 0.98 and precision >= 0.98
    assert len(m.rows) == len(truth.rows)
    assert m.report.corridors == len(truth.corridors)
    assert m.report.components == 1
    # Trunk cells are lethal in the cost map, as the Nav2 convention says.
    geo = m.cost.geometry
    cost = m.cost.data
    cells = [geo.world_to_cell(x, y) for x, y, _ in truth.trees]
    lethal = np.mean([cost[r, c] == 254 for c, r in cells if (c, r) is not None])
    assert lethal >= 0.98
    m.save(tmp_path / "m")
    back = agronav.load_map(tmp_path / "m")
    assert np.array_equal(back.cost.data, cost)
    assert back.report.components == 1
