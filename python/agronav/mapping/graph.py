# SPDX-License-Identifier: Apache-2.0
"""Tree rows, the topological graph (the paper's Algorithm 1) and the inputs farms already have.

Trunks cross this API as ``(M, 4)`` float64 arrays of ``x, y, radius, points`` (metres; ``points``
is the supporting point or cell count). Inputs may also be ``(M, 2)`` or ``(M, 3)``.
"""

from __future__ import annotations

import os
from typing import Literal, Union

import numpy as np
import numpy.typing as npt

from .. import _core
from .._core import (
    Corridor,
    GraphConfig,
    OccupancyGrid,
    PoleConfig,
    RowFitConfig,
    TopoGraph,
    TreeRow,
)

PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "Corridor",
    "GraphConfig",
    "PoleConfig",
    "RowFitConfig",
    "TopoGraph",
    "TreeRow",
    "build_graph",
    "extract_poles",
    "fit_rows",
    "geo_proj_string",
    "local_to_lonlat",
    "lonlat_to_local",
    "read_route_graph_geojson",
    "read_rows_geojson",
    "read_tree_csv",
    "read_tree_lines_geojson",
    "route_server_graph",
    "write_route_graph_geojson",
    "write_rows_geojson",
]


def fit_rows(trunks: npt.ArrayLike, config: RowFitConfig | None = None) -> list[TreeRow]:
    """Group trunks into tree rows and fit each by PCA (a polyline for a curved row).

    ``trunks``: ``(M, 2+)`` array of ``x, y[, radius[, points]]`` [m], or trunk objects with
    ``center_m``. Returns the rows; ``row.trunk_ids`` index into ``trunks``. Raises ``ValueError``
    ("row fitting: no tree rows found ...") when no row can be formed.
    """
    if not (isinstance(trunks, (list, tuple)) and trunks and hasattr(trunks[0], "center_m")):
        trunks = np.asarray(trunks, dtype=np.float64)
    return _core.fit_rows(trunks, config if config is not None else RowFitConfig())


def build_graph(rows: list[TreeRow], config: GraphConfig | None = None) -> TopoGraph:
    """Build the topological graph of corridors and headland connectors from tree rows.

    ``graph.nodes`` is ``(N, 2)`` [m], ``graph.edges`` ``(E, 2)`` int64, ``graph.edge_lengths``
    ``(E,)`` [m]; ``graph.components()`` lists the connected parts (a split graph is reported, not
    hidden). Raises ``ValueError`` ("build_graph: no corridor ...") when no two rows pair up.
    """
    return _core.build_graph(rows, config if config is not None else GraphConfig())


def write_route_graph_geojson(
    path: PathLike,
    graph: TopoGraph,
    headland_speed_limit: float = 0.0,
    headland_penalty: float = 0.0,
    *,
    origin_lonlat: tuple[float, float] | None = None,
    wgs84: bool = False,
) -> None:
    """Write the graph as a Nav2 Route Server GeoJSON file (corridors kept in an extra member).

    Coordinates are map-frame metres (the ``crs`` member names the frame: its PROJ definition
    when ``origin_lonlat``, the WGS84 ``(lon, lat)`` of the frame's (0, 0), is given), or with
    ``wgs84`` WGS84 longitude/latitude per RFC 7946 (needs ``origin_lonlat``; for GIS tools,
    not for the Route Server).

    Nodes and edges carry ``metadata.class`` ("corridor" or "headland"; connectors between blocks
    are "headland" with ``connector: true``) and, inside corridors, ``metadata.corridor`` (an
    integer >= 0). ``overridable`` is left out, so Nav2's edge scorers apply. A positive
    ``headland_speed_limit`` / ``headland_penalty`` is written as ``speed_limit`` / ``penalty`` on
    every headland edge (as a float); 0 writes nothing. Write :func:`route_server_graph` of a
    planning graph for a file at Nav2's node spacing.
    """
    _core.write_route_graph_geojson(
        os.fspath(path), graph, headland_speed_limit, headland_penalty, origin_lonlat, wgs84
    )


def route_server_graph(graph: TopoGraph, spacing_m: float | None = None) -> TopoGraph:
    """The graph at a node spacing that suits Nav2's Route Server (what ``graph.geojson`` holds).

    Junctions, dead ends, both ends of every corridor, the nodes where corridor and headland edges
    meet and the bends of a chain (more than 5 cm off its chord) are kept; between them each chain
    of degree-2 nodes keeps edges of about ``spacing_m`` [m] (default
    ``GraphConfig().route_spacing_m``), each weighing the length of the chain it replaces.
    """
    if spacing_m is None:
        spacing_m = GraphConfig().route_spacing_m
    return _core.route_server_graph(graph, spacing_m)


