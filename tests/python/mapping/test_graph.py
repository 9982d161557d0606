# SPDX-License-Identifier: Apache-2.0
"""Rows, the topological graph and the other inputs from Python, against known layouts and the
real JoJo vineyard and riseholme polytunnel data."""

from __future__ import annotations

import json
import threading
from pathlib import Path

import numpy as np
import pytest

import agronav


def layout(rows=8, trees=40, row_sp=4.0, tree_sp=2.5, heading=0.35, density=0.7, seed=3):
    """Trunk positions (M, 3) with their true row, and the true row lines (R, 2, 2)."""
    rng = np.random.default_rng(seed)
    u = np.array([np.cos(heading), np.sin(heading)])
    n = np.array([-u[1], u[0]])
    pts, truth, lines = [], [], []
    for r in range(rows):
        lines.append([r * row_sp * n, r * row_sp * n + (trees - 1) * tree_sp * u])
        for j in range(trees):
            if 0 < j < trees - 1 and rng.random() >= density:
                continue
            pts.append([*(j * tree_sp * u + r * row_sp * n), 0.1])
            truth.append(r)
    return np.array(pts), np.array(truth), np.array(lines), u, n


def seg_cross(p1, p2, q1, q2) -> bool:
    def cr(a, b):
        return a[0] * b[1] - a[1] * b[0]

    r, s = p2 - p1, q2 - q1
    den = cr(r, s)
    if abs(den) < 1e-12:
        return False
    t, v = cr(q1 - p1, s) / den, cr(q1 - p1, r) / den
    return 0 <= t <= 1 and 0 <= v <= 1


def test_configs_expose_the_cpp_defaults():
    assert agronav.GraphConfig().max_angle_deg == 25.0
    assert agronav.GraphConfig().d_node_m == 2.5
    assert agronav.GraphConfig().tau_row_m == 0.0
    assert agronav.RowFitConfig().min_trunks == 4
    c = agronav.GraphConfig()
    c.driving_region = [[0, 0], [10, 0], [10, 10]]
    assert c.driving_region.shape == (3, 2)
    assert "GraphConfig(" in repr(c)


def test_rows_and_graph_against_the_true_layout():
    pts, truth, lines, u, n = layout()
    rows = agronav.fit_rows(pts)
    assert len(rows) == 8
    seen = set()
    for row in rows:
        owners = set(truth[row.trunk_ids])
        assert len(owners) == 1
        (t,) = owners
        assert t not in seen
        seen.add(t)
        assert row.line.shape == (2, 2)
        ang = np.degrees(np.arccos(min(1.0, abs(float(row.direction @ u)))))
        assert ang <= 0.5
    g = agronav.build_graph(rows)
    assert g.nodes.shape[1] == 2 and g.edges.shape[1] == 2
    assert len(g.corridors) == 7
    assert np.all(g.edge_lengths <= agronav.GraphConfig().l_max_m + 1e-9)
    # Corridor nodes between the row ends lie on the true centerlines (within 5 cm).
    along = g.nodes @ u
    across = g.nodes @ n
    inside = (g.node_corridor >= 0) & (along > 0) & (along < 39 * 2.5)
    centers = (np.arange(7) + 0.5) * 4.0
    err = np.min(np.abs(across[inside, None] - centers[None, :]), axis=1)
    assert inside.sum() > 1000
    assert err.max() <= 0.05
    # No edge crosses a true tree row.
    for a, b in g.edges[g.edge_lateral]:
        for q1, q2 in lines:
            assert not seg_cross(g.nodes[a], g.nodes[b], q1, q2)
    lat = g.edge_lateral
    assert lat.any()
    ends = along[g.edges[lat]].ravel()
    assert np.all((ends < 0) | (ends > 39 * 2.5)), "lateral edges only in the headlands"
    assert len(g.components()) == 1
    assert "7 corridors" in repr(g)


