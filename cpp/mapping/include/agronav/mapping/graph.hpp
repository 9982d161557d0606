// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "agronav/mapping/geo.hpp"

#include "agronav/mapping/rows.hpp"
#include "agronav/core/fields.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// Settings of the topological graph (the paper's Algorithm 1).
///
/// Two traps of the paper, and what agronav does about them:
///  (a) The paper's lateral test ‖Π⊥j(v_i − v_j)‖ < τ_row (τ_row = 4 m) compares the component of a
///      node pair perpendicular to the rows. For two parallel corridors that component is the
///      corridor spacing whatever the pair's offset along the rows, so the test admits every pair
///      or none, and the paper's 4 m equals its own row spacing (the outcome hinges on noise).
///      agronav derives τ_row from the measured spacing of the two corridors (1.25 × spacing,
///      `tau_row_m = 0`), and additionally places lateral edges only in the headlands: only the
///      outermost node at each end of a corridor (beyond the ends of its rows) takes part, and it
///      connects to the nearest admissible such node of the adjacent corridor (line of sight
///      against every tree line, the τ_row test), not to all of them.
///  (b) Nodes sampled from the seed every d_node may leave no node beyond a row end, so the
///      corridor would have no headland node to connect. agronav always adds one node at each end
///      of every corridor, `omega_margin_m` beyond the farther row end (the edge of the default Ω,
///      clear of the end trees' canopies; moved inwards when a user Ω cuts it).
struct GraphConfig {
  double max_angle_deg = 25.0;    ///< rows pair into a corridor below this angle [deg]
  double min_separation_m = 1.2;  ///< narrowest lane that is a corridor (vineyards: 1.8 m) [m]
  double max_separation_m = 8.0;  ///< widest lane that is a corridor (orchards: up to 7 m) [m]
  double max_spacing_ratio = 1.5;  ///< a row pair farther apart than this times the spacing of
                                   ///< either row to its nearest neighbour is a lane between
                                   ///< blocks or a missing row, not a corridor [ratio]
  double d_node_m = 2.5;          ///< node spacing along a corridor [m]
  double omega_margin_m = 2.0;    ///< growth of a row pair's bounding box into Ω [m]
  double tau_row_m = 0.0;         ///< lateral-edge threshold; 0 derives it from the spacing [m]
  double l_max_m = 0.2;           ///< longest edge after bisection [m]
  double connector_max_m = 200.0;  ///< parts of the graph whose nearest headland nodes lie
                                   ///< within this are joined by a connector through the cost
                                   ///< map (connect_components); 0: never [m]
  Polyline2D driving_region;      ///< optional polygon Ω for every corridor (closed implicitly);
                                  ///< empty: each corridor's Ω is the row pair's bounding box in
                                  ///< the corridor's own frame, grown by omega_margin_m
  double route_spacing_m = 2.5;   ///< node spacing of the Nav2 Route Server graph written as
                                  ///< graph.geojson (route_server_graph) [m]
  double route_headland_speed_limit = 0.0;  ///< `speed_limit` metadata of that graph's headland
                                            ///< edges, as Nav2's scorers read it (DistanceScorer
                                            ///< divides the length by it); 0: not written
  double route_headland_penalty = 0.0;  ///< `penalty` metadata of its headland edges (Nav2's
                                        ///< PenaltyScorer adds weight × penalty); 0: not written
};

template <>
struct ConfigFields<GraphConfig> {
  using C = GraphConfig;
  static constexpr const char* name = "GraphConfig";
  static constexpr auto fields = std::make_tuple(
      field("max_angle_deg", &C::max_angle_deg, "rows pair into a corridor below this angle [deg]",
            {0.001, 90}),
      field("min_separation_m", &C::min_separation_m, "narrowest lane that is a corridor [m]",
            {0, 1000}),
      field("max_separation_m", &C::max_separation_m, "widest lane that is a corridor [m]",
            {0.001, 1000}),
      field("d_node_m", &C::d_node_m, "node spacing along a corridor [m]", {0.05, 1000}),
      field("omega_margin_m", &C::omega_margin_m, "growth of a row pair's box into Omega [m]",
            {0, 100}),
      field("tau_row_m", &C::tau_row_m, "lateral-edge threshold; 0 derives it from the spacing [m]",
            {0, 1000}),
      field("l_max_m", &C::l_max_m, "longest edge after bisection [m]", {0.01, 1000}),
      field("max_spacing_ratio", &C::max_spacing_ratio,
            "a pair farther apart than this times the nearer spacing of its rows is a lane "
            "between blocks, not a corridor [ratio]",
            {1, 10}),
      field("connector_max_m", &C::connector_max_m,
            "parts of the graph whose nearest headland nodes lie within this are joined through "
            "the cost map; 0: never [m]",
            {0, 100000}),
      field("driving_region", &C::driving_region,
            "(K, 2) polygon Omega for every corridor [m]; empty: each row pair's box"),
      field("route_spacing_m", &C::route_spacing_m,
            "node spacing of graph.geojson, the Nav2 Route Server graph [m]", {0.5, 1000}),
      field("route_headland_speed_limit", &C::route_headland_speed_limit,
            "speed_limit metadata of graph.geojson's headland edges; 0: not written", {0, 1000}),
      field("route_headland_penalty", &C::route_headland_penalty,
            "penalty metadata of graph.geojson's headland edges; 0: not written", {0, 1e6}));
};

