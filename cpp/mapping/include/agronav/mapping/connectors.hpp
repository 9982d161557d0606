// SPDX-License-Identifier: Apache-2.0
// Connectors: graph edges between the parts of an orchard graph that share no corridor (blocks
// apart from each other, or a block split by a missing row), found on the cost map with the
// tree-row lines as walls, so that a route from one block to another is a graph route.
#pragma once

#include <string>
#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/mapping/graph.hpp"
#include "agronav/mapping/rows.hpp"

namespace agronav {

/// What connect_components added, and the parts it could not join.
struct ConnectorReport {
  int connectors = 0;            ///< connector paths added to the graph
  double length_m = 0.0;         ///< their total length [m]
  double unknown_m = 0.0;        ///< of which over cells the survey did not see [m]
  std::vector<std::string> notes;  ///< one per pair of parts left apart, saying why
};

/// Adds a side lane along the outer side of every row that bounds one corridor only (the first
/// and the last row of a block), so that the headland lanes run around each block: the
/// corridor's nodes mirrored across the row (its end segments extended as lines), at the
/// corridor's spacing from them, joined at both ends to the corridor's headland nodes. A lane is
/// added only where all of it lies on seen cells below the inscribed cost, with every tree-row
/// line drawn in as a wall: it never runs through trees, their canopies or ground the survey did
/// not see; when config.driving_region is set, it lies wholly inside that polygon. Its edges are
/// lateral, no longer than config.l_max_m, between new nodes of corridor −1. Returns the number
/// of lanes added.
int add_side_lanes(const std::vector<TreeRow>& rows, const CostMap& cost,
                   const GraphConfig& config, TopoGraph* graph);

/// Joins the connected components of `graph` into one where the cost map allows it.
///
/// The ports of a component are the outermost (headland) nodes of its corridors. Component pairs
/// are taken in the order of their nearest ports (Kruskal's order over the Euclidean gap), and a
/// pair not yet joined through others is joined by a Theta* path (nav2_theta_star_planner's cost
/// model) between one of its three nearest port pairs, on `cost` with every tree-row line drawn
/// in as a wall (draw_row_walls) and unknown cells passable at the highest cost, so a connector
/// keeps to seen free ground where there is any and never passes between two trees of a row.
/// Pairs whose nearest ports lie more than config.connector_max_m apart stay apart
/// (connector_max_m = 0 adds no connector). Each connector becomes a chain of lateral edges no
/// longer than config.l_max_m between new nodes of corridor −1.
ConnectorReport connect_components(const std::vector<TreeRow>& rows, const CostMap& cost,
                                   const GraphConfig& config, TopoGraph* graph);

}  // namespace agronav
