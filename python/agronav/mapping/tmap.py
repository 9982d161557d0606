# SPDX-License-Identifier: Apache-2.0
"""STRANDS / LCAS topological maps (``.tmap``, as topological_navigation reads them).

:func:`read_tmap` reads the YAML list of ``{meta, node}`` entries (or its ``tmap2`` form),
:func:`tmap_to_graph` turns it into a :class:`TopoGraph` agronav plans on,
:func:`build_map_from_tmap` into a whole :class:`OrchardMap`; :func:`graph_to_tmap` and
:func:`write_tmap` export agronav's graph (e.g. the Route Server graph) as a ``.tmap``.
"""

from __future__ import annotations

import os
from typing import Union

from .. import _core
from .._core import MapConfig, OccupancyGrid, OrchardMap, TopoGraph, TopologicalMap

PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "TopologicalMap",
    "build_map_from_tmap",
    "graph_to_tmap",
    "read_tmap",
    "tmap_to_graph",
    "write_tmap",
]


def read_tmap(path: PathLike) -> TopologicalMap:
    """Read a ``.tmap``: node names, positions ``(N, 2)`` [m], yaws ``(N,)`` [rad], directed
    edges ``(E, 2)`` (node indices) with their ids and actions. Raises ``ValueError`` naming the
    file and the node (malformed YAML, a node without name or position, a duplicate name, an
    edge to a node the map does not hold, no nodes)."""
    return _core.read_tmap(os.fspath(path))


def write_tmap(path: PathLike, tmap: TopologicalMap) -> None:
    """Write a ``.tmap`` in the list form of the polytunnel files (``meta`` + ``node`` per node,
    each edge with ``action``, ``edge_id``, ``node``, ``top_vel`` 0.55, ...)."""
    _core.write_tmap(os.fspath(path), tmap)


def tmap_to_graph(tmap: TopologicalMap) -> TopoGraph:
    """The undirected graph of a topological map: its nodes in order, one edge per connected pair
    (length = distance [m]; self-loops dropped), no corridors (every edge a headland one)."""
    return _core.tmap_to_graph(tmap)


def graph_to_tmap(graph: TopoGraph, name: str, action: str = "move_base") -> TopologicalMap:
    """A topological map of a graph: node i is ``WayPoint<i+1>`` heading along its first edge;
    each undirected edge becomes two directed edges ``<from>_<to>`` with ``action``."""
    return _core.graph_to_tmap(graph, name, action)


def build_map_from_tmap(
    tmap: TopologicalMap,
    config: MapConfig | None = None,
    occupancy: OccupancyGrid | None = None,
) -> OrchardMap:
    """Build a plannable map from a topological map: its graph (:func:`tmap_to_graph`) on the
    Nav2 occupancy grid it was drawn on (``agronav.read_nav2_map(yaml)[0]`` of the YAML beside
    the ``.tmap``), else on a free grid over its nodes; the cost from that occupancy."""
    return _core.build_map_from_tmap(tmap, config or MapConfig(), occupancy)
