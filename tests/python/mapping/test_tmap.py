# SPDX-License-Identifier: Apache-2.0
"""STRANDS .tmap import and export, on the shared polytunnel maps."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml

import agronav

ROOT = Path(__file__).resolve().parents[3]
MAPS = ["riseholme", "norway_poles"]


@pytest.mark.parametrize("name", MAPS)
def test_polytunnel_tmaps_import_with_their_node_counts(real, name: str) -> None:
    path = real(f"polytunnel_maps/{name}.tmap")
    entries = yaml.safe_load(path.read_text())  # counted independently of agronav
    directed = [(e["node"]["name"], x["node"]) for e in entries for x in e["node"]["edges"] or []]
    t = agronav.read_tmap(path)
    assert t.name == name
    assert t.node_names == [e["node"]["name"] for e in entries]
    assert len(t.edge_ids) == len(directed)
    want = np.array([[e["node"]["pose"]["position"]["x"], e["node"]["pose"]["position"]["y"]]
                     for e in entries])
    np.testing.assert_array_equal(t.positions, want)
    names = t.node_names
    assert [(names[a], names[b]) for a, b in t.edges] == directed
    g = agronav.tmap_to_graph(t)
    assert len(g.nodes) == len(entries)
    assert len(g.edges) == len({frozenset(p) for p in directed if p[0] != p[1]})


@pytest.mark.parametrize("name", MAPS)
def test_export_import_round_trip(real, tmp_path: Path, name: str) -> None:
    t = agronav.read_tmap(real(f"polytunnel_maps/{name}.tmap"))
    agronav.write_tmap(tmp_path / "a.tmap", t)
    back = agronav.read_tmap(tmp_path / "a.tmap")
    assert back.node_names == t.node_names
    np.testing.assert_array_equal(back.positions, t.positions)
    np.testing.assert_array_equal(back.edges, t.edges)
    assert back.edge_ids == t.edge_ids
    # A graph exported and imported: node and edge counts and positions kept.
    g = agronav.tmap_to_graph(t)
    agronav.write_tmap(tmp_path / "g.tmap", agronav.graph_to_tmap(g, "g"))
    g2 = agronav.tmap_to_graph(agronav.read_tmap(tmp_path / "g.tmap"))
    assert len(g2.nodes) == len(g.nodes) and len(g2.edges) == len(g.edges)
    np.testing.assert_array_equal(np.asarray(g2.nodes), np.asarray(g.nodes))


def test_route_server_graph_exports_as_tmap(tmp_path: Path) -> None:
    m = agronav.build_map_from_trees(
        np.array([[x, y] for x in (0.0, 4.0, 8.0) for y in np.arange(0.0, 30.0, 2.5)]))
    route = agronav.route_server_graph(m.graph, m.config.graph.route_spacing_m)
    t = agronav.graph_to_tmap(route, "block")
    agronav.write_tmap(tmp_path / "block.tmap", t)
    entries = yaml.safe_load((tmp_path / "block.tmap").read_text())
    assert len(entries) == len(route.nodes)
    edges = [x for e in entries for x in e["node"]["edges"]]
    assert len(edges) == 2 * len(route.edges)
    assert {x["action"] for x in edges} == {"move_base"}
    assert entries[0]["meta"] == {"map": "block", "node": "WayPoint1", "pointset": "block"}
    back = agronav.tmap_to_graph(agronav.read_tmap(tmp_path / "block.tmap"))
    np.testing.assert_allclose(np.asarray(back.nodes), np.asarray(route.nodes), atol=0)


def test_polytunnel_map_plans_between_its_nodes(real) -> None:
    tmap = real("polytunnel_maps/riseholme.tmap")
    t = agronav.read_tmap(tmap)
    grid, _ = agronav.read_nav2_map(tmap.with_suffix(".yaml"))
    m = agronav.build_map_from_tmap(t, occupancy=grid)
    assert m.report.components == 1
    planner = agronav.Planner(m)
    rng = np.random.default_rng(0)
    for _ in range(10):
        i, j = rng.choice(len(t.node_names), 2, replace=False)
        (xa, ya), (xb, yb) = t.positions[i], t.positions[j]
        r = planner.plan((xa, ya, 0.0), (xb, yb, 0.0))
        assert r.ok, r.message
        assert r.length >= np.hypot(xb - xa, yb - ya) - 0.05


def test_errors_name_the_file(tmp_path: Path) -> None:
    p = tmp_path / "bad.tmap"
    p.write_text("- node:\n    name: A\n    pose: {position: {x: 1, y: 2}}\n"
                 "    edges: [{node: B, edge_id: A_B}]\n")
    with pytest.raises(ValueError, match=r"bad\.tmap.*node 'A'.*'B', which the map does not"):
        agronav.read_tmap(p)


def test_cli_map_plan_and_export(real, tmp_path: Path) -> None:
    exe = ROOT / "build" / "agronav_plan"
    if not exe.is_file():
        pytest.skip("agronav_plan is not built in ./build")
    tmap = real("polytunnel_maps/riseholme.tmap")
    r = subprocess.run([exe, "map", tmap, "--nav2-map", tmap.with_suffix(".yaml"),
                        "-o", tmp_path / "m"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "topological map" in r.stdout and "131 nodes" in r.stdout
    m = agronav.OrchardMap.load(tmp_path / "m")
    assert m.report.input_kind == "tmap" and len(m.graph.nodes) == 131
    r = subprocess.run([exe, "export-tmap", tmp_path / "m", "-o", tmp_path / "out.tmap"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert agronav.read_tmap(tmp_path / "out.tmap").name == "m"
