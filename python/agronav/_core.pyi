"""
agronav native core (private: import agronav instead)
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import os
import typing
__all__: list[str] = ['BuildReport', 'CloudInfo', 'CloudStats', 'CloudStatsConfig', 'Corridor', 'CostMap', 'CoverageMetrics', 'CoverageResult', 'GraphConfig', 'GridConfig', 'GridGeometry', 'GroundConfig', 'GroundModel', 'MapConfig', 'MapMetadata', 'MapMode', 'MidlineEstimate', 'ObstacleModel', 'OccupancyGrid', 'OrchardBlockSpec', 'OrchardCorridor', 'OrchardMap', 'OrchardRow', 'OrchardSpec', 'OrchardTree', 'OrchardTruth', 'PathMetrics', 'PathMetricsConfig', 'PlanResult', 'PlanStatus', 'Planner', 'PlannerConfig', 'PoleConfig', 'RansacConfig', 'RowFitConfig', 'RowLineFit', 'SegmentKind', 'SmoothingConfig', 'StageTimes', 'Summary', 'ThetaStarConfig', 'TopoGraph', 'TopologicalMap', 'TreeRow', 'TrunkDetectorConfig', 'TrunkStats', 'astar', 'build_costmap', 'build_graph', 'build_map', 'build_map_from_occupancy', 'build_map_from_rows', 'build_map_from_tmap', 'build_map_from_trees', 'build_occupancy', 'clearance_profile', 'cloud_stats', 'corridor_blocks', 'corridor_coverage', 'cost_colors', 'count_crossings', 'detect_trunks', 'dump_map_config', 'dump_planner_config', 'estimate_ground', 'estimate_midline', 'evaluate_path_arrays', 'extract_poles', 'fit_rows', 'geo_proj_string', 'graph_to_tmap', 'inscribed_radius_m', 'inspect_cloud', 'linear_cost', 'lio_sam_apple_reference', 'load_map', 'load_map_config', 'load_planner_config', 'local_to_lonlat', 'lonlat_to_local', 'orchard_ground_height', 'orchard_preset', 'orchard_preset_names', 'parse_coverage_order', 'parse_map_config', 'parse_planner_config', 'plan_with', 'polyline_length', 'ransac_midline_plan', 'read_cloud', 'read_cost_image', 'read_nav2_map', 'read_route_graph_geojson', 'read_rows_geojson', 'read_tmap', 'read_tree_csv', 'read_tree_lines_geojson', 'reference_points', 'render_map', 'render_palette', 'round_step_m', 'route_server_graph', 'row_extent', 'save_map', 'simulate_orchard', 'summarize', 'theta_star', 'tmap_to_graph', 'traversed_corridors_of', 'version', 'write_cloud_pcd', 'write_cost_image', 'write_nav2_map', 'write_png', 'write_route_graph_geojson', 'write_rows_geojson', 'write_tmap']
class ObstacleModel:
    """
    Which cost-map cells are obstacles (Nav2 lethal_from, allow_unknown)
    """
    def __copy__(self) -> ObstacleModel:
        ...
    def __deepcopy__(self, memo: dict) -> ObstacleModel:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def allow_unknown(self) -> bool:
        """
        treat unknown (255) cells as passable
        """
    @allow_unknown.setter
    def allow_unknown(self, arg0: bool) -> None:
        ...
    @property
    def lethal_from(self) -> int:
        """
        cells with cost >= this are obstacles (Nav2: 253, inscribed)
        """
    @lethal_from.setter
    def lethal_from(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class GridGeometry:
    __hash__: typing.ClassVar[None] = None  # type: ignore[assignment]
    def __eq__(self, other: object) -> bool:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, width: typing.SupportsInt | typing.SupportsIndex, height: typing.SupportsInt | typing.SupportsIndex, resolution_m: typing.SupportsFloat | typing.SupportsIndex, origin_x_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, origin_y_m: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def cell_center(self, col: typing.SupportsInt | typing.SupportsIndex, row: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    def world_to_cell(self, x_m: typing.SupportsFloat | typing.SupportsIndex, y_m: typing.SupportsFloat | typing.SupportsIndex) -> typing.Any:
        """
        (col, row) of the cell holding a point, or None
        """
    @property
    def height(self) -> int:
        ...
    @height.setter
    def height(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def origin_x_m(self) -> float:
        ...
    @origin_x_m.setter
    def origin_x_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def origin_y_m(self) -> float:
        ...
    @origin_y_m.setter
    def origin_y_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def origin_yaw_rad(self) -> float:
        ...
    @origin_yaw_rad.setter
    def origin_yaw_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resolution_m(self) -> float:
        ...
    @resolution_m.setter
    def resolution_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def width(self) -> int:
        ...
    @width.setter
    def width(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class OccupancyGrid:
    """
    Occupancy: 0 free .. 100 occupied, -1 unknown
    """
    def __init__(self, geometry: GridGeometry, data: typing.Annotated[numpy.typing.ArrayLike, numpy.int8]) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def data(self) -> numpy.typing.NDArray[numpy.int8]:
        """
        (height, width) array, row 0 = lowest y (a copy)
        """
    @property
    def geometry(self) -> GridGeometry:
        ...
class CostMap:
    """
    Nav2 costs: 0 free .. 252, 253 inscribed, 254 lethal, 255 unknown
    """
    def __init__(self, geometry: GridGeometry, data: typing.Annotated[numpy.typing.ArrayLike, numpy.uint8]) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def data(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        (height, width) array, row 0 = lowest y (a copy)
        """
    @property
    def geometry(self) -> GridGeometry:
        ...
