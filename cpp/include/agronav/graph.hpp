// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "agronav/rows.hpp"
#include "agronav/types.hpp"

namespace agronav {

/// Settings of the topological graph (the paper's Algorithm 1).
struct GraphConfig {
  double max_angle_deg = 25.0;       ///< rows pair into a corridor below this angle [deg]
  double min_separation_m = 3.0;     ///< smallest perpendicular separation of a row pair [m]
  double max_separation_m = 5.0;     ///< largest perpendicular separation of a row pair [m]
  double d_node_m = 2.5;             ///< node spacing along a corridor [m]
  double omega_margin_m = 2.0;       ///< growth of a row pair's bounding box into Ω [m]
  double tau_row_m = 0.0;            ///< lateral-edge threshold; 0 derives it from the spacing [m]
  double l_max_m = 0.2;              ///< longest edge after bisection [m]
  Polyline2D driving_region;         ///< optional polygon Ω for every corridor (closed implicitly)
};

/// A corridor: the driving lane between two adjacent tree rows.
struct Corridor {
  int row_a = -1;                    ///< index of one bounding row
  int row_b = -1;                    ///< index of the other bounding row
  Polyline2D centerline;             ///< the corridor's axis, along its direction [m]
  double spacing_m = 0.0;            ///< perpendicular separation of its rows [m]
  std::vector<int> nodes;            ///< its graph nodes in order along the corridor
};

/// The graph over corridors and headland connectors. Undirected; edges weigh their length.
struct TopoGraph {
  struct Edge {
    int a = -1;
    int b = -1;
    double length_m = 0.0;
    bool lateral = false;            ///< a cross-row (headland) edge, or a piece of one
  };
  std::vector<Eigen::Vector2d> nodes;  ///< node positions [m]
  std::vector<int> node_corridor;      ///< corridor of each node, −1 for nodes on lateral edges
  std::vector<Edge> edges;
  std::vector<Corridor> corridors;

  /// Connected components, each a sorted list of node indices, largest first.
  std::vector<std::vector<int>> components() const;
};

/// Builds the graph from tree-row lines. Throws std::invalid_argument("... no corridor ...") when
/// no pair of rows forms a corridor.
TopoGraph build_graph(const std::vector<TreeRow>& rows, const GraphConfig& config = {});

/// Writes the graph in the Nav2 Route Server GeoJSON format (nodes as Points, each undirected edge
/// as two directed MultiLineString features).
void write_route_graph_geojson(const std::string& path, const TopoGraph& graph);
/// Reads a graph written by write_route_graph_geojson (corridors are not stored there).
TopoGraph read_route_graph_geojson(const std::string& path);

}  // namespace agronav
