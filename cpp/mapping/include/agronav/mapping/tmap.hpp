// SPDX-License-Identifier: Apache-2.0
// STRANDS / LCAS topological maps (`.tmap`, as topological_navigation reads them): import into a
// graph agronav plans on, and export of agronav's Route Server graph.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "agronav/mapping/graph.hpp"

namespace agronav {

/// A topological map as a `.tmap` file holds it: named nodes with a pose, and directed edges.
struct TopologicalMap {
  struct Node {
    std::string name;             ///< e.g. "WayPoint1"; unique in the map
    Eigen::Vector2d position_m;   ///< pose.position x, y in the map frame [m]
    double yaw_rad = 0.0;         ///< heading of pose.orientation about z [rad]
  };
  struct Edge {
    int from = -1;                     ///< index of the node whose `edges` list holds it
    int to = -1;                       ///< index of the node it leads to (its `node` key)
    std::string edge_id;               ///< e.g. "WayPoint1_WayPoint2"
    std::string action = "move_base";  ///< the navigation action that drives it
  };
  std::string name;          ///< the map's `pointset` (also its `map` and `map_2d`)
  std::vector<Node> nodes;   ///< in file order
  std::vector<Edge> edges;   ///< directed, in file order; a two-way edge is listed twice
};

/// Reads a `.tmap`: the YAML list of `{meta, node}` entries of STRANDS topological_navigation
/// (the shared polytunnel maps), or the `tmap2` form of LCAS's ROS 2 topological_navigation (a
/// map whose `nodes` key holds that list). Of each node it reads `name`, `pose.position.x/y`, the
/// yaw of `pose.orientation` and `edges` (`node`, `edge_id`, `action`); other keys are ignored.
/// Throws std::invalid_argument naming the file and the node for malformed YAML, a node without
/// name or position, a duplicate name, an edge to a node the map does not hold, or no nodes.
TopologicalMap read_tmap(const std::string& path);

/// Settings of the `.tmap` written by write_tmap for keys agronav has no value of its own for.
struct TmapWriteConfig {
  double top_vel = 0.55;            ///< each edge's `top_vel` [m/s]
  double xy_goal_tolerance = 0.3;   ///< each node's `xy_goal_tolerance` [m]
  double yaw_goal_tolerance = 0.1;  ///< each node's `yaw_goal_tolerance` [rad]
};

/// Writes the map in the list form read_tmap reads (the shared polytunnel files' form): per node
/// `meta {map, node, pointset}` and `node {edges, localise_by_topic, map, name, pointset, pose,
/// verts, xy_goal_tolerance, yaw_goal_tolerance}`, each edge with `action`, `edge_id`,
/// `inflation_radius`, `map_2d`, `node`, `recovery_behaviours_config` and `top_vel`; `verts`
/// is the octagon of the polytunnel files. Throws std::invalid_argument for a map without name
/// or nodes, duplicate node names, or edges naming missing nodes; std::runtime_error when the
/// file cannot be written.
void write_tmap(const std::string& path, const TopologicalMap& map,
                const TmapWriteConfig& config = {});

/// The undirected graph of a topological map: one node per tmap node (same order), one edge per
/// connected pair whichever way it is listed (length = the distance [m]; self-loops dropped); no
/// corridors, every node and edge a "headland" one (node_corridor −1, lateral).
TopoGraph tmap_to_graph(const TopologicalMap& map);

/// A topological map of a graph (e.g. route_server_graph of a map's planning graph): node i is
/// "WayPoint<i+1>" at the graph's node, heading along its first edge; every undirected edge
/// becomes two directed edges "<from>_<to>" with `action`. Throws std::invalid_argument for an
/// empty name or graph, or edges naming missing nodes.
TopologicalMap graph_to_tmap(const TopoGraph& graph, const std::string& name,
                             const std::string& action = "move_base");

}  // namespace agronav
