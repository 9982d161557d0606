// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "agronav/grid_search.hpp"
#include "agronav/orchard_map.hpp"
#include "agronav/smoothing.hpp"
#include "agronav/types.hpp"

namespace agronav {

/// Outcome of a query, in the spirit of Nav2's ComputePathToPose error codes.
enum class PlanStatus {
  kOk,
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartOccupied,
  kGoalOccupied,
  kInvalidVia,
  kNoValidPath,
};
const char* to_string(PlanStatus status);

/// Which planner answers a query.
enum class PlanMethod { kAgronav, kAStar, kThetaStar, kRansac };
const char* to_string(PlanMethod method);
PlanMethod plan_method_from_string(const std::string& s);

/// Settings of the online stage.
struct PlannerConfig {
  double resample_step_m = 0.05;       ///< spacing of the output poses [m]
  double max_snap_distance_m = 5.0;    ///< farther from every usable edge, a point is off-graph [m]
  double entry_window_margin_m = 3.0;  ///< margin of the local Theta* window for entry/exit [m]
  double fallback_window_margin_m = 10.0;  ///< margin of the first window of a grid leg [m]
  double smoothing_spacing_m = 1.0;        ///< B-spline control-point spacing along the route [m]
  double simplify_tolerance_m = 0.01;      ///< route simplification before smoothing [m]
  int smoothing_cost_margin = 40;      ///< smoothed cost may exceed the route's by this [levels]
  int max_repair_iterations = 4;       ///< halvings of the control spacing where unsafe
  std::uint8_t lethal_from = 253;      ///< cells with cost ≥ this are obstacles (Nav2: inscribed)
  bool allow_unknown = false;          ///< treat unknown (255) cells as passable
  bool fallback_allow_unknown = true;  ///< grid legs the graph cannot serve (and the baselines)
                                       ///< may cross unknown cells when known ones give no path
  double w_euc_cost = 1.0;             ///< Theta*'s weight of the Euclidean step length
  double w_traversal_cost = 2.0;       ///< Theta*'s weight of (cost / 252)² per step
};

/// Throws std::invalid_argument naming the first bad member.
void validate(const PlannerConfig& config);

/// Wall time of each stage of one query [ms].
struct StageTimes {
  double snap_ms = 0.0;
  double graph_search_ms = 0.0;
  double entry_exit_ms = 0.0;
  double smoothing_ms = 0.0;
  double grid_search_ms = 0.0;  ///< grid legs: fallback legs, or every leg of a baseline
  double total_ms = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoValidPath;
  std::string message;
  std::vector<Pose2D> poses;  ///< every resample_step_m along the path
  double length_m = 0.0;
  StageTimes times;
  std::vector<int> fallback_legs;      ///< legs (0 = start → first via) planned on the grid
  std::vector<int> unknown_legs;       ///< grid legs that had to cross unknown (unmapped) cells
  std::vector<Eigen::Vector2d> route;  ///< the joined waypoints before smoothing [m]
  int repair_iterations = 0;           ///< smoothing refinements the safety check needed
  int local_fallbacks = 0;             ///< stretches where the unsmoothed route was kept

  bool ok() const { return status == PlanStatus::kOk; }
};

/// The row-centered planner over a built OrchardMap. Immutable after construction; plan() is
/// const and safe to call from several threads at once (its scratch buffers are per thread).
class Planner {
 public:
  /// Precomputes everything query-independent: graph edges checked against the cost map (an
  /// edge touching an obstacle cell is left out and the blocked stretch bridged by a Theta* path),
  /// the chain-contracted CSR graph, its components and a bucket grid over the edges. Throws
  /// std::invalid_argument for a null map, an empty cost map, a bad graph or a bad config.
  explicit Planner(std::shared_ptr<const OrchardMap> map, PlannerConfig config = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// A path from start to goal through the via points in order. kAgronav: snap to the graph,
  /// Dijkstra leg by leg, Theta* entry/exit and grid fallback legs, B-spline smoothing with the
  /// safety check, poses every resample_step_m with yaw from the tangent, the first at the start
  /// and the last at the goal. kAStar / kThetaStar: each leg by that grid planner on the whole
  /// cost map, not smoothed. kRansac: the evaluation stage's RANSAC midline baseline. The result's
  /// status says why there is no path; non-finite input throws std::invalid_argument. Throws
  /// std::logic_error when the map's cost map was resized or moved after construction.
  PlanResult plan(const Pose2D& start, const Pose2D& goal,
                  const std::vector<Eigen::Vector2d>& via = {},
                  PlanMethod method = PlanMethod::kAgronav) const;

  const OrchardMap& map() const;
  const PlannerConfig& config() const;
  /// Graph edges the planner routes over (edges through an obstacle cell are left out).
  std::size_t usable_edges() const;
  /// Graph edges left out because they touch an obstacle cell or leave the map.
  std::size_t blocked_edges() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agronav