class CloudInfo:
    def __repr__(self) -> str:
        ...
    @property
    def fields(self) -> list[str]:
        ...
    @property
    def finite_points(self) -> int:
        ...
    @property
    def format(self) -> str:
        ...
    @property
    def max(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def min(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def points(self) -> int:
        ...
class MapMode:
    """
    Members:
    
      TRINARY
    
      SCALE
    
      RAW
    """
    RAW: typing.ClassVar[MapMode]
    SCALE: typing.ClassVar[MapMode]
    TRINARY: typing.ClassVar[MapMode]
    __members__: typing.ClassVar[dict[str, MapMode]]
    @typing.overload
    def __eq__(self, other: MapMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: MapMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class MapMetadata:
    @property
    def free_thresh(self) -> float:
        ...
    @property
    def image(self) -> str:
        ...
    @property
    def mode(self) -> str:
        ...
    @property
    def negate(self) -> bool:
        ...
    @property
    def occupied_thresh(self) -> float:
        ...
    @property
    def origin(self) -> tuple[float, float, float]:
        ...
    @property
    def resolution_m(self) -> float:
        ...
class OrchardBlockSpec:
    """
    One block of parallel (or curved) rows. Fields can be given as keyword arguments; assign origin_m as a whole (a copy is read).
    """
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override attributes by name (a nested config takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def curve_radius_m(self) -> float:
        ...
    @curve_radius_m.setter
    def curve_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def heading_rad(self) -> float:
        ...
    @heading_rad.setter
    def heading_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def origin_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @origin_m.setter
    def origin_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def row_spacing_m(self) -> float:
        ...
    @row_spacing_m.setter
    def row_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rows(self) -> int:
        ...
    @rows.setter
    def rows(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tree_spacing_m(self) -> float:
        ...
    @tree_spacing_m.setter
    def tree_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trees_per_row(self) -> int:
        ...
    @trees_per_row.setter
    def trees_per_row(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class OrchardSpec:
    """
    A synthetic orchard (fields as keyword arguments). `blocks` is a list: assign a new list to change it (spec.blocks = [b]); editing an element of spec.blocks in place changes a copy.
    """
    trunk_sides_only: bool
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override attributes by name (a nested config takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def blocks(self) -> list[OrchardBlockSpec]:
        ...
    @blocks.setter
    def blocks(self, arg0: collections.abc.Sequence[OrchardBlockSpec]) -> None:
        ...
    @property
    def canopy_base_m(self) -> float:
        ...
    @canopy_base_m.setter
    def canopy_base_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_base_spread_m(self) -> float:
        ...
    @canopy_base_spread_m.setter
    def canopy_base_spread_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_offset_m(self) -> float:
        ...
    @canopy_offset_m.setter
    def canopy_offset_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_radius_max_m(self) -> float:
        ...
    @canopy_radius_max_m.setter
    def canopy_radius_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_radius_min_m(self) -> float:
        ...
    @canopy_radius_min_m.setter
    def canopy_radius_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_top_m(self) -> float:
        ...
    @canopy_top_m.setter
    def canopy_top_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def density(self) -> float:
        ...
    @density.setter
    def density(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drift_m(self) -> float:
        ...
    @drift_m.setter
    def drift_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drift_wavelength_m(self) -> float:
        ...
    @drift_wavelength_m.setter
    def drift_wavelength_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def far_structures_m(self) -> float:
        ...
    @far_structures_m.setter
    def far_structures_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def grass_tufts_per_100m2(self) -> float:
        ...
    @grass_tufts_per_100m2.setter
    def grass_tufts_per_100m2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_hole_fraction(self) -> float:
        ...
    @ground_hole_fraction.setter
    def ground_hole_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_noise_m(self) -> float:
        ...
    @ground_noise_m.setter
    def ground_noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_points_per_m2(self) -> float:
        ...
    @ground_points_per_m2.setter
    def ground_points_per_m2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_slope(self) -> float:
        ...
    @ground_slope.setter
    def ground_slope(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def headland_m(self) -> float:
        ...
    @headland_m.setter
    def headland_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def low_branch_probability(self) -> float:
        ...
    @low_branch_probability.setter
    def low_branch_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_missing_run(self) -> int:
        ...
    @max_missing_run.setter
    def max_missing_run(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_fraction(self) -> float:
        ...
    @outlier_fraction.setter
    def outlier_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def point_spacing_m(self) -> float:
        ...
    @point_spacing_m.setter
    def point_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def row_clutter_half_width_m(self) -> float:
        ...
    @row_clutter_half_width_m.setter
    def row_clutter_half_width_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def row_clutter_per_m2(self) -> float:
        ...
    @row_clutter_per_m2.setter
    def row_clutter_per_m2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def slope_heading_rad(self) -> float:
        ...
    @slope_heading_rad.setter
    def slope_heading_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sucker_probability(self) -> float:
        ...
    @sucker_probability.setter
    def sucker_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def surface_keep_fraction(self) -> float:
        ...
    @surface_keep_fraction.setter
    def surface_keep_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tree_clutter_points(self) -> float:
        ...
    @tree_clutter_points.setter
    def tree_clutter_points(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_points_per_m(self) -> float:
        ...
    @trunk_points_per_m.setter
    def trunk_points_per_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_position_noise_m(self) -> float:
        ...
    @trunk_position_noise_m.setter
    def trunk_position_noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_radius_max_m(self) -> float:
        ...
    @trunk_radius_max_m.setter
    def trunk_radius_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_radius_min_m(self) -> float:
        ...
    @trunk_radius_min_m.setter
    def trunk_radius_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_side_half_angle_rad(self) -> float:
        ...
    @trunk_side_half_angle_rad.setter
    def trunk_side_half_angle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_surface_noise_m(self) -> float:
        ...
    @trunk_surface_noise_m.setter
    def trunk_surface_noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def undulation_m(self) -> float:
        ...
    @undulation_m.setter
    def undulation_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def undulation_wavelength_m(self) -> float:
        ...
    @undulation_wavelength_m.setter
    def undulation_wavelength_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def voxel_leaf_m(self) -> float:
        ...
    @voxel_leaf_m.setter
    def voxel_leaf_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class OrchardTree:
    """
    A true tree: centre, radius, block and row.
    """
    def __repr__(self) -> str:
        ...
    @property
    def block(self) -> int:
        ...
    @property
    def center_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def radius_m(self) -> float:
        ...
    @property
    def row(self) -> int:
        """
        row index within the block
        """
class OrchardRow:
    """
    A true tree line through all layout positions.
    """
    def __repr__(self) -> str:
        ...
    @property
    def block(self) -> int:
        ...
    @property
    def line(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 2) [m]: 2 points for a straight row, <= 0.5 m steps on an arc
        """
class OrchardCorridor:
    """
    The centerline between two adjacent rows.
    """
    def __repr__(self) -> str:
        ...
    @property
    def block(self) -> int:
        ...
    @property
    def centerline(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 2) [m], first to last position
        """
    @property
    def row_a(self) -> int:
        """
        index into OrchardTruth.rows
        """
    @property
    def row_b(self) -> int:
        """
        index into OrchardTruth.rows
        """
    @property
    def spacing_m(self) -> float:
        ...
class OrchardTruth:
    """
    Ground truth of a synthetic orchard.
    """
    def __repr__(self) -> str:
        ...
    def to_json(self) -> str:
        """
        the truth.json text of `agronav_plan simulate`
        """
    @property
    def corridors(self) -> list[OrchardCorridor]:
        ...
    @property
    def rows(self) -> list[OrchardRow]:
        ...
    @property
    def tree_block_row(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (T, 2) int32: block and row (within the block) of each tree
        """
    @property
    def tree_list(self) -> list[OrchardTree]:
        """
        the trees as OrchardTree objects
        """
    @property
    def trees(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (T, 3) float64: x, y, radius [m] of every kept tree
        """
class GroundConfig:
    """
    Settings of the local-ground estimate.
    """
    def __copy__(self) -> GroundConfig:
        ...
    def __deepcopy__(self, memo: dict) -> GroundConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def cell_m(self) -> float:
        """
        size of the ground grid's cells [m]
        """
    @cell_m.setter
    def cell_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_slope(self) -> float:
        """
        steepest ground the estimate follows [rise / run]
        """
    @max_slope.setter
    def max_slope(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_points(self) -> int:
        """
        cells with fewer points hold no estimate (filled from around)
        """
    @min_points.setter
    def min_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_margin_m(self) -> float:
        """
        a cell farther than this (plus max_slope x distance) from the median of its 5 x 5 neighbours is rejected [m]
        """
    @outlier_margin_m.setter
    def outlier_margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def percentile(self) -> float:
        """
        the cell's ground is this low quantile of its z values
        """
    @percentile.setter
    def percentile(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def refine_band_m(self) -> float:
        """
        last, each cell moves by the mean residual of its points within this distance of the estimate (0: no refinement) [m]
        """
    @refine_band_m.setter
    def refine_band_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def smoothing_passes(self) -> int:
        """
        3 x 3 mean filter passes over the grid
        """
    @smoothing_passes.setter
    def smoothing_passes(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def window_m(self) -> float:
        """
        the cell's ground is never above the lowest of its points that window_points points lie within this of [m]
        """
    @window_m.setter
    def window_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def window_points(self) -> int:
        """
        points the lowest dense layer of a cell holds (0: the quantile alone)
        """
    @window_points.setter
    def window_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class GroundModel:
    """
    Grid of local ground heights.
    """
    def __repr__(self) -> str:
        ...
    def height_at(self, x_m: typing.SupportsFloat | typing.SupportsIndex, y_m: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def cell_m(self) -> float:
        ...
    @property
    def height(self) -> int:
        ...
    @property
    def origin_x_m(self) -> float:
        ...
    @property
    def origin_y_m(self) -> float:
        ...
    @property
    def width(self) -> int:
        ...
    @property
    def z_m(self) -> numpy.typing.NDArray[numpy.float32]:
        """
        (height, width) float32 ground heights, row 0 = lowest y (a copy)
        """
class TrunkDetectorConfig:
    """
    Settings of trunk detection.
    """
    def __copy__(self) -> TrunkDetectorConfig:
        ...
    def __deepcopy__(self, memo: dict) -> TrunkDetectorConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def band_max_m(self) -> float:
        """
        upper edge of the trunk band above local ground [m]
        """
    @band_max_m.setter
    def band_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def band_min_m(self) -> float:
        """
        lower edge of the trunk band above local ground [m]
        """
    @band_min_m.setter
    def band_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_background_m(self) -> float:
        """
        the background is counted in the ring from 1.5 x blob_radius_m out to this [m]
        """
    @blob_background_m.setter
    def blob_background_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_min_levels(self) -> int:
        """
        the blob's voxels occupy this many of the band's 0.1 m height levels
        """
    @blob_min_levels.setter
    def blob_min_levels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_min_points(self) -> int:
        """
        a blob on its own needs this many voxels and
        """
    @blob_min_points.setter
    def blob_min_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_min_roundness(self) -> float:
        """
        the smaller over the larger eigenvalue of the spread of the voxels around a blob is at least this (rejects walls, fences, hedges)
        """
    @blob_min_roundness.setter
    def blob_min_roundness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_radius_m(self) -> float:
        """
        a blob's points lie within this of its centre [m]
        """
    @blob_radius_m.setter
    def blob_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_separation_m(self) -> float:
        """
        two trunks are at least this far apart [m]
        """
    @blob_separation_m.setter
    def blob_separation_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_sigma(self) -> float:
        """
        this many standard deviations above the background count
        """
    @blob_sigma.setter
    def blob_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_weak_points(self) -> int:
        """
        weaker blobs (this many voxels and
        """
    @blob_weak_points.setter
    def blob_weak_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def blob_weak_sigma(self) -> float:
        """
        this many sigmas) count only where the row structure confirms them
        """
    @blob_weak_sigma.setter
    def blob_weak_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_check_m(self) -> float:
        """
        a weak blob also needs canopy: points up to this far above the band [m]
        """
    @canopy_check_m.setter
    def canopy_check_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_radius_m(self) -> float:
        """
        within this of its centre [m]
        """
    @canopy_radius_m.setter
    def canopy_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def circle_inlier_m(self) -> float:
        """
        points farther than this from the fitted circle are outliers of the fit [m]
        """
    @circle_inlier_m.setter
    def circle_inlier_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cluster_tolerance_m(self) -> float:
        """
        Euclidean clustering distance [m]
        """
    @cluster_tolerance_m.setter
    def cluster_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground(self) -> GroundConfig:
        """
        the local-ground estimate
        """
    @ground.setter
    def ground(self, arg0: GroundConfig) -> None:
        ...
    @property
    def max_circle_offset(self) -> float:
        """
        the circle's centre lies within this fraction of its radius (plus circle_inlier_m) of its inliers' centroid
        """
    @max_circle_offset.setter
    def max_circle_offset(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_cluster_points(self) -> int:
        """
        larger clusters (in voxels) are walls or hedges
        """
    @max_cluster_points.setter
    def max_cluster_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_fit_rmse_m(self) -> float:
        """
        RMS distance of the inliers from the circle above this: not a trunk [m]
        """
    @max_fit_rmse_m.setter
    def max_fit_rmse_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_footprint_m(self) -> float:
        """
        clusters whose horizontal extent exceeds this are rejected before the circle fit [m]
        """
    @max_footprint_m.setter
    def max_footprint_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_radius_m(self) -> float:
        """
        trunks wider than this (canopy, bushes) are rejected [m]
        """
    @max_radius_m.setter
    def max_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_arc_sectors(self) -> int:
        """
        below 3 x min_circle_inliers inliers, they must cover this many of the 8 45-degree sectors around the centre
        """
    @min_arc_sectors.setter
    def min_arc_sectors(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_canopy_fraction(self) -> float:
        """
        at least this fraction of the median count above the trunks found
        """
    @min_canopy_fraction.setter
    def min_canopy_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_circle_inliers(self) -> int:
        """
        a circle needs this many inlier voxels (sparser trunks are left to the blob search)
        """
    @min_circle_inliers.setter
    def min_circle_inliers(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_cluster_points(self) -> int:
        """
        smaller clusters (in voxels) are noise
        """
    @min_cluster_points.setter
    def min_cluster_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_inlier_fraction(self) -> float:
        """
        fewer circle inliers than this fraction: not a trunk
        """
    @min_inlier_fraction.setter
    def min_inlier_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_radius_m(self) -> float:
        """
        trunks thinner than this are rejected [m]
        """
    @min_radius_m.setter
    def min_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_vertical_fraction(self) -> float:
        """
        a cluster must span this fraction of the band height
        """
    @min_vertical_fraction.setter
    def min_vertical_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def row_offset_m(self) -> float:
        """
        row structure: a weak blob lies this close to the line through two trunks of its row [m]
        """
    @row_offset_m.setter
    def row_offset_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def row_spacing_tolerance(self) -> float:
        """
        and within this fraction of the local tree spacing of a whole number of spacings from both
        """
    @row_spacing_tolerance.setter
    def row_spacing_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def voxel_m(self) -> float:
        """
        voxel size of the downsampling before clustering [m]
        """
    @voxel_m.setter
    def voxel_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TrunkStats:
    """
    Counts and times of one detection run.
    """
    def __repr__(self) -> str:
        ...
    @property
    def band_ms(self) -> float:
        ...
    @property
    def band_points(self) -> int:
        ...
    @property
    def blob_candidates(self) -> int:
        ...
    @property
    def blob_rejected(self) -> int:
        ...
    @property
    def blob_trunks(self) -> int:
        ...
    @property
    def circle_trunks(self) -> int:
        ...
    @property
    def cluster_ms(self) -> float:
        ...
    @property
    def clusters(self) -> int:
        ...
    @property
    def dropped_points(self) -> int:
        ...
    @property
    def fit_ms(self) -> float:
        ...
    @property
    def ground_ms(self) -> float:
        ...
    @property
    def input_points(self) -> int:
        ...
    @property
    def rejected(self) -> int:
        ...
    @property
    def rejected_fit(self) -> int:
        ...
    @property
    def rejected_shape(self) -> int:
        ...
    @property
    def rejected_size(self) -> int:
        ...
    @property
    def row_trunks(self) -> int:
        ...
    @property
    def voxels(self) -> int:
        ...
class CloudStatsConfig:
    """
    What the figures of cloud_stats count.
    """
    ground: GroundConfig
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override attributes by name (a nested config takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def band_max_m(self) -> float:
        ...
    @band_max_m.setter
    def band_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def band_min_m(self) -> float:
        ...
    @band_min_m.setter
    def band_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_gate_m(self) -> float:
        ...
    @canopy_gate_m.setter
    def canopy_gate_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_max_m(self) -> float:
        ...
    @canopy_max_m.setter
    def canopy_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def canopy_min_m(self) -> float:
        ...
    @canopy_min_m.setter
    def canopy_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cell_m(self) -> float:
        ...
    @cell_m.setter
    def cell_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_above_m(self) -> float:
        ...
    @ground_above_m.setter
    def ground_above_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_percentile(self) -> float:
        ...
    @ground_percentile.setter
    def ground_percentile(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def margin_m(self) -> float:
        ...
    @margin_m.setter
    def margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_quantile(self) -> float:
        ...
    @robust_quantile.setter
    def robust_quantile(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spread_gate_m(self) -> float:
        ...
    @spread_gate_m.setter
    def spread_gate_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_gate_m(self) -> float:
        ...
    @trunk_gate_m.setter
    def trunk_gate_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CloudStats:
    """
    Figures of a cloud around its trees (see cloud_stats).
    """
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        ...
    @property
    def band_non_trunk_fraction(self) -> float:
        ...
    @property
    def band_points_median(self) -> float:
        ...
    @property
    def band_points_min(self) -> float:
        ...
    @property
    def band_spread_rms_median_m(self) -> float:
        ...
    @property
    def bbox_area_m2(self) -> float:
        ...
    @property
    def bbox_to_block(self) -> float:
        ...
    @property
    def block_area_m2(self) -> float:
        ...
    @property
    def canopy_points_median(self) -> float:
        ...
    @property
    def centroid_offset_median_m(self) -> float:
        ...
    @property
    def centroid_offset_p90_m(self) -> float:
        ...
    @property
    def ground_empty_cell_fraction(self) -> float:
        ...
    @property
    def ground_nn_median_m(self) -> float:
        ...
    @property
    def ground_nn_p90_m(self) -> float:
        ...
    @property
    def ground_points_per_m2(self) -> float:
        ...
    @property
    def points(self) -> int:
        ...
    @property
    def points_per_m2(self) -> float:
        ...
    @property
    def trunks(self) -> int:
        ...
class RowFitConfig:
    """
    Settings of row fitting (defaults from C++).
    """
    def __copy__(self) -> RowFitConfig:
        ...
    def __deepcopy__(self, memo: dict) -> RowFitConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def direction_radius_m(self) -> float:
        """
        neighbourhood that votes on the local row direction [m]
        """
    @direction_radius_m.setter
    def direction_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_gap_m(self) -> float:
        """
        largest along-row gap between two trunks of one row [m]
        """
    @max_gap_m.setter
    def max_gap_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_lateral_m(self) -> float:
        """
        largest distance of a trunk from its row line [m]
        """
    @max_lateral_m.setter
    def max_lateral_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_offset_m(self) -> float:
        """
        a trunk this far off the line of its neighbours along the row is left out of the row [m]
        """
    @max_offset_m.setter
    def max_offset_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_segment_error_m(self) -> float:
        """
        a row splits into a polyline when it bends farther than this [m]
        """
    @max_segment_error_m.setter
    def max_segment_error_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_trunk_distance_m(self) -> float:
        """
        detections closer than this are one trunk [m]
        """
    @min_trunk_distance_m.setter
    def min_trunk_distance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_trunks(self) -> int:
        """
        fewer trunks do not make a row
        """
    @min_trunks.setter
    def min_trunks(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class GraphConfig:
    """
    Settings of the topological graph (defaults from C++).
    """
    def __copy__(self) -> GraphConfig:
        ...
    def __deepcopy__(self, memo: dict) -> GraphConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def connector_max_m(self) -> float:
        """
        parts of the graph whose nearest headland nodes lie within this are joined through the cost map; 0: never [m]
        """
    @connector_max_m.setter
    def connector_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def d_node_m(self) -> float:
        """
        node spacing along a corridor [m]
        """
    @d_node_m.setter
    def d_node_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def driving_region(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 2) polygon Omega for every corridor [m]; empty: each row pair's box
        """
    @driving_region.setter
    def driving_region(self, arg1: typing.Any) -> None:
        ...
    @property
    def l_max_m(self) -> float:
        """
        longest edge after bisection [m]
        """
    @l_max_m.setter
    def l_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_angle_deg(self) -> float:
        """
        rows pair into a corridor below this angle [deg]
        """
    @max_angle_deg.setter
    def max_angle_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_separation_m(self) -> float:
        """
        widest lane that is a corridor [m]
        """
    @max_separation_m.setter
    def max_separation_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_spacing_ratio(self) -> float:
        """
        a pair farther apart than this times the nearer spacing of its rows is a lane between blocks, not a corridor [ratio]
        """
    @max_spacing_ratio.setter
    def max_spacing_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_separation_m(self) -> float:
        """
        narrowest lane that is a corridor [m]
        """
    @min_separation_m.setter
    def min_separation_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def omega_margin_m(self) -> float:
        """
        growth of a row pair's box into Omega [m]
        """
    @omega_margin_m.setter
    def omega_margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def route_headland_penalty(self) -> float:
        """
        penalty metadata of graph.geojson's headland edges; 0: not written
        """
    @route_headland_penalty.setter
    def route_headland_penalty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def route_headland_speed_limit(self) -> float:
        """
        speed_limit metadata of graph.geojson's headland edges; 0: not written
        """
    @route_headland_speed_limit.setter
    def route_headland_speed_limit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def route_spacing_m(self) -> float:
        """
        node spacing of graph.geojson, the Nav2 Route Server graph [m]
        """
    @route_spacing_m.setter
    def route_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tau_row_m(self) -> float:
        """
        lateral-edge threshold; 0 derives it from the spacing [m]
        """
    @tau_row_m.setter
    def tau_row_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TreeRow:
    """
    A tree-row line: a polyline of PCA segments.
    """
    __hash__: typing.ClassVar[None] = None  # type: ignore[assignment]
    def __eq__(self, other: object) -> bool:
        ...
    def __init__(self, line: typing.Any, trunk_ids: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = [], source_id: str = '') -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def direction(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        unit direction from the first to the last point
        """
    @property
    def length_m(self) -> float:
        ...
    @property
    def line(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 2) points along the row [m]
        """
    @line.setter
    def line(self, arg1: typing.Any) -> None:
        ...
    @property
    def source_id(self) -> str:
        """
        the row's id in its source (a tree-line GeoJSON feature's id or label property); empty when the rows were fitted
        """
    @source_id.setter
    def source_id(self, arg0: str) -> None:
        ...
    @property
    def trunk_ids(self) -> list[int]:
        """
        indices into the trunks the row was fitted to
        """
    @trunk_ids.setter
    def trunk_ids(self, arg0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
class Corridor:
    """
    The driving lane between two adjacent tree rows.
    """
    def __repr__(self) -> str:
        ...
    @property
    def centerline(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 2) axis of the corridor [m]
        """
    @property
    def nodes(self) -> list[int]:
        """
        graph nodes in order along the corridor
        """
    @property
    def row_a(self) -> int:
        ...
    @property
    def row_b(self) -> int:
        ...
    @property
    def spacing_m(self) -> float:
        ...
class TopoGraph:
    """
    The graph over corridors and headland connectors.
    """
    __hash__: typing.ClassVar[None] = None  # type: ignore[assignment]
    def __eq__(self, other: object) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def components(self) -> list[list[int]]:
        """
        connected components, each a sorted list of node indices, largest first
        """
    @property
    def corridors(self) -> list[Corridor]:
        ...
    @property
    def edge_connector(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        (E,) True for pieces of connectors between the graph's parts
        """
    @property
    def edge_lateral(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        (E,) True for headland (cross-row) edges
        """
    @property
    def edge_lengths(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (E,) edge lengths [m]
        """
    @property
    def edges(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (E, 2) int64 node indices of the undirected edges
        """
    @property
    def node_corridor(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (N,) corridor of each node, -1 on lateral edges
        """
    @property
    def nodes(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 2) node positions [m]
        """
class PoleConfig:
    """
    Settings for finding poles in an occupancy grid (defaults from C++).
    """
    def __copy__(self) -> PoleConfig:
        ...
    def __deepcopy__(self, memo: dict) -> PoleConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def isolation_m(self) -> float:
        """
        a pole has no other occupied cell this close [m]
        """
    @isolation_m.setter
    def isolation_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_elongation(self) -> float:
        """
        longest over shortest side of a blob's box, at most
        """
    @max_elongation.setter
    def max_elongation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_radius_m(self) -> float:
        """
        larger blobs are walls, not poles [m]
        """
    @max_radius_m.setter
    def max_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_unknown_fraction(self) -> float:
        """
        at most this fraction of the cells around a pole may be unknown
        """
    @max_unknown_fraction.setter
    def max_unknown_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def merge_m(self) -> float:
        """
        occupied cells closer than this form one blob [m]
        """
    @merge_m.setter
    def merge_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_radius_m(self) -> float:
        """
        smaller blobs are noise [m]
        """
    @min_radius_m.setter
    def min_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def occupied_min(self) -> int:
        """
        occupancy value (0..100) from which a cell is occupied
        """
    @occupied_min.setter
    def occupied_min(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class GridConfig:
    """
    Settings of the occupancy grid and the linear cost map
    """
    def __copy__(self) -> GridConfig:
        ...
    def __deepcopy__(self, memo: dict) -> GridConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def crop_margin_m(self) -> float:
        """
        build_map: the grid covers the orchard (its rows' trunks and graph) grown by this; farther points are cropped and counted (0: no crop) [m]
        """
    @crop_margin_m.setter
    def crop_margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def d_max_m(self) -> float:
        """
        cost reaches 0 at this distance [m]
        """
    @d_max_m.setter
    def d_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def line_half_width_m(self) -> float:
        """
        half width of a surveyed tree line drawn as occupied [m]
        """
    @line_half_width_m.setter
    def line_half_width_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def margin_m(self) -> float:
        """
        border around the data's extent [m]
        """
    @margin_m.setter
    def margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_ground_depth_m(self) -> float:
        """
        points deeper below the local ground are noise [m]
        """
    @max_ground_depth_m.setter
    def max_ground_depth_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_hole_m2(self) -> float:
        """
        enclosed unseen patches up to this area are free [m^2]
        """
    @max_hole_m2.setter
    def max_hole_m2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_seen_radius_m(self) -> float:
        """
        largest growth of the seen mask [m]
        """
    @max_seen_radius_m.setter
    def max_seen_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_blob_points(self) -> int:
        """
        occupied blobs with fewer band points in all are cleared as stray returns
        """
    @min_blob_points.setter
    def min_blob_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_obstacle_points(self) -> int:
        """
        band points in a cell that make it occupied
        """
    @min_obstacle_points.setter
    def min_obstacle_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacle_max_m(self) -> float:
        """
        upper edge of the obstacle band above local ground: the robot's height with clearance; canopy above it is no obstacle [m]
        """
    @obstacle_max_m.setter
    def obstacle_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacle_min_m(self) -> float:
        """
        lower edge of the obstacle band above local ground [m]
        """
    @obstacle_min_m.setter
    def obstacle_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resolution_m(self) -> float:
        """
        cell size [m]
        """
    @resolution_m.setter
    def resolution_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seen_closing_m(self) -> float:
        """
        the seen mask is closed by this radius: narrower gaps between seen cells are free [m]
        """
    @seen_closing_m.setter
    def seen_closing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seen_dilation_m(self) -> float:
        """
        least radius by which the seen mask grows over ground-sampling gaps [m]
        """
    @seen_dilation_m.setter
    def seen_dilation_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seen_spacing_factor(self) -> float:
        """
        the seen mask grows by at least this many measured ground spacings
        """
    @seen_spacing_factor.setter
    def seen_spacing_factor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_radius_m(self) -> float:
        """
        disc drawn for a tree given without a radius [m]
        """
    @trunk_radius_m.setter
    def trunk_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MapConfig:
    """
    Every parameter of the offline stage; defaults come from the C++ structs
    """
    @staticmethod
    def from_yaml(text: str, source: str = '<string>') -> MapConfig:
        """
        Parse config YAML text (unknown keys and wrong types raise ValueError)
        """
    def __copy__(self) -> MapConfig:
        ...
    def __deepcopy__(self, memo: dict) -> MapConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    def to_yaml(self) -> str:
        """
        Every parameter as YAML
        """
    @property
    def graph(self) -> GraphConfig:
        """
        the topological graph
        """
    @graph.setter
    def graph(self, arg0: GraphConfig) -> None:
        ...
    @property
    def grid(self) -> GridConfig:
        """
        occupancy and cost
        """
    @grid.setter
    def grid(self, arg0: GridConfig) -> None:
        ...
    @property
    def poles(self) -> PoleConfig:
        """
        poles in a Nav2 occupancy map
        """
    @poles.setter
    def poles(self, arg0: PoleConfig) -> None:
        ...
    @property
    def rows(self) -> RowFitConfig:
        """
        row fitting
        """
    @rows.setter
    def rows(self, arg0: RowFitConfig) -> None:
        ...
    @property
    def trunks(self) -> TrunkDetectorConfig:
        """
        trunk detection (and trunks.ground)
        """
    @trunks.setter
    def trunks(self, arg0: TrunkDetectorConfig) -> None:
        ...
class BuildReport:
    """
    Figures of one map build
    """
    def __repr__(self) -> str:
        ...
    def to_json(self) -> str:
        ...
    @property
    def cloud_extent_m(self) -> list[float]:
        """
        xmin, ymin, xmax, ymax of the input cloud [m]
        """
    @property
    def component_sizes(self) -> list[int]:
        ...
    @property
    def components(self) -> int:
        ...
    @property
    def connector_length_m(self) -> float:
        ...
    @property
    def connector_unknown_m(self) -> float:
        ...
    @property
    def connectors(self) -> int:
        """
        connectors joining the graph's parts through the cost map
        """
    @property
    def corridors(self) -> int:
        ...
    @property
    def cropped_points(self) -> int:
        """
        finite points outside the grid (far structures, stray returns)
        """
    @property
    def dropped_points(self) -> int:
        ...
    @property
    def edges(self) -> int:
        ...
    @property
    def grid_extent_m(self) -> list[float]:
        """
        xmin, ymin, xmax, ymax of the grid [m]
        """
    @property
    def ground_spacing_m(self) -> float:
        """
        measured spacing of the ground points [m]
        """
    @property
    def holes_filled(self) -> int:
        """
        enclosed unseen patches taken as free
        """
    @property
    def input_kind(self) -> str:
        ...
    @property
    def input_points(self) -> int:
        ...
    @property
    def nodes(self) -> int:
        ...
    @property
    def rows(self) -> int:
        ...
    @property
    def seen_radius_m(self) -> float:
        """
        growth of the seen mask at that spacing [m]
        """
    @property
    def side_lanes(self) -> int:
        """
        lanes along the outer side of each block's outer rows (add_side_lanes)
        """
    @property
    def stage_ms(self) -> dict:
        """
        wall time per stage [ms], in stage order
        """
    @property
    def total_ms(self) -> float:
        ...
    @property
    def trunk_clusters(self) -> int:
        ...
    @property
    def trunk_rejected(self) -> int:
        ...
    @property
    def trunk_rejections(self) -> list[tuple[str, int]]:
        """
        (filter, clusters rejected) per trunk filter
        """
    @property
    def trunks(self) -> int:
        ...
    @property
    def unknown_inside(self) -> float:
        """
        share of unknown cells inside the orchard (the hull of its rows' trunks and the graph)
        """
    @property
    def warnings(self) -> list[str]:
        """
        quality warnings, one line each
        """
class OrchardMap:
    """
    Occupancy, cost, trunks, rows, graph and the parameters used
    """
    @staticmethod
    def load(dir: os.PathLike | str | bytes) -> OrchardMap:
        """
        Read a map directory written by save
        """
    def __repr__(self) -> str:
        ...
    def save(self, dir: os.PathLike | str | bytes, progress: typing.Any = None) -> None:
        """
        Write the map directory (temporary sibling, renamed into place); progress(file, fraction, size) after each file
        """
    @property
    def config(self) -> MapConfig:
        ...
    @property
    def cost(self) -> CostMap:
        ...
    @property
    def geo_origin(self) -> tuple[float, float] | None:
        """
        (lon, lat) [deg] WGS84 of the map frame's (0, 0), x east and y north, or None; saved in agronav.yaml, and with it save writes graph_wgs84.geojson and rows_wgs84.geojson
        """
    @geo_origin.setter
    def geo_origin(self, arg1: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex] | None) -> None:
        ...
    @property
    def graph(self) -> TopoGraph:
        ...
    @property
    def occupancy(self) -> OccupancyGrid:
        ...
    @property
    def report(self) -> BuildReport:
        ...
    @property
    def rows(self) -> list[TreeRow]:
        ...
    @property
    def trunks(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 4) float64 array: x, y, radius [m] and supporting points of each trunk
        """
class TopologicalMap:
    """
    A STRANDS .tmap: named nodes with a pose, directed edges
    """
    def __repr__(self) -> str:
        ...
    @property
    def actions(self) -> list[str]:
        """
        each edge's action (e.g. move_base)
        """
    @property
    def edge_ids(self) -> list[str]:
        """
        edge ids, in the order of edges
        """
    @property
    def edges(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (E, 2) int64 directed edges as node indices (from, to)
        """
    @property
    def name(self) -> str:
        """
        the map's pointset (and map, map_2d) name
        """
    @name.setter
    def name(self, arg0: str) -> None:
        ...
    @property
    def node_names(self) -> list[str]:
        """
        node names, in file order
        """
    @property
    def positions(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 2) float64 node positions x, y [m] in the map frame
        """
    @property
    def yaws(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) float64 node headings [rad]
        """
class PlanStatus:
    """
    Outcome of a query (Nav2 ComputePathToPose style)
    
    Members:
    
      OK
    
      START_OUTSIDE_MAP
    
      GOAL_OUTSIDE_MAP
    
      START_OCCUPIED
    
      GOAL_OCCUPIED
    
      INVALID_VIA
    
      NO_VALID_PATH
    
      LIMIT_EXCEEDED
    """
    GOAL_OCCUPIED: typing.ClassVar[PlanStatus]
    GOAL_OUTSIDE_MAP: typing.ClassVar[PlanStatus]
    INVALID_VIA: typing.ClassVar[PlanStatus]
    LIMIT_EXCEEDED: typing.ClassVar[PlanStatus]
    NO_VALID_PATH: typing.ClassVar[PlanStatus]
    OK: typing.ClassVar[PlanStatus]
    START_OCCUPIED: typing.ClassVar[PlanStatus]
    START_OUTSIDE_MAP: typing.ClassVar[PlanStatus]
    __members__: typing.ClassVar[dict[str, PlanStatus]]
    @typing.overload
    def __eq__(self, other: PlanStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PlanStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SmoothingConfig:
    """
    B-spline smoothing, resampling and the safety check
    """
    def __copy__(self) -> SmoothingConfig:
        ...
    def __deepcopy__(self, memo: dict) -> SmoothingConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def control_spacing_m(self) -> float:
        """
        B-spline control-point spacing along the route [m]
        """
    @control_spacing_m.setter
    def control_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cost_margin(self) -> int:
        """
        smoothed cost may exceed the route's by this [cost levels]
        """
    @cost_margin.setter
    def cost_margin(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_repair_iterations(self) -> int:
        """
        halvings of the control spacing where unsafe, in [0, 10]
        """
    @max_repair_iterations.setter
    def max_repair_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def resample_step_m(self) -> float:
        """
        spacing of the output poses [m]
        """
    @resample_step_m.setter
    def resample_step_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def simplify_tolerance_m(self) -> float:
        """
        Douglas-Peucker tolerance before placing controls [m]
        """
    @simplify_tolerance_m.setter
    def simplify_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ThetaStarConfig:
    """
    Theta*'s cost weights (nav2_theta_star_planner)
    """
    def __copy__(self) -> ThetaStarConfig:
        ...
    def __deepcopy__(self, memo: dict) -> ThetaStarConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def w_euc_cost(self) -> float:
        """
        weight of the Euclidean step length [per cell]
        """
    @w_euc_cost.setter
    def w_euc_cost(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def w_traversal_cost(self) -> float:
        """
        weight of (cost / 252)^2 per step
        """
    @w_traversal_cost.setter
    def w_traversal_cost(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PlannerConfig:
    """
    Settings of the online stage (defaults in C++)
    """
    def __copy__(self) -> PlannerConfig:
        ...
    def __deepcopy__(self, memo: dict) -> PlannerConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def entry_window_margin_m(self) -> float:
        """
        margin of the local Theta* window for entry/exit [m]
        """
    @entry_window_margin_m.setter
    def entry_window_margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fallback_allow_unknown(self) -> bool:
        """
        grid legs the graph cannot serve (and the baselines) may cross unknown cells when known ones give no path
        """
    @fallback_allow_unknown.setter
    def fallback_allow_unknown(self, arg0: bool) -> None:
        ...
    @property
    def fallback_window_margin_m(self) -> float:
        """
        margin of the first window of a grid leg [m]
        """
    @fallback_window_margin_m.setter
    def fallback_window_margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def footprint(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
        """
        the robot's outline in its own frame as Nav2's footprint, [[x, y], ...]; its inscribed radius takes robot_radius_m's place [m]
        """
    @footprint.setter
    def footprint(self, arg0: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]]) -> None:
        ...
    @property
    def goal_tolerance_m(self) -> float:
        """
        a start, goal or via point on an obstacle cell moves to the nearest free cell within this; 0 refuses it [m]
        """
    @goal_tolerance_m.setter
    def goal_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def heading_lead_m(self) -> float:
        """
        the route leaves the start and reaches the goal straight along their yaw over this length; >= 1.5 x smoothing.control_spacing_m keeps the first and last 0.9 m straight [m]
        """
    @heading_lead_m.setter
    def heading_lead_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_grid_expansions(self) -> int:
        """
        cells the grid legs of one query may expand in all (entry, exit, fallback legs); beyond: LIMIT_EXCEEDED
        """
    @max_grid_expansions.setter
    def max_grid_expansions(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_poses(self) -> int:
        """
        a path that would hold more poses is refused (LIMIT_EXCEEDED)
        """
    @max_poses.setter
    def max_poses(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_snap_distance_m(self) -> float:
        """
        farther from every usable edge, a point is off-graph [m]
        """
    @max_snap_distance_m.setter
    def max_snap_distance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_via_points(self) -> int:
        """
        a query with more via points is refused (LIMIT_EXCEEDED)
        """
    @max_via_points.setter
    def max_via_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_turning_radius_m(self) -> float:
        """
        tightest turn the robot drives; 0: turns in place [m]
        """
    @min_turning_radius_m.setter
    def min_turning_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacles(self) -> ObstacleModel:
        """
        which cost-map cells are obstacles
        """
    @obstacles.setter
    def obstacles(self, arg0: ObstacleModel) -> None:
        ...
    @property
    def robot_radius_m(self) -> float:
        """
        cells nearer than this to a lethal cell are inscribed (253) [m]
        """
    @robot_radius_m.setter
    def robot_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rows_are_walls(self) -> bool:
        """
        no leg passes between two trees of a row (row lines are walls)
        """
    @rows_are_walls.setter
    def rows_are_walls(self, arg0: bool) -> None:
        ...
    @property
    def smoothing(self) -> SmoothingConfig:
        """
        B-spline smoothing and pose spacing
        """
    @smoothing.setter
    def smoothing(self, arg0: SmoothingConfig) -> None:
        ...
    @property
    def theta_star(self) -> ThetaStarConfig:
        """
        Theta* of the entry, exit and fallback legs
        """
    @theta_star.setter
    def theta_star(self, arg0: ThetaStarConfig) -> None:
        ...
class StageTimes:
    """
    Wall time of each stage of one query [ms]
    """
    @property
    def entry_exit_ms(self) -> float:
        ...
    @property
    def graph_search_ms(self) -> float:
        ...
    @property
    def grid_search_ms(self) -> float:
        ...
    @property
    def smoothing_ms(self) -> float:
        ...
    @property
    def snap_ms(self) -> float:
        ...
    @property
    def total_ms(self) -> float:
        ...
class PlanResult:
    @property
    def cusps(self) -> int:
        ...
    @property
    def fallback_legs(self) -> list[int]:
        ...
    @property
    def length_m(self) -> float:
        ...
    @property
    def local_fallbacks(self) -> int:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def ok(self) -> bool:
        ...
    @property
    def poses(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (M, 3) x [m], y [m], yaw [rad] every resample_step_m
        """
    @property
    def repair_iterations(self) -> int:
        ...
    @property
    def route(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 2) joined waypoints before smoothing [m]
        """
    @property
    def status(self) -> PlanStatus:
        ...
    @property
    def times(self) -> StageTimes:
        ...
    @property
    def unknown_legs(self) -> list[int]:
        ...
    @property
    def warnings(self) -> list[str]:
        ...
class SegmentKind:
    """
    What a pose of a coverage route is part of
    
    Members:
    
      ROW
    
      TURN
    
      TRANSIT
    """
    ROW: typing.ClassVar[SegmentKind]
    TRANSIT: typing.ClassVar[SegmentKind]
    TURN: typing.ClassVar[SegmentKind]
    __members__: typing.ClassVar[dict[str, SegmentKind]]
    @typing.overload
    def __eq__(self, other: SegmentKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SegmentKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CoverageMetrics:
    """
    The figures of a coverage route
    """
    @property
    def min_turn_radius_m(self) -> float:
        ...
    @property
    def order_cost_m(self) -> float:
        """
        the order's estimated headland travel, what order='shortest' minimises [m]
        """
    @property
    def row_length_m(self) -> float:
        ...
    @property
    def row_share(self) -> float:
        ...
    @property
    def transit_length_m(self) -> float:
        ...
    @property
    def transits(self) -> int:
        ...
    @property
    def turn_length_m(self) -> float:
        ...
    @property
    def turns(self) -> int:
        ...
class CoverageResult(PlanResult):
    """
    A coverage route: a PlanResult with the corridor and segment kind of every pose
    """
    @property
    def directions(self) -> list[int]:
        """
        +1: along the corridor's node order, -1 against it
        """
    @property
    def metrics(self) -> CoverageMetrics:
        ...
    @property
    def order(self) -> list[int]:
        """
        the corridors in the order driven
        """
    @property
    def pose_corridor(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (M,) int: the corridor each pose drives, -1 in turns and transits
        """
    @property
    def pose_kind(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        (M,) uint8: each pose's SegmentKind (0 row, 1 turn, 2 transit)
        """
class Planner:
    """
    The row-centered planner over an OrchardMap
    """
    def __init__(self, map: OrchardMap, config: typing.Any = None) -> None:
        ...
    def cover(self, start: typing.Any, corridors: typing.Any = None, order: str = 'snake', goal: typing.Any = None, blocks: typing.Any = None, region: typing.Any = None, min_turning_radius_m: typing.Any = None, allow_reverse: bool = False, exact_max_corridors: typing.SupportsInt | typing.SupportsIndex = 10) -> CoverageResult:
        """
        a coverage route from start (x, y, yaw): every selected corridor (all by default; or by id, by block, or those whose midpoint lies in a (K, 2) region) driven once end to end in order 'snake', 'skip:N', 'shortest' or 'given' (the corridors' order), joined by headland turns of min_turning_radius_m (default: the config's; Dubins, or Reeds-Shepp with allow_reverse), then to the goal when given
        """
    def plan(self, start: typing.Any, goal: typing.Any, via: typing.Any = None) -> PlanResult:
        ...
    def plan_through(self, start: typing.Any, goal: typing.Any, via: list) -> PlanResult:
        """
        through via poses (x, y, yaw): each yaw fixes the direction of travel there
        """
    def planning_cost(self) -> CostMap:
        """
        the cost map the planner plans on (a copy): the map's, with the robot's inscribed radius (253) and, with rows_are_walls, the tree-row lines (254) drawn in
        """
    @property
    def blocked_edges(self) -> int:
        ...
    @property
    def config(self) -> PlannerConfig:
        ...
    @property
    def notes(self) -> list[str]:
        ...
    @property
    def usable_edges(self) -> int:
        ...
class PathMetricsConfig:
    """
    Settings of the path metrics
    """
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override attributes by name (a nested config takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def coverage_step_m(self) -> float:
        """
        sampling of a centerline for the coverage test [m]
        """
    @coverage_step_m.setter
    def coverage_step_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_coverage(self) -> float:
        """
        fraction of a centerline the path must follow within half the spacing
        """
    @min_coverage.setter
    def min_coverage(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def points_per_corridor(self) -> int:
        """
        reference points per traversed corridor, first to last tree
        """
    @points_per_corridor.setter
    def points_per_corridor(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class Summary:
    """
    mean, population std (ddof=0), min, max and count
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def count(self) -> int:
        ...
    @property
    def max(self) -> float:
        ...
    @property
    def mean(self) -> float:
        ...
    @property
    def min(self) -> float:
        ...
    @property
    def std(self) -> float:
        ...
class PathMetrics:
    """
    Metrics of one path against ground truth
    """
    def __repr__(self) -> str:
        ...
    @property
    def clearance(self) -> Summary:
        ...
    @property
    def clearances_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K,) trunk clearance per reference point [m]
        """
    @property
    def corridors(self) -> list[int]:
        ...
    @property
    def error(self) -> Summary:
        ...
    @property
    def errors_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K,) row-center error per reference point [m]
        """
    @property
    def length_m(self) -> float:
        ...
    @property
    def min_trunk_distance_m(self) -> float:
        ...
    @property
    def min_trunk_surface_m(self) -> float:
        ...
    @property
    def reference_points(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K, 2) reference points on the traversed centerlines [m]
        """
    @property
    def row_crossings(self) -> int:
        ...
class RansacConfig:
    """
    Settings of the RANSAC midline baseline
    """
    def __copy__(self) -> RansacConfig:
        ...
    def __deepcopy__(self, memo: dict) -> RansacConfig:
        ...
    def __init__(self, **kwargs: typing.Any) -> None:
        """
        Defaults from C++; keyword arguments override fields by name (a nested section takes its config object or a dict).
        """
    def __repr__(self) -> str:
        ...
    @property
    def coast_m(self) -> float:
        """
        driven on through a gap before the row counts as ended [m]
        """
    @coast_m.setter
    def coast_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def guide_lookahead_m(self) -> float:
        """
        heading taken from the grid route this far ahead [m]
        """
    @guide_lookahead_m.setter
    def guide_lookahead_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inlier_threshold_m(self) -> float:
        """
        a trunk this near supports a line [m]
        """
    @inlier_threshold_m.setter
    def inlier_threshold_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def iterations(self) -> int:
        """
        RANSAC hypotheses per side
        """
    @iterations.setter
    def iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_angle_rad(self) -> float:
        """
        a line more off the heading is rejected [rad]
        """
    @max_angle_rad.setter
    def max_angle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_steps(self) -> int:
        """
        bound on follower iterations per leg
        """
    @max_steps.setter
    def max_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_inliers(self) -> int:
        """
        a side with fewer supporting trunks gives no line
        """
    @min_inliers.setter
    def min_inliers(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        RANSAC sampling seed: the same seed, the same path
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def step_m(self) -> float:
        """
        advance along the midline per iteration [m]
        """
    @step_m.setter
    def step_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def window_ahead_m(self) -> float:
        """
        the window reaches this far ahead [m]
        """
    @window_ahead_m.setter
    def window_ahead_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def window_behind_m(self) -> float:
        """
        and this far behind the robot [m]
        """
    @window_behind_m.setter
    def window_behind_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def window_lateral_m(self) -> float:
        """
        trunks farther sideways are ignored [m]
        """
    @window_lateral_m.setter
    def window_lateral_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RowLineFit:
    @property
    def direction(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def inliers(self) -> int:
        ...
    @property
    def ok(self) -> bool:
        ...
    @property
    def point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
class MidlineEstimate:
    def __repr__(self) -> str:
        ...
    @property
    def direction(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def half_width_m(self) -> float:
        ...
    @property
    def left(self) -> RowLineFit:
        ...
    @property
    def ok(self) -> bool:
        ...
    @property
    def point(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def right(self) -> RowLineFit:
        ...
def astar(cost: CostMap, start: typing.Any, goal: typing.Any, allow_unknown: bool = False, lethal_from: typing.SupportsInt | typing.SupportsIndex = 253) -> typing.Any:
    """
    8-connected grid A* (NavFn cost model) between cells (col, row): (N, 2) int cells or None
    """
def build_costmap(occupancy: OccupancyGrid, d_max_m: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> CostMap:
    ...
def build_graph(rows: collections.abc.Sequence[TreeRow], config: GraphConfig = ...) -> TopoGraph:
    ...
def build_map(cloud: typing.Annotated[numpy.typing.NDArray[numpy.float32], "[m, 3]", "flags.c_contiguous"], config: MapConfig = ..., progress: typing.Any = None) -> OrchardMap:
    ...
def build_map_from_occupancy(occupancy: OccupancyGrid, config: MapConfig = ..., progress: typing.Any = None) -> OrchardMap:
    ...
def build_map_from_rows(rows: collections.abc.Sequence[TreeRow], config: MapConfig = ..., progress: typing.Any = None) -> OrchardMap:
    ...
def build_map_from_tmap(tmap: TopologicalMap, config: MapConfig = ..., occupancy: OccupancyGrid | None = None) -> OrchardMap:
    ...
def build_map_from_trees(trees: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"], config: MapConfig = ..., progress: typing.Any = None) -> OrchardMap:
    ...
def build_occupancy(cloud: typing.Annotated[numpy.typing.NDArray[numpy.float32], "[m, 3]", "flags.c_contiguous"], ground: GroundModel, config: GridConfig = ...) -> OccupancyGrid:
    ...
def clearance_profile(path: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], trunks: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"]) -> numpy.typing.NDArray[numpy.float64]:
    ...
def cloud_stats(cloud: typing.Annotated[numpy.typing.ArrayLike, numpy.float32], trunks: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]], config: CloudStatsConfig = ...) -> CloudStats:
    """
    CloudStats of an (N, 3) cloud around the trunk centres [(x, y), ...] [m]
    """
def corridor_blocks(graph: TopoGraph) -> list[list[int]]:
    """
    the corridors as blocks: runs side by side (each shares a row with the next), in order across the rows
    """
def corridor_coverage(path: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], centerline: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], radius_m: typing.SupportsFloat | typing.SupportsIndex, step_m: typing.SupportsFloat | typing.SupportsIndex = 0.25) -> float:
    ...
def cost_colors(cost: CostMap) -> numpy.typing.NDArray[numpy.uint8]:
    """
    The cells of a cost map in render_map's colours: (H, W, 3) uint8 RGB, top row first (one pixel per cell)
    """
def count_crossings(path: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], lines: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]]) -> int:
    ...
def detect_trunks(cloud: typing.Annotated[numpy.typing.ArrayLike, numpy.float32], config: TrunkDetectorConfig = ..., ground: GroundModel | None = None) -> tuple[numpy.typing.NDArray[numpy.float64], TrunkStats]:
    """
    (trunks (M, 4) float64: x, y, radius [m], supporting points; TrunkStats); with a GroundModel, that ground instead of a new estimate
    """
def dump_map_config(config: MapConfig = ...) -> str:
    ...
def dump_planner_config(config: PlannerConfig = ...) -> str:
    ...
def estimate_ground(cloud: typing.Annotated[numpy.typing.ArrayLike, numpy.float32], config: GroundConfig = ...) -> GroundModel:
    ...
def estimate_midline(trunks: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], pose: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], config: RansacConfig = ..., seed: typing.SupportsInt | typing.SupportsIndex = 42) -> MidlineEstimate:
    ...
def evaluate_path_arrays(path: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], centerlines: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]], trunks: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], trunk_radii: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], rows: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]], config: PathMetricsConfig = ..., corridor_ids: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> PathMetrics:
    ...
def extract_poles(grid: OccupancyGrid, config: PoleConfig = ...) -> numpy.typing.NDArray[numpy.float64]:
    ...
def fit_rows(trunks: typing.Any, config: RowFitConfig = ...) -> list[TreeRow]:
    ...
def geo_proj_string(origin_lon_deg: typing.SupportsFloat | typing.SupportsIndex, origin_lat_deg: typing.SupportsFloat | typing.SupportsIndex) -> str:
    ...
def graph_to_tmap(graph: TopoGraph, name: str, action: str = 'move_base') -> TopologicalMap:
    ...
def inscribed_radius_m(config: PlannerConfig) -> float:
    """
    the radius the planner inflates by: the footprint's inscribed radius, else robot_radius_m [m]
    """
def inspect_cloud(path: str) -> CloudInfo:
    ...
def linear_cost(d_m: typing.SupportsFloat | typing.SupportsIndex, d_max_m: typing.SupportsFloat | typing.SupportsIndex) -> int:
    ...
def lio_sam_apple_reference() -> CloudStats:
    """
    The figures of a real LIO-SAM apple-orchard map (CloudStats; 0 where not given).
    """
def load_map(dir: str) -> OrchardMap:
    ...
def load_map_config(path: str) -> MapConfig:
    ...
def load_planner_config(path: str) -> PlannerConfig:
    ...
def local_to_lonlat(x_m: typing.SupportsFloat | typing.SupportsIndex, y_m: typing.SupportsFloat | typing.SupportsIndex, origin_lon_deg: typing.SupportsFloat | typing.SupportsIndex, origin_lat_deg: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    ...
def lonlat_to_local(lon_deg: typing.SupportsFloat | typing.SupportsIndex, lat_deg: typing.SupportsFloat | typing.SupportsIndex, origin_lon_deg: typing.SupportsFloat | typing.SupportsIndex, origin_lat_deg: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    ...
def orchard_ground_height(spec: OrchardSpec, x_m: typing.SupportsFloat | typing.SupportsIndex, y_m: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    The true terrain height of a synthetic orchard [m].
    """
def orchard_preset(name: str) -> OrchardSpec:
    """
    A named OrchardSpec (see orchard_preset_names()).
    """
def orchard_preset_names() -> list[str]:
    ...
def parse_coverage_order(text: str) -> tuple[str, int]:
    """
    ('snake'|'skip'|'shortest'|'given', skip) from 'snake', 'skip:N', ...
    """
def parse_map_config(text: str, source: str = '<string>') -> MapConfig:
    ...
def parse_planner_config(text: str, source: str = '<string>') -> PlannerConfig:
    ...
def plan_with(planner: Planner, method: str, start: typing.Any, goal: typing.Any, via: typing.Any = None) -> PlanResult:
    """
    A path by 'agronav', 'astar', 'thetastar' or 'ransac' on the planner's map and settings
    """
def polyline_length(path: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"]) -> float:
    ...
def ransac_midline_plan(map: OrchardMap, start: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], goal: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], via: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], config: RansacConfig = ..., obstacles: ObstacleModel = ..., resample_step_m: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> PlanResult:
    ...
def read_cloud(path: str) -> tuple[numpy.typing.NDArray[numpy.float32], int]:
    ...
def read_cost_image(path: str, geometry: GridGeometry) -> CostMap:
    ...
def read_nav2_map(path: str) -> tuple[OccupancyGrid, MapMetadata]:
    ...
def read_route_graph_geojson(path: str) -> TopoGraph:
    ...
def read_rows_geojson(path: str) -> list[TreeRow]:
    ...
def read_tmap(path: str) -> TopologicalMap:
    ...
def read_tree_csv(path: str) -> numpy.typing.NDArray[numpy.float64]:
    ...
def read_tree_lines_geojson(path: str, origin_lonlat: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex] | None = None, coordinates: str = 'auto', required_property: str = '', label_property: str = '') -> tuple[list[TreeRow], list[str], typing.Any]:
    ...
def reference_points(centerline: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], count: typing.SupportsInt | typing.SupportsIndex = 11) -> numpy.typing.NDArray[numpy.float64]:
    ...
def render_map(map: OrchardMap, path: typing.Any = None, start: typing.Any = None, goal: typing.Any = None, via: typing.Any = None, max_side_px: typing.SupportsInt | typing.SupportsIndex = 2400, path_kind: typing.Any = None, title: str = '', legend: bool = True, scale_bar: bool = True, grid: bool = True) -> tuple[numpy.typing.NDArray[numpy.uint8], dict]:
    """
    The map (and a path) as an (H, W, 3) uint8 RGB image, top row first, and its layout (map_left_px, map_top_px, px_per_m, scale_bar_m); path_kind (one code per pose: 0 row, 1 turn, 2 transit) colours a coverage route
    """
def render_palette() -> dict:
    """
    render_map's colours by name, as (r, g, b) 0-255
    """
def round_step_m(span_m: typing.SupportsFloat | typing.SupportsIndex, parts: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    The round length (1, 2 or 5 x 10^k) at most span_m / parts: render_map's scale bar and grid step [m]
    """
def route_server_graph(graph: TopoGraph, spacing_m: typing.SupportsFloat | typing.SupportsIndex = 2.5) -> TopoGraph:
    ...
def row_extent(line: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], trees: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"]) -> numpy.typing.NDArray[numpy.float64]:
    """
    (M, 2) part of a row line between its first and last standing tree
    """
def save_map(map: OrchardMap, dir: str, progress: typing.Any = None) -> None:
    ...
def simulate_orchard(spec: OrchardSpec) -> tuple[numpy.typing.NDArray[numpy.float32], OrchardTruth]:
    """
    (cloud (N, 3) float32 [m], OrchardTruth)
    """
def summarize(values: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> Summary:
    ...
def theta_star(cost: CostMap, start: typing.Any, goal: typing.Any, w_euc_cost: typing.SupportsFloat | typing.SupportsIndex = 1.0, w_traversal_cost: typing.SupportsFloat | typing.SupportsIndex = 2.0, allow_unknown: bool = False, lethal_from: typing.SupportsInt | typing.SupportsIndex = 253) -> typing.Any:
    """
    Theta* (Nav2 semantics) between cells (col, row): (N, 2) int any-angle vertices or None
    """
def tmap_to_graph(tmap: TopologicalMap) -> TopoGraph:
    ...
def traversed_corridors_of(path: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], centerlines: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]], spacings_m: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], config: PathMetricsConfig = ...) -> list[int]:
    ...
def version() -> str:
    """
    The C++ library version.
    """
def write_cloud_pcd(path: str, points: typing.Annotated[numpy.typing.NDArray[numpy.float32], "[m, 3]", "flags.c_contiguous"], ascii: bool = False) -> None:
    ...
def write_cost_image(path: str, costmap: CostMap) -> None:
    ...
def write_nav2_map(yaml_path: str, grid: OccupancyGrid, mode: str = 'auto', image_extension: str = '.pgm', occupied_thresh: typing.SupportsFloat | typing.SupportsIndex = 0.65, free_thresh: typing.SupportsFloat | typing.SupportsIndex = 0.196) -> None:
    ...
def write_png(image: typing.Annotated[numpy.typing.ArrayLike, numpy.uint8], path: str) -> None:
    """
    Writes an (H, W, 3) uint8 RGB image as a PNG
    """
def write_route_graph_geojson(path: str, graph: TopoGraph, headland_speed_limit: typing.SupportsFloat | typing.SupportsIndex = 0.0, headland_penalty: typing.SupportsFloat | typing.SupportsIndex = 0.0, origin_lonlat: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex] | None = None, wgs84: bool = False) -> None:
    ...
def write_rows_geojson(path: str, rows: collections.abc.Sequence[TreeRow], origin_lonlat: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex] | None = None, wgs84: bool = False) -> None:
    ...
def write_tmap(path: str, tmap: TopologicalMap) -> None:
    ...
