# SPDX-License-Identifier: Apache-2.0
"""graph.geojson of the default preset read the way Nav2's Route Server reads it.

The rules are those of nav2_route: GeoJsonGraphFileLoader (Point features are nodes, LineString /
MultiLineString features directed edges from ``startid`` to ``endid``, metadata values keep their
JSON type: an integer >= 0 loads unsigned, a negative one signed, ``2.0`` a float), a search over
the edges' ``cost``, and PathConverter's corner smoothing (CornerArc in corner_smoothing.hpp,
``smoothing_radius`` 1.0 m by default), which smooths the corner between two consecutive route
edges only when the arc's tangent length ``radius / tan(angle / 2)`` is shorter than both edges.
"""

from __future__ import annotations

import heapq
import itertools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import agronav

SMOOTHING_RADIUS_M = 1.0  # nav2_route PathConverter's default smoothing_radius
REAL_TURN_DEG = 30.0  # a heading change at least this large is a real turn, not a bend


@pytest.fixture(scope="module")
def default_map(tmp_path_factory: pytest.TempPathFactory) -> tuple[agronav.OrchardMap, Path]:
    orchard = agronav.simulate_orchard(agronav.orchard_preset("default"))
    m = agronav.build_map(orchard.cloud)
    d = tmp_path_factory.mktemp("nav2") / "map"
    m.save(d)
    return m, d


def nav2_load(path: Path) -> tuple[dict[int, dict[str, Any]], list[dict[str, Any]]]:
    """Nodes by id (x, y as float32, as nav2_route's Coordinates hold them, and metadata) and the
    directed edges (properties), as GeoJsonGraphFileLoader sorts the features."""
    doc = json.loads(path.read_text())
    nodes: dict[int, dict[str, Any]] = {}
    edges: list[dict[str, Any]] = []
    for f in doc["features"]:
        kind, pr = f["geometry"]["type"], f["properties"]
        if kind == "Point":
            x, y = f["geometry"]["coordinates"][:2]
            nodes[pr["id"]] = {"xy": np.array([x, y], dtype=np.float32),
                               "metadata": pr.get("metadata", {})}
        elif kind in ("MultiLineString", "LineString"):
            edges.append(pr)
    return nodes, edges


def corner_is_valid(start: np.ndarray, corner: np.ndarray, end: np.ndarray,
                    radius: float = SMOOTHING_RADIUS_M) -> bool:
    """CornerArc(start, corner, end, radius).isCornerValid(), in float32 arithmetic as Nav2's
    (the shallow-angle test compares the float angle with the double M_PI)."""
    f32 = np.float32
    s, c, e = (np.asarray(p, dtype=f32) for p in (start, corner, end))
    a = f32(np.hypot(c[0] - s[0], c[1] - s[1]))
    b = f32(np.hypot(e[0] - c[0], e[1] - c[1]))
    if a == 0.0 or b == 0.0:
        return False
    with np.errstate(invalid="ignore"):
        angle = f32(np.arccos(((s[0] - c[0]) * (e[0] - c[0]) + (s[1] - c[1]) * (e[1] - c[1]))
                              / (a * b)))
    if abs(float(angle)) < 1e-9 or abs(float(angle) - math.pi) < 1e-9:
        return False  # "no need to smooth an angle that is very shallow"
    tangent = f32(radius) / np.tan(f32(abs(angle)) / f32(2.0))
    return bool(tangent < a and tangent < b)  # False for NaN, as in C++


def heading_change_deg(start: np.ndarray, corner: np.ndarray, end: np.ndarray) -> float:
    u, v = corner - start, end - corner
    c = float(u @ v) / (float(np.linalg.norm(u)) * float(np.linalg.norm(v)))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def shortest_route(edges: list[dict[str, Any]], source: int, target: int) -> list[dict[str, Any]]:
    """Dijkstra over the directed edges' cost, as the Route Server's planner without scorers."""
    out: dict[int, list[dict[str, Any]]] = {}
    for e in edges:
        out.setdefault(e["startid"], []).append(e)
    dist = {source: 0.0}
    via: dict[int, dict[str, Any]] = {}
    heap = [(0.0, source)]
    while heap:
        d, v = heapq.heappop(heap)
        if v == target:
            break
        if d > dist[v]:
            continue
        for e in out.get(v, []):
            nd = d + e["cost"]
            if nd < dist.get(e["endid"], math.inf):
                dist[e["endid"]] = nd
                via[e["endid"]] = e
                heapq.heappush(heap, (nd, e["endid"]))
    assert target in via, f"no route from node {source} to node {target}"
    route = []
    v = target
    while v != source:
        route.append(via[v])
        v = via[v]["startid"]
    return route[::-1]