def test_graph_geojson_round_trip_and_route_server_fields(tmp_path: Path):
    pts, *_ = layout(rows=4, trees=20)
    g = agronav.build_graph(agronav.fit_rows(pts))
    p = tmp_path / "graph.geojson"
    agronav.write_route_graph_geojson(p, g)
    back = agronav.read_route_graph_geojson(p)
    assert back == g
    doc = json.loads(p.read_text())
    assert doc["name"] == "graph" and "crs" in doc
    kinds = [f["geometry"]["type"] for f in doc["features"]]
    assert kinds.count("Point") == len(g.nodes)
    assert kinds.count("MultiLineString") == 2 * len(g.edges)
    rows = agronav.fit_rows(pts)
    agronav.write_rows_geojson(tmp_path / "rows.geojson", rows)
    assert agronav.read_rows_geojson(tmp_path / "rows.geojson") == rows


def test_errors_are_value_errors_naming_the_problem(tmp_path: Path):
    with pytest.raises(ValueError, match="row fitting: no tree rows found"):
        agronav.fit_rows(np.zeros((0, 2)))
    one = agronav.TreeRow([[0.0, 0.0], [30.0, 0.0]])
    with pytest.raises(ValueError, match="no corridor"):
        agronav.build_graph([one])
    with pytest.raises(ValueError, match="missing.geojson"):
        agronav.read_route_graph_geojson(tmp_path / "missing.geojson")
    (tmp_path / "bad.csv").write_text("x,y\n1,oops\n")
    with pytest.raises(ValueError, match=r"bad\.csv:2"):
        agronav.read_tree_csv(tmp_path / "bad.csv")


def test_two_threads_build_graphs_at_once():
    pts, *_ = layout(rows=8, trees=60)
    rows = agronav.fit_rows(pts)
    serial = agronav.build_graph(rows)
    out: list = [None, None]

    def work(k: int) -> None:
        out[k] = agronav.build_graph(rows)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out[0] == serial and out[1] == serial


def test_tree_csv_round_trip(tmp_path: Path):
    pts, *_ = layout(rows=3, trees=12, density=1.0)
    p = tmp_path / "trees.csv"
    p.write_text("x,y,radius\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in pts))
    t = agronav.read_tree_csv(p)
    assert t.shape == (len(pts), 4)
    np.testing.assert_array_equal(t[:, :3], pts)
    assert len(agronav.fit_rows(t)) == 3


def test_jojo_vineyard_one_connected_graph_per_block(real):
    path = real("jojo_vineyard/jojo.geojson")
    rows, blocks, origin = agronav.read_tree_lines_geojson(
        path, required_property="vine_row_id", label_property="block_id"
    )
    assert len(rows) == 92 and len(set(blocks)) == 10 and origin is not None
    c = agronav.GraphConfig()
    c.min_separation_m, c.max_separation_m = 2.0, 3.0
    g = agronav.build_graph(rows, c)
    spacing = np.median([cor.spacing_m for cor in g.corridors])
    assert abs(spacing - 2.4) < 0.05
    comp_of = np.empty(len(g.nodes), int)
    for k, comp in enumerate(g.components()):
        comp_of[comp] = k
    for b in set(blocks):
        comps = {
            comp_of[cor.nodes[0]]
            for cor in g.corridors
            if blocks[cor.row_a] == b and blocks[cor.row_b] == b
        }
        assert len(comps) == 1, b


def test_riseholme_poles_become_rows_and_a_graph(real):
    grid, _ = agronav.read_nav2_map(real("polytunnel_maps/riseholme.yaml"))
    poles = agronav.extract_poles(grid)
    assert poles.shape[1] == 4 and 130 <= len(poles) <= 190
    rows = agronav.fit_rows(poles)
    legs = [r for r in rows if abs(r.direction[1]) > 0.98 and r.length_m > 9.0]
    assert len(legs) == 9
    c = agronav.GraphConfig()
    c.min_separation_m, c.max_separation_m = 2.0, 4.0
    g = agronav.build_graph(rows, c)
    assert len(g.corridors) == 8 and len(g.components()) == 1