/// A corridor: the driving lane between two adjacent tree rows.
struct Corridor {
  int row_a = -1;          ///< index of one bounding row
  int row_b = -1;          ///< index of the other bounding row
  Polyline2D centerline;   ///< the corridor's axis, along its direction [m]
  double spacing_m = 0.0;  ///< perpendicular separation of its rows [m]
  std::vector<int> nodes;  ///< its graph nodes in order along the corridor

  bool operator==(const Corridor& o) const {
    return row_a == o.row_a && row_b == o.row_b && centerline == o.centerline &&
           spacing_m == o.spacing_m && nodes == o.nodes;
  }
};

/// The graph over corridors and headland connectors. Undirected; edges weigh their length.
struct TopoGraph {
  struct Edge {
    int a = -1;
    int b = -1;
    double length_m = 0.0;
    bool lateral = false;    ///< a cross-row (headland) edge, or a piece of one
    bool connector = false;  ///< a piece of a connector between parts (connect_components);
                             ///< also lateral

    bool operator==(const Edge& o) const {
      return a == o.a && b == o.b && length_m == o.length_m && lateral == o.lateral &&
             connector == o.connector;
    }
  };
  std::vector<Eigen::Vector2d> nodes;  ///< node positions [m]
  std::vector<int> node_corridor;      ///< corridor of each node, −1 for nodes on lateral edges
  std::vector<Edge> edges;
  std::vector<Corridor> corridors;

  /// Connected components, each a sorted list of node indices, largest first.
  std::vector<std::vector<int>> components() const;

  bool operator==(const TopoGraph& o) const {
    return nodes == o.nodes && node_corridor == o.node_corridor && edges == o.edges &&
           corridors == o.corridors;
  }
};

/// Builds the graph from tree-row lines (the paper's Algorithm 1, with the fixes above).
///
///  1. GroupAdjacentLines: rows i, j pair into a corridor when the angle between their directions
///     is below max_angle_deg, their perpendicular separation d (median over the stretch where
///     they overlap along the rows) lies in the absolute bounds [min_separation_m,
///     max_separation_m], and no other row lies between them. Each row pairs only with its
///     nearest neighbour on each side, so three rows make two corridors, not three. The spacing
///     comes from the data: every row's own spacing is the separation to its nearest neighbour,
///     and a pair with d > max_spacing_ratio × the smaller own spacing of its two rows is the lane
///     between two blocks (or across a missing row), which gets lateral edges, not a corridor.
///     Vineyards (1.8–3 m) and orchards (3–7 m) pair with the same defaults.
///  2. Nodes: the seed s (mean of the four endpoints) projected onto the corridor's centerline
///     (midway between the two row polylines, a straight line for straight rows); nodes every
///     d_node_m from the seed along the centerline, extended straight beyond its ends, as long as
///     they lie in Ω; plus the guaranteed headland node at each end (trap b).
///  3. Longitudinal edges between consecutive nodes of a corridor.
///  4. Lateral edges between adjacent corridors (those that share a row, or whose rows face each
///     other across a lane too wide or too narrow to be a corridor), in the headlands only: the
///     outermost node at each end of a corridor to the nearest outermost node of the other
///     corridor that passes line of sight against every tree line and the τ_row test (trap a).
///     Nodes stop where a corridor's centerline would cross another tree line.
///  5. Bisection: every edge longer than l_max_m is split into 2^k equal pieces (longitudinal
///     pieces follow the centerline polyline).
///
/// A graph that is not connected is returned as it is; components() lists its parts.
/// Throws std::invalid_argument("build_graph: no corridor ...") when no pair of rows forms a
/// corridor, and for bad settings or degenerate rows.
TopoGraph build_graph(const std::vector<TreeRow>& rows, const GraphConfig& config = {});