def read_route_graph_geojson(path: PathLike) -> TopoGraph:
    """Read a Route Server GeoJSON graph; raises ``ValueError`` naming the file on bad input."""
    return _core.read_route_graph_geojson(os.fspath(path))


def write_rows_geojson(
    path: PathLike,
    rows: list[TreeRow],
    *,
    origin_lonlat: tuple[float, float] | None = None,
    wgs84: bool = False,
) -> None:
    """Write tree rows as GeoJSON LineStrings (properties id, source_id when set, trunks,
    trunk_ids); ``origin_lonlat`` and ``wgs84`` as in :func:`write_route_graph_geojson`."""
    _core.write_rows_geojson(os.fspath(path), rows, origin_lonlat, wgs84)


def read_rows_geojson(path: PathLike) -> list[TreeRow]:
    """Read tree rows written by :func:`write_rows_geojson`."""
    return _core.read_rows_geojson(os.fspath(path))


def read_tree_csv(path: PathLike) -> np.ndarray:
    """Tree positions from a CSV whose header names ``x`` and ``y`` [m] (optional ``radius``).

    Returns an ``(M, 4)`` array ``x, y, radius, points``. Raises ``ValueError`` naming the file and
    the line of any problem.
    """
    return _core.read_tree_csv(os.fspath(path))


def read_tree_lines_geojson(
    path: PathLike,
    *,
    origin_lonlat: tuple[float, float] | None = None,
    coordinates: Literal["auto", "local", "wgs84"] = "auto",
    required_property: str = "",
    label_property: str = "",
) -> tuple[list[TreeRow], list[str], tuple[float, float] | None]:
    """Surveyed tree lines (LineString / MultiLineString features; polygons and points ignored).

    WGS84 longitude/latitude become local east/north metres (``lonlat_to_local`` about
    ``origin_lonlat``, or about the mean coordinate). ``required_property`` keeps only features
    holding that property key; each row's ``source_id`` (and its entry in ``labels``) is the
    value of ``label_property``, else the feature's ``id``. Returns ``(rows, labels,
    origin_used)``, ``origin_used`` being ``(lon, lat)`` or ``None`` for local metres. Raises
    ``ValueError`` naming the file for an origin out of range or over 100 km from the lines,
    with a hint when longitude and latitude look swapped.
    """
    return _core.read_tree_lines_geojson(
        os.fspath(path), origin_lonlat, coordinates, required_property, label_property
    )


def lonlat_to_local(
    lon_deg: float, lat_deg: float, origin_lon_deg: float, origin_lat_deg: float
) -> np.ndarray:
    """East/north metres ``(2,)`` of a WGS84 point [deg] about an origin [deg].

    The equirectangular projection on a sphere of radius 6378137 m: ``x = R·Δλ·cos φ0``,
    ``y = R·Δφ``; the same as PROJ's ``geo_proj_string(origin)``. Its distances differ from the
    ground's by the sphere's error (at 52° N: −0.21 % east-west, +0.05 % north-south; at most
    +0.67 %, north-south on the equator).
    """
    return _core.lonlat_to_local(lon_deg, lat_deg, origin_lon_deg, origin_lat_deg)


def local_to_lonlat(
    x_m: float, y_m: float, origin_lon_deg: float, origin_lat_deg: float
) -> np.ndarray:
    """WGS84 ``(2,)`` longitude, latitude [deg] of a map-frame point [m]: the inverse of
    ``lonlat_to_local``. Raises ``ValueError`` for an origin out of range."""
    return _core.local_to_lonlat(x_m, y_m, origin_lon_deg, origin_lat_deg)


def geo_proj_string(origin_lon_deg: float, origin_lat_deg: float) -> str:
    """The PROJ definition of the map frame about a WGS84 origin (for pyproj, GDAL, QGIS):
    ``+proj=eqc +lat_ts=φ0 +lat_0=φ0 +lon_0=λ0 +x_0=0 +y_0=0 +R=6378137 +units=m +no_defs``."""
    return _core.geo_proj_string(origin_lon_deg, origin_lat_deg)


def extract_poles(grid: OccupancyGrid, config: PoleConfig | None = None) -> np.ndarray:
    """Trunks and poles as the small occupied blobs of an occupancy grid.

    Returns an ``(M, 4)`` array ``x, y, radius, cells`` [m].
    """
    return _core.extract_poles(grid, config if config is not None else PoleConfig())
