// SPDX-License-Identifier: Apache-2.0
// The cost map the planner plans on: the map's cost map with the robot's footprint inflated in
// (Nav2's inscribed value 253) and the map's tree-row lines drawn in as walls, so that no leg the
// planner makes passes between two trees of a row.
#pragma once

#include <string>
#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/mapping/graph.hpp"
#include "agronav/mapping/rows.hpp"

namespace agronav {

/// Draws every tree-row polyline into the cost map as lethal (254) cells, three cells wide, from
/// its first to its last point (the row's end trunks).
void draw_row_walls(const std::vector<TreeRow>& rows, CostMap* cost);

/// Distance from the centre of every cell to the nearest lethal (254) cell [m] (exact Euclidean
/// distance transform); 0 on lethal cells, a large value everywhere when there is none.
std::vector<float> lethal_distance_m(const CostMap& cost);

/// Cells nearer than robot_radius_m to a lethal cell (by `distance`, as lethal_distance_m gives
/// it) and below the inscribed value become inscribed (253), as Nav2's inflation layer marks the
/// robot's inscribed radius. robot_radius_m = 0 changes nothing.
void inflate_inscribed(const std::vector<float>& distance, double robot_radius_m, CostMap* cost);

/// Length of a polyline over unknown (255) cells of the cost map [m], sampled every half cell.
double unknown_length_m(const CostMap& cost, const Polyline2D& line);

/// A corridor narrower than the robot: at `where` on its centerline the nearest lethal cell is
/// `clearance_m` away, less than the robot radius.
struct NarrowCorridor {
  int corridor = -1;
  double clearance_m = 0.0;
  Eigen::Vector2d where = Eigen::Vector2d::Zero();
  std::string describe(const TopoGraph& graph, double robot_radius_m) const;
};

/// The corridors of the graph whose nodes come nearer than robot_radius_m to a lethal cell.
std::vector<NarrowCorridor> narrow_corridors(const TopoGraph& graph, const CostMap& cost,
                                             const std::vector<float>& distance,
                                             double robot_radius_m);

}  // namespace agronav
