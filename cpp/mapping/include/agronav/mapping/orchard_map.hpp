// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "agronav/core/fields.hpp"
#include "agronav/mapping/costmap.hpp"
#include "agronav/mapping/graph.hpp"
#include "agronav/core/grid.hpp"
#include "agronav/mapping/inputs.hpp"
#include "agronav/mapping/rows.hpp"
#include "agronav/mapping/tmap.hpp"
#include "agronav/mapping/trunks.hpp"

namespace agronav {

/// Every parameter of the offline stage. The YAML of load_map_config / dump_map_config has one
/// section per member: trunks (ground apart, as its own section `ground`), rows, grid, graph,
/// poles.
struct MapConfig {
  TrunkDetectorConfig trunks;  ///< trunk detection, and `trunks.ground` the ground estimate
  RowFitConfig rows;           ///< row fitting
  GridConfig grid;             ///< occupancy and cost
  GraphConfig graph;           ///< the topological graph
  PoleConfig poles;            ///< trunks and poles found in a Nav2 occupancy map
};

template <>
struct ConfigFields<MapConfig> {
  using C = MapConfig;
  static constexpr const char* name = "MapConfig";
  static constexpr auto fields = std::make_tuple(
      field("trunks", &C::trunks, "trunk detection (and trunks.ground)"),
      field("rows", &C::rows, "row fitting"), field("grid", &C::grid, "occupancy and cost"),
      field("graph", &C::graph, "the topological graph"),
      field("poles", &C::poles, "poles in a Nav2 occupancy map"));
};

/// Calls f(name, section) for each section of MapConfig's YAML, in dump order: the config of
/// each MapConfig member under the member's name, with a config nested in it (trunks.ground)
/// as a section of its own just before it. `section` is a config with a field table; only its
/// fields that are not configs belong to the section.
template <typename Config, typename F>
void for_each_map_section(const char* name, Config& config, F&& f) {
  using C = std::remove_const_t<Config>;
  for_each_field<C>([&](const auto& fd) {
    if constexpr (has_fields_v<field_type<decltype(fd)>>) {
      for_each_map_section(fd.name, config.*(fd.member), f);
    }
  });
  if constexpr (!std::is_same_v<C, MapConfig>) f(name, config);
}

/// The same over a whole MapConfig (const or not).
template <typename Config, typename F>
void for_each_map_section(Config& config, F&& f) {
  static_assert(std::is_same_v<std::remove_const_t<Config>, MapConfig>);
  for_each_map_section("", config, f);
}

/// Figures of one map build.
struct BuildReport {
  std::string input_kind = "cloud";  ///< "cloud", "trees", "lines", "nav2" or "tmap"
  std::size_t input_points = 0;      ///< points (cloud), trees (trees), lines (lines), cells
                                     ///< (nav2) or nodes (tmap) given
  std::size_t dropped_points = 0;    ///< NaN / infinite points dropped
  std::size_t trunks = 0;            ///< trunks in the map
  std::size_t trunk_clusters = 0;    ///< clusters in the trunk band before filtering (cloud)
  std::size_t trunk_rejected = 0;    ///< of those, rejected by the trunk filters (cloud)
  std::size_t rows = 0;              ///< tree rows
  std::size_t corridors = 0;         ///< corridors of the graph
  std::size_t nodes = 0;             ///< graph nodes
  std::size_t edges = 0;             ///< graph edges (undirected)
  std::size_t components = 0;        ///< connected components of the graph (1 = connected)
  std::vector<std::size_t> component_sizes;              ///< nodes per component, largest first
  std::size_t side_lanes = 0;         ///< lanes along the outer rows of blocks (add_side_lanes)
  std::size_t connectors = 0;         ///< connectors joining the graph's parts (connect_components)
  double connector_length_m = 0.0;    ///< their total length [m]
  double connector_unknown_m = 0.0;   ///< of which over cells the survey did not see [m]
  std::vector<std::pair<std::string, std::size_t>> trunk_rejections;  ///< clusters rejected per
                                                                      ///< trunk filter (cloud)
  std::size_t cropped_points = 0;       ///< finite points outside the grid: far structures and
                                        ///< stray returns beyond grid.crop_margin_m (cloud)
  std::vector<double> cloud_extent_m;   ///< xmin, ymin, xmax, ymax of the input (cloud) [m]
  std::vector<double> grid_extent_m;    ///< xmin, ymin, xmax, ymax of the grid [m]
  double ground_spacing_m = 0.0;        ///< measured spacing of the ground points (cloud) [m]
  double seen_radius_m = 0.0;           ///< the seen mask's growth at that spacing (cloud) [m]
  std::size_t holes_filled = 0;         ///< enclosed unseen patches taken as free (cloud)
  double unknown_inside = 0.0;          ///< share of unknown cells inside the orchard: the convex
                                        ///< hull of the rows' trunks and the graph's nodes [0, 1]
  std::vector<std::string> warnings;    ///< what a field user should check (map_warnings)
  std::vector<std::pair<std::string, double>> stage_ms;  ///< wall time per stage [ms]
  double total_ms = 0.0;                                 ///< wall time of the whole build [ms]
};

/// The offline product: occupancy, cost, trunks, rows, graph and the parameters used.
struct OrchardMap {
  MapConfig config;
  OccupancyGrid occupancy;
  CostMap cost;
  std::vector<Trunk> trunks;
  std::vector<TreeRow> rows;
  TopoGraph graph;
  BuildReport report;
  std::optional<GeoOrigin> geo_origin;  ///< WGS84 position of the map frame's (0, 0), x east and
                                        ///< y north (lonlat_to_local), when known
};

/// One finished step of a long job (a stage of a build, a file of save_map).
struct ProgressStep {
  std::string stage;     ///< build: "filter", "ground", "trunks", "rows", "graph", "occupancy",
                         ///< "cost", "connectors" (those of the input kind); save_map: the file
  int index = 0;         ///< 1-based number of the step
  int total = 0;         ///< steps of the job
  std::string message;   ///< what the step found or wrote, e.g. "8 rows"
  double seconds = 0.0;  ///< the step's wall time [s]