/// The graph at a node spacing that suits Nav2's Route Server (its sample graphs space nodes
/// 1–9 m apart; its corner smoothing needs edges longer than the smoothing radius). Kept are every
/// node of degree other than 2, both end nodes of every corridor (the headland nodes beyond the
/// row ends), every node where edges of different kinds meet (corridor / headland / connector,
/// so every corridor node where a lateral edge attaches) and, on each chain of degree-2 nodes
/// between them, the nodes where the chain bends away from a straight chord by more than 5 cm.
/// Between those, each chain keeps round(length / spacing_m) edges (at least one), at the nodes
/// nearest to equal steps along it. An edge weighs the length of the chain it replaces; it is
/// lateral and a connector when the chain's edges are. Node order, corridors and corridor
/// membership are kept (each corridor's nodes are its kept nodes, in order). Throws
/// std::invalid_argument for a spacing that is not positive and finite, and for a graph whose
/// node_corridor does not hold one entry per node or whose edges name missing nodes.
TopoGraph route_server_graph(const TopoGraph& graph, double spacing_m);

/// Optional metadata of a Route Server graph's headland edges (0: the key is not written).
struct RouteGraphMetadata {
  double headland_speed_limit = 0.0;  ///< `speed_limit` of each headland edge
  double headland_penalty = 0.0;      ///< `penalty` of each headland edge
};

/// The frame a GeoJSON file of agronav's is written in.
struct GeoJsonFrame {
  std::optional<GeoOrigin> origin;  ///< WGS84 position of the map frame's (0, 0), when known
  bool wgs84 = false;  ///< coordinates as WGS84 [longitude, latitude] [deg] (RFC 7946, no `crs`
                       ///< member; needs `origin`); else map-frame metres
};

/// The `crs` member of the map-frame (metre) files: a "name" CRS holding the PROJ definition of
/// the map frame (geo_proj_string, which GDAL and QGIS read) when the origin is known, else
/// "agronav:map-frame-metres" (a local frame of no known place; no EPSG code fits it).
std::string map_frame_crs_name(const std::optional<GeoOrigin>& origin);

/// Writes the graph in the Nav2 Route Server GeoJSON format: a FeatureCollection named "graph"
/// with a `crs` member (Nav2 ignores it; map_frame_crs_name, or none in WGS84); nodes are Point features (properties id, frame
/// "map", metadata {class, and on corridor nodes corridor, order}); each undirected edge is two
/// directed MultiLineString features (id, startid, endid, cost = length [m] as a float,
/// metadata {class, corridor on corridor edges, connector when true, speed_limit and penalty on
/// headland edges when given}, and the segment's coordinates). `class` is "corridor" for nodes and
/// edges inside a corridor and "headland" for everything else (lateral edges, side lanes and
/// connectors between blocks, which also carry `connector: true`); `corridor` is always a
/// non-negative integer and `overridable` is left out, so Nav2's edge scorers apply. Node ids are
/// 0..N−1, edge ids follow, in one id space. A top-level "agronav" member (ignored by Nav2) keeps
/// the frame ("map"), the units ("m", or "deg" in WGS84), the origin when known and the
/// corridors (rows, spacing, centerline). With `frame.wgs84` every coordinate is the WGS84
/// longitude/latitude of the map-frame point (local_to_lonlat about frame.origin) and nodes carry
/// no `frame` property: a file for GIS tools, not for the Route Server, whose graph is in the map
/// frame's metres. Throws std::runtime_error when the file cannot be written,
/// std::invalid_argument for metadata that is negative or not finite, or wgs84 without origin.
void write_route_graph_geojson(const std::string& path, const TopoGraph& graph,
                               const RouteGraphMetadata& metadata = {},
                               const GeoJsonFrame& frame = {});
/// Reads a graph written by write_route_graph_geojson and gives back an equal graph, corridors
/// included. Other Route Server files load too (corridors then come from node metadata when
/// present; directed edges are merged into undirected ones; an edge is lateral when its class is
/// "headland" or, in files of agronav 0.2, its metadata says `lateral: true`). Throws
/// std::invalid_argument naming the file and the problem.
TopoGraph read_route_graph_geojson(const std::string& path);

/// Writes tree rows as GeoJSON: one LineString per tree line, properties id (the row's index),
/// source_id (when the row has one), trunks (the count) and trunk_ids; the frame and `crs` as
/// write_route_graph_geojson. Throws std::runtime_error when the file cannot be written,
/// std::invalid_argument for wgs84 without origin.
void write_rows_geojson(const std::string& path, const std::vector<TreeRow>& rows,
                        const GeoJsonFrame& frame = {});
/// Reads rows written by write_rows_geojson (equal rows back; none from a file without LineString
/// features, as a map built from a .tmap writes). Throws std::invalid_argument naming the file
/// and the problem.
std::vector<TreeRow> read_rows_geojson(const std::string& path);

}  // namespace agronav
