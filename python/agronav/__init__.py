# SPDX-License-Identifier: Apache-2.0
"""agronav: row-centered global paths for orchard robots (the AGRO-Nav method).

Numpy in, numpy out. Every algorithm runs in the C++ core (``agronav._core``); this package is the
typed layer over it. Coordinates are in the map frame in metres, z up; grids are indexed
``[row, col]`` with row 0 at the lowest y, as in nav_msgs/OccupancyGrid.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _dist_version

from . import _core, metrics
from ._core import CloudInfo, CostMap, GridGeometry, MapMetadata, OccupancyGrid
from .io import (
    inspect_cloud,
    read_cloud,
    read_cost_image,
    read_nav2_map,
    write_cloud_pcd,
    write_cost_image,
    write_nav2_map,
)
from .metrics import (
    PathMetrics,
    PathMetricsConfig,
    RansacConfig,
    evaluate_path,
    ransac_midline_plan,
)

try:
    __version__: str = _dist_version("agronav")
except PackageNotFoundError:  # running from a source tree with a built _core on the path
    __version__ = _core.version()

__all__ = [
    "CloudInfo",
    "CostMap",
    "GridGeometry",
    "MapMetadata",
    "OccupancyGrid",
    "PathMetrics",
    "PathMetricsConfig",
    "RansacConfig",
    "__version__",
    "evaluate_path",
    "metrics",
    "inspect_cloud",
    "read_cloud",
    "read_cost_image",
    "ransac_midline_plan",
    "read_nav2_map",
    "write_cloud_pcd",
    "write_cost_image",
    "write_nav2_map",
]