def corridor_stops(nodes: dict[int, dict[str, Any]]) -> tuple[list[int], list[int]]:
    """Each corridor's first and last node (by metadata.order), and its middle node."""
    by_corridor: dict[int, list[tuple[int, int]]] = {}
    for i, n in nodes.items():
        md = n["metadata"]
        if "corridor" in md:
            by_corridor.setdefault(md["corridor"], []).append((md["order"], i))
    ends, middles = [], []
    for members in by_corridor.values():
        members.sort()
        ends += [members[0][1], members[-1][1]]
        middles.append(members[len(members) // 2][1])
    return ends, middles


def test_corner_smoothing_accepts_every_real_turn(default_map):
    _, d = default_map
    nodes, edges = nav2_load(d / "graph.geojson")
    ends, middles = corridor_stops(nodes)
    assert len(ends) == 14 and len(middles) == 7  # 7 corridors
    turns = accepted = corners = smoothed = 0
    for source, target in itertools.combinations(ends + middles, 2):
        route = shortest_route(edges, source, target)
        for e, nxt in zip(route, route[1:]):
            p0, p1, p2 = (nodes[e["startid"]]["xy"], nodes[e["endid"]]["xy"],
                          nodes[nxt["endid"]]["xy"])
            ok = corner_is_valid(p0, p1, p2)
            corners += 1
            smoothed += ok
            turn_deg = heading_change_deg(p0, p1, p2)
            # Nav2 leaves a corner unsmoothed (and joins it straight) only where the route goes
            # straight on: float rounding may put the cosine just below -1, and acos gives NaN.
            assert ok or turn_deg < 1.0, f"the bend at node {e['endid']} cannot be smoothed"
            if turn_deg >= REAL_TURN_DEG:
                turns += 1
                accepted += ok
                assert ok, f"the turn at node {e['endid']} cannot be smoothed"
    # From the middle of one corridor to the middle of another a route turns twice: out of the
    # corridor into the headland, and into the other corridor.
    assert turns >= 2 * 21 and accepted == turns
    print(f"{len(ends + middles)} stops, {corners} corners, {smoothed} smoothed; "
          f"{accepted} of {turns} real turns")
    assert corners > turns


def test_no_short_edge_and_a_node_at_every_corridor_end(default_map):
    m, d = default_map
    nodes, edges = nav2_load(d / "graph.geojson")
    for e in edges:
        a, b = nodes[e["startid"]]["xy"], nodes[e["endid"]]["xy"]
        assert float(np.linalg.norm(b - a)) >= 0.5 and e["cost"] >= 0.5
    lengths = np.array([e["cost"] for e in edges])
    assert 1.0 <= float(np.median(lengths)) <= 3.0
    xy = np.array([n["xy"] for n in nodes.values()], dtype=np.float64)
    g = m.graph
    for c, corridor in enumerate(g.corridors):
        for v in (corridor.nodes[0], corridor.nodes[-1]):
            k = int(np.argmin(np.linalg.norm(xy - g.nodes[v], axis=1)))
            assert np.linalg.norm(xy[k] - g.nodes[v]) < 1e-5, f"corridor {c}: no end node"
            assert list(nodes.values())[k]["metadata"]["corridor"] == c
    # The corridor ends lie beyond the ends of their rows (the headland nodes).
    for c, corridor in enumerate(g.corridors):
        row = m.rows[corridor.row_a].line
        u = (row[-1] - row[0]) / np.linalg.norm(row[-1] - row[0])
        ends = (corridor.nodes[0], corridor.nodes[-1])
        s = sorted(float((g.nodes[v] - row[0]) @ u) for v in ends)
        assert s[0] < 0.0 and s[1] > float((row[-1] - row[0]) @ u), f"corridor {c}"


def test_the_file_round_trips_with_stable_metadata_types(default_map):
    m, d = default_map
    path = d / "graph.geojson"
    doc = json.loads(path.read_text())
    points = [f for f in doc["features"] if f["geometry"]["type"] == "Point"]
    lines = [f for f in doc["features"] if f["geometry"]["type"] == "MultiLineString"]
    back = agronav.read_route_graph_geojson(path)
    assert len(back.nodes) == len(points) and 2 * len(back.edges) == len(lines)
    assert back == agronav.route_server_graph(m.graph)
    assert len(back.corridors) == len(m.graph.corridors)
    assert len(back.components()) == 1
    for i, f in enumerate(points):
        md = f["properties"]["metadata"]
        assert back.node_corridor[i] == md.get("corridor", -1)
    for c, corridor in enumerate(back.corridors):
        orders = [points[v]["properties"]["metadata"]["order"] for v in corridor.nodes]
        assert orders == list(range(len(corridor.nodes))), f"corridor {c}"
    # One JSON type per key: Nav2 keeps it (a plugin's getValue<T> throws on another type).
    for f in points + lines:
        pr = f["properties"]
        md = pr["metadata"]
        assert md["class"] in ("corridor", "headland")
        assert ("corridor" in md) == (md["class"] == "corridor")
        if "corridor" in md:
            assert type(md["corridor"]) is int and md["corridor"] >= 0
        assert pr.get("overridable", True) is True
        if f in lines:
            assert type(pr["cost"]) is float
            assert "speed_limit" not in md and "penalty" not in md  # not asked for
        assert all(type(x) is float for x in np.ravel(f["geometry"]["coordinates"]).tolist())
    # agronav.yaml lists the file's components.
    text = (d / "agronav.yaml").read_text()
    section = text[text.index("route_graph:"):]
    assert f"nodes: {len(points)}" in section and f"edges: {len(lines) // 2}" in section
    assert "corridors: [0, 1, 2, 3, 4, 5, 6]" in section


def test_headland_metadata_from_the_config(default_map, tmp_path: Path):
    m, _ = default_map
    config = agronav.MapConfig()
    config.graph.route_headland_speed_limit = 0.5
    config.graph.route_headland_penalty = 2.0
    lines_map = agronav.build_map_from_rows(m.rows, config)
    lines_map.save(tmp_path / "m")
    _, edges = nav2_load(tmp_path / "m" / "graph.geojson")
    headland = [e for e in edges if e["metadata"]["class"] == "headland"]
    assert headland
    for e in edges:
        md = e["metadata"]
        assert ("speed_limit" in md) == (md["class"] == "headland")
    for e in headland:
        assert type(e["metadata"]["speed_limit"]) is float and e["metadata"]["speed_limit"] == 0.5
        assert type(e["metadata"]["penalty"]) is float and e["metadata"]["penalty"] == 2.0
    # The planning graph has no such metadata.
    _, dense = nav2_load(tmp_path / "m" / "planning_graph.geojson")
    assert not any("speed_limit" in e["metadata"] for e in dense)
    with pytest.raises(ValueError, match="graph.route_spacing_m"):
        agronav.MapConfig.from_yaml("graph:\n  route_spacing_m: 0.1\n")
    with pytest.raises(ValueError, match="graph.route_headland_penalty"):
        agronav.MapConfig.from_yaml("graph:\n  route_headland_penalty: -1\n")


def test_a_loaded_map_plans_the_same_routes(default_map):
    m, d = default_map
    back = agronav.load_map(d)
    assert back.graph == m.graph
    start, goal = (-3.5, 10.0, 0.0), (101.0, 18.0, 0.0)
    via = [(50.0, 10.0), (50.0, 14.0)]
    a = agronav.Planner(m).plan(start, goal, via=via)
    b = agronav.Planner(back).plan(start, goal, via=via)
    assert a.ok and b.ok
    assert np.array_equal(a.poses, b.poses)