  /// index / total, in (0, 1].
  double fraction() const { return total > 0 ? static_cast<double>(index) / total : 1.0; }
};

/// Called by the library as each step ends, on the calling thread. An exception it throws ends
/// the job and propagates unchanged (save_map leaves no directory behind).
using ProgressCallback = std::function<void(const ProgressStep& step)>;

/// The whole offline stage from a cloud: non-finite points are dropped (and counted), the ground
/// is estimated once and shared by trunk detection and occupancy; then trunks, rows, graph,
/// occupancy and cost (stages "filter", "ground", "trunks", "rows", "graph", "occupancy",
/// "cost", "connectors"). Throws std::invalid_argument for an empty cloud, and with a message
/// that starts with the failing stage ("row fitting: no tree rows found ...", "graph: no
/// corridor ...") when a stage finds nothing to build on. A graph with several components is reported, not an error.
/// `progress`, when given, is called as each stage ends, with what it found.
OrchardMap build_map(const PointCloud& cloud, const MapConfig& config = {},
                     const ProgressCallback& progress = {});

/// The same from tree positions (a CSV survey): rows, graph, and an occupancy rasterised from the
/// trunk discs over the trees' extent (free elsewhere; no cloud exists to say otherwise).
OrchardMap build_map_from_trees(const std::vector<Trunk>& trees, const MapConfig& config = {},
                                const ProgressCallback& progress = {});

/// The same from surveyed tree lines: the graph, and an occupancy rasterised from the lines
/// (a band of grid.line_half_width_m) and the rows' trunks when given; free elsewhere.
OrchardMap build_map_from_rows(const std::vector<TreeRow>& rows, const MapConfig& config = {},
                               const ProgressCallback& progress = {});

/// The same from an existing Nav2 occupancy map: trunks and poles by extract_poles, rows, graph;
/// the occupancy is the given grid, the cost computed from it.
OrchardMap build_map_from_occupancy(const OccupancyGrid& occupancy, const MapConfig& config = {},
                                    const ProgressCallback& progress = {});

/// The same from a STRANDS topological map (read_tmap): its graph (tmap_to_graph: no corridors,
/// every edge a headland one), on the given Nav2 occupancy map (the one the .tmap was drawn on,
/// e.g. the polytunnel maps' YAML beside each .tmap), else on a free grid over the nodes grown by
/// grid.margin_m; the cost from that occupancy. Stages "graph", "occupancy", "cost".
OrchardMap build_map_from_tmap(const TopologicalMap& tmap, const MapConfig& config = {},
                               const OccupancyGrid* occupancy = nullptr);

/// Thresholds of the quality warnings.
struct WarningConfig {
  double few_trunks_ratio = 0.4;     ///< a row with fewer trunks than this times the median row
  double long_gap_ratio = 3.0;       ///< a gap longer than this times its row's median spacing
  double max_unknown_inside = 0.01;  ///< unknown share of the orchard above which it warns
  std::size_t max_listed = 8;        ///< warnings listed per kind, the rest counted
};

/// The quality warnings of a built map, one line each: rows with few trunks, long gaps between
/// the trunks of a row, rows on one line (one row in two parts?), rows side by side that share no
/// corridor, trunks among the rows that belong to no row, unknown area inside the orchard, a
/// graph of more than one component, and trunk filters that rejected most clusters. build_map
/// fills BuildReport::warnings with them.
std::vector<std::string> map_warnings(const OrchardMap& map, const WarningConfig& config = {});

/// Version of the map directory layout written by save_map (agronav.yaml `format_version`).
constexpr int kMapFormatVersion = 2;

/// Writes the map directory (README, "Map construction"): map.yaml + map.pgm (Nav2 map_server,
/// occupancy), costmap.pgm (Nav2 cost values, same geometry) with its map_server costmap.yaml,
/// trunks.csv (`x,y,radius,points`), rows.geojson (write_rows_geojson), graph.geojson (the Nav2
/// Route Server graph: route_server_graph at graph.route_spacing_m, with the headland metadata of
/// the config), planning_graph.geojson (the planning graph itself, in the same format, so a
/// loaded map plans exactly as the saved one) and agronav.yaml (format version, the files and
/// the cost encoding, the geo origin when known, the Route Server graph's counts and components,
/// every parameter, the build report). The GeoJSON files are in map-frame metres; with a
/// geo_origin their `crs` is the frame's PROJ definition, and graph_wgs84.geojson and
/// rows_wgs84.geojson hold the same features in WGS84 longitude/latitude (RFC 7946). The files go to a temporary sibling directory `.NAME.tmp-*` which is renamed into
/// place at the end, or swapped with an existing `dir` in one renameat2(RENAME_EXCHANGE): a kill
/// at any moment leaves the old map or the new one at `dir`. (Where the file system cannot
/// exchange, the old map is renamed to `.NAME.old-*` just before; the next save_map or load_map
/// renames it back if a kill fell between.) An existing `dir` is replaced only when it is empty or
/// an agronav map directory. On any failure nothing is left behind, and every save removes the
/// temporaries of killed saves (one writer per map directory at a time). Throws
/// std::invalid_argument for a target that is not replaceable, std::runtime_error when writing
/// fails. `progress` is called after each file is written (stage = the file name, message = its
/// size); an exception from it propagates unchanged, with nothing left behind.
void save_map(const OrchardMap& map, const std::string& dir, const ProgressCallback& progress = {});

/// Reads a map directory written by save_map; the graph is planning_graph.geojson's (graph.geojson
/// for maps of format_version 1, where that file held the planning graph), and graph.geojson is
/// read to check it. Throws std::invalid_argument naming the bad or
/// missing file, also when map.yaml disagrees with agronav.yaml (resolution, a graph off the
/// grid), its geo origin is out of range, or a file is beyond the InputLimits.
OrchardMap load_map(const std::string& dir);

/// Reads a MapConfig from YAML (or the `config` section of a map directory's agronav.yaml).
/// Unknown keys are errors naming the key and the file; values of the wrong type are named too.
/// Missing keys keep the defaults of the C++ structs.
MapConfig load_map_config(const std::string& yaml_path);
/// Throws std::invalid_argument naming `source` and the key when a value lies outside its range
/// (every number has one: e.g. graph.l_max_m in [0.01, 1000] m, grid.resolution_m in
/// [0.005, 100] m) or two values are out of order (band_min_m below band_max_m, ...). Called by
/// load_map_config, parse_map_config and every build_map*.
void validate_map_config(const MapConfig& config, const std::string& source = "<MapConfig>");
/// Parses MapConfig YAML text; `source` names it in errors.
MapConfig parse_map_config(const std::string& yaml_text, const std::string& source = "<string>");
/// Every parameter with its value, as YAML that load_map_config reads back to the same config.
std::string dump_map_config(const MapConfig& config);

/// The build report as one JSON object (counts, components, stage_ms, total_ms).
std::string report_to_json(const BuildReport& report);

}  // namespace agronav
