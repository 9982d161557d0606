// SPDX-License-Identifier: Apache-2.0
// Grid legs: a path on the cost map between two exact map points, by Theta* (or A*) in a window
// around them that grows on failure. The planner's entry and exit, the legs its graph cannot
// serve and the bridges around blocked graph stretches are grid legs; so is every leg of the
// grid baselines.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "agronav/core/grid.hpp"
#include "agronav/core/types.hpp"
#include "agronav/core/grid_search.hpp"

namespace agronav {

/// A grid leg found: the polyline from the exact start to the exact goal.
struct GridLeg {
  Polyline2D line;
  bool used_unknown = false;  ///< it had to cross unknown cells (see GridLegPlanner::plan)
};

/// Plans grid legs on one cost map. Holds a reference to the cost map, which must outlive it.
class GridLegPlanner {
 public:
  /// fallback_allow_unknown: a leg that may use unknown cells is searched again with them
  /// passable when the known cells give no path (Nav2's allow_unknown).
  GridLegPlanner(const CostMap& cost, const ObstacleModel& obstacles,
                 const ThetaStarConfig& theta_star, bool fallback_allow_unknown);

  /// The leg from a to b: a window of margin_m around them, then 4× that, then the whole grid
  /// (each also with unknown cells passable, when may_use_unknown and the model allows it).
  /// Nothing when a or b lies outside the grid or no path exists.
  /// The searches spend `budget` (none: unlimited) and stop when it is spent.
  std::optional<GridLeg> plan(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin_m,
                              bool use_astar, bool may_use_unknown,
                              SearchBudget* budget = nullptr) const;

  /// A cell path as a polyline from the exact point a to the exact point b. Theta* guarantees
  /// free sight between the cell centres of its vertices; the pieces from a and to b start inside
  /// the end cells, so where such a piece is not free the end cell's centre is kept in between.
  Polyline2D to_polyline(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const CellPath& cells,
                         const ObstacleModel& obstacles) const;

  const CostMap& cost() const { return cost_; }
  const ObstacleModel& obstacles() const { return obstacles_; }
  const ThetaStarConfig& theta_star_config() const { return theta_star_; }
  /// Legs that may use unknown cells are searched again over them (see the constructor).
  bool retries_unknown() const { return retry_unknown_; }

 private:
  const CostMap& cost_;
  ObstacleModel obstacles_;
  ThetaStarConfig theta_star_;
  bool retry_unknown_ = false;  ///< unknown cells exist and the model lets legs retry over them
};

}  // namespace agronav
