# SPDX-License-Identifier: Apache-2.0
"""agronav: row-centered global paths for orchard robots (the AGRO-Nav method).

Numpy in, numpy out. Every algorithm runs in the C++ core (``agronav._core``); this package is the
typed layer over it. Coordinates are in the map frame in metres, z up; grids are indexed
``[row, col]`` with row 0 at the lowest y, as in nav_msgs/OccupancyGrid.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _dist_version

from . import _core
from ._core import CloudInfo, CostMap, GridGeometry, MapMetadata, OccupancyGrid
from .graph import (
    Corridor,
    GraphConfig,
    PoleConfig,
    RowFitConfig,
    TopoGraph,
    TreeRow,
    build_graph,
    extract_poles,
    fit_rows,
    lonlat_to_local,
    read_route_graph_geojson,
    read_rows_geojson,
    read_tree_csv,
    read_tree_lines_geojson,
    write_route_graph_geojson,
    write_rows_geojson,
)
from .io import (
    inspect_cloud,
    read_cloud,
    read_cost_image,
    read_nav2_map,
    write_cloud_pcd,
    write_cost_image,
    write_nav2_map,
)

try:
    __version__: str = _dist_version("agronav")
except PackageNotFoundError:  # running from a source tree with a built _core on the path
    __version__ = _core.version()

__all__ = [
    "CloudInfo",
    "Corridor",
    "CostMap",
    "GraphConfig",
    "GridGeometry",
    "MapMetadata",
    "OccupancyGrid",
    "PoleConfig",
    "RowFitConfig",
    "TopoGraph",
    "TreeRow",
    "__version__",
    "build_graph",
    "extract_poles",
    "fit_rows",
    "lonlat_to_local",
    "read_route_graph_geojson",
    "read_rows_geojson",
    "read_tree_csv",
    "read_tree_lines_geojson",
    "write_route_graph_geojson",
    "write_rows_geojson",
    "inspect_cloud",
    "read_cloud",
    "read_cost_image",
    "read_nav2_map",
    "write_cloud_pcd",
    "write_cost_image",
    "write_nav2_map",
]
