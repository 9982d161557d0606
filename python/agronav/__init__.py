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
from .map import (
    BuildReport,
    GridConfig,
    MapConfig,
    OrchardMap,
    build_costmap,
    build_map,
    build_map_from_occupancy,
    build_map_from_rows,
    build_map_from_trees,
    build_occupancy,
    dump_config,
    linear_cost,
    load_map,
    load_map_config,
    save_map,
)
from .metrics import (
    PathMetrics,
    PathMetricsConfig,
    RansacConfig,
    evaluate_path,
    ransac_midline_plan,
)
from .planner import (
    Planner,
    PlannerConfig,
    PlanResult,
    PlanStatus,
    StageTimes,
    astar,
    theta_star,
)
from .synthetic import (
    CloudStats,
    CloudStatsConfig,
    GroundConfig,
    GroundModel,
    OrchardBlockSpec,
    OrchardSpec,
    SyntheticOrchard,
    TrunkDetectorConfig,
    TrunkStats,
    cloud_stats,
    detect_trunks,
    estimate_ground,
    lio_sam_apple_reference,
    orchard_ground_height,
    orchard_preset,
    orchard_preset_names,
    simulate_orchard,
)

try:
    __version__: str = _dist_version("agronav")
except PackageNotFoundError:  # running from a source tree with a built _core on the path
    __version__ = _core.version()

__all__ = [
    "BuildReport",
    "CloudInfo",
    "Corridor",
    "CostMap",
    "GraphConfig",
    "GridConfig",
    "GridGeometry",
    "GroundConfig",
    "GroundModel",
    "MapConfig",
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
    "OrchardBlockSpec",
    "OrchardMap",
    "OrchardSpec",
    "PathMetrics",
    "PathMetricsConfig",
    "PlanResult",
    "PlanStatus",
    "Planner",
    "PlannerConfig",
    "RansacConfig",
    "StageTimes",
    "SyntheticOrchard",
    "TrunkDetectorConfig",
    "TrunkStats",
    "CloudStats",
    "CloudStatsConfig",
    "cloud_stats",
    "lio_sam_apple_reference",
    "__version__",
    "astar",
    "build_costmap",
    "build_map",
    "build_map_from_occupancy",
    "build_map_from_rows",
    "build_map_from_trees",
    "build_occupancy",
    "detect_trunks",
    "dump_config",
    "estimate_ground",
    "evaluate_path",
    "inspect_cloud",
    "linear_cost",
    "load_map",
    "load_map_config",
    "metrics",
    "orchard_ground_height",
    "orchard_preset",
    "orchard_preset_names",
    "ransac_midline_plan",
    "read_cloud",
    "read_cost_image",
    "read_nav2_map",
    "save_map",
    "simulate_orchard",
    "theta_star",
    "write_cloud_pcd",
    "write_cost_image",
    "write_nav2_map",
]
