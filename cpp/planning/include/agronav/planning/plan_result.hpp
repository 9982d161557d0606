// SPDX-License-Identifier: Apache-2.0
// What a query returns, whichever planner answered it, and the checks every query starts with.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/core/types.hpp"
#include "agronav/planning/smoothing.hpp"  // StraightRun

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
  kLimitExceeded,  ///< the query asks for more than a PlannerConfig limit allows (its message names it)
};
const char* to_string(PlanStatus status);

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
  int cusps = 0;  ///< reversals of the direction of travel (count_cusps); each one is a warning
  std::vector<std::string> warnings;  ///< what the robot should know about a path found anyway

  bool ok() const { return status == PlanStatus::kOk; }
};

/// The checks a query starts with, for every planner: start, goal and via points inside the cost
/// map and not on a cell the obstacle model blocks. Returns the failed result (status and a
/// message naming the point), or nothing when the query may be planned. Throws
/// std::invalid_argument when a pose or point is not finite.
std::optional<PlanResult> check_query(const CostMap& cost, const ObstacleModel& obstacles,
                                      const Pose2D& start, const Pose2D& goal,
                                      const std::vector<Eigen::Vector2d>& via);

/// Marks a result whose poses are set as found: its length from the poses, status kOk, and a
/// message "<planner>: N poses, L m" followed by what the result's counters say (fallback and
/// unknown legs, smoothing repairs) and the warnings.
void finish_ok(const std::string& planner, PlanResult* result);
/// The same with the length already summed over the poses (find_cusps gives it).
void finish_ok(const std::string& planner, double length_m, PlanResult* result);

/// Places where the direction of travel reverses: it turns by more than 135° within 0.5 m of
/// path, or by more than 90° from one step to the next (a turn in place); a U-turn in a 4 m
/// headland takes about 6 m and is none. One place per reversal.
std::vector<Eigen::Vector2d> find_cusps(const std::vector<Pose2D>& poses);
/// The same, and the path's length in the same pass over the poses (the sum of its steps in
/// order, bit for bit what finish_ok computes) [m].
std::vector<Eigen::Vector2d> find_cusps(const std::vector<Pose2D>& poses, double* length_m);
/// The same, told which stretches of the poses are straight (smooth_path's straight runs, each
/// pose index in order): inside one, every step is taken as parallel to the one before without
/// testing it (the length is still summed over every step). Gives what the overload above gives
/// for poses whose runs are what smooth_path reported.
std::vector<Eigen::Vector2d> find_cusps(const std::vector<Pose2D>& poses,
                                        const std::vector<StraightRun>& straight,
                                        double* length_m);

/// The smallest turning radius along the poses (arc length over the change of yaw across each
/// 0.3 m of path), and where it is; infinity on a straight path [m].
std::pair<double, Eigen::Vector2d> tightest_turn(const std::vector<Pose2D>& poses);

/// "(x, y)" as messages print a point.
std::string format_point(const Eigen::Vector2d& p);

}  // namespace agronav
