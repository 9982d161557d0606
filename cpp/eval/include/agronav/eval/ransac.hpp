// SPDX-License-Identifier: Apache-2.0
// The RANSAC trunk-row midline baseline: a reproduction of the row follower of Jiang and Ahamed
// (Sensors 2023) as the AGRO-Nav paper reproduced it. No code of the original is public; this is
// our reading of the published description, not the authors' implementation.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "agronav/mapping/orchard_map.hpp"
#include "agronav/planning/plan_result.hpp"
#include "agronav/core/fields.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// Settings of the RANSAC midline follower.
struct RansacConfig {
  double window_ahead_m = 6.0;      ///< the local window reaches this far ahead of the robot [m]
  double window_behind_m = 2.0;     ///< and this far behind it [m]
  double window_lateral_m = 3.5;    ///< trunks farther sideways than this are ignored [m]
  int iterations = 50;              ///< RANSAC hypotheses per side
  double inlier_threshold_m = 0.2;  ///< a trunk within this of a line supports it [m]
  int min_inliers = 2;              ///< a side with fewer supporting trunks gives no line
  double max_angle_rad = 0.5;       ///< a line more than this off the heading is rejected [rad]
  double step_m = 0.5;              ///< advance along the midline per iteration [m]
  double coast_m = 2.5;             ///< driven on along the last midline when the window shows
                                    ///< no row pair, before the row counts as ended [m]
  int max_steps = 20000;            ///< bound on follower iterations per leg
  double guide_lookahead_m = 3.0;   ///< heading taken from the grid route this far ahead [m]
  std::uint64_t seed = 42;          ///< RANSAC sampling seed: the same seed, the same path
};

template <>
struct ConfigFields<RansacConfig> {
  using C = RansacConfig;
  static constexpr const char* name = "RansacConfig";
  static constexpr auto fields = std::make_tuple(
      field("window_ahead_m", &C::window_ahead_m, "the window reaches this far ahead [m]"),
      field("window_behind_m", &C::window_behind_m, "and this far behind the robot [m]"),
      field("window_lateral_m", &C::window_lateral_m, "trunks farther sideways are ignored [m]"),
      field("iterations", &C::iterations, "RANSAC hypotheses per side"),
      field("inlier_threshold_m", &C::inlier_threshold_m, "a trunk this near supports a line [m]"),
      field("min_inliers", &C::min_inliers, "a side with fewer supporting trunks gives no line"),
      field("max_angle_rad", &C::max_angle_rad, "a line more off the heading is rejected [rad]"),
      field("step_m", &C::step_m, "advance along the midline per iteration [m]"),
      field("coast_m", &C::coast_m, "driven on through a gap before the row counts as ended [m]"),
      field("max_steps", &C::max_steps, "bound on follower iterations per leg"),
      field("guide_lookahead_m", &C::guide_lookahead_m,
            "heading taken from the grid route this far ahead [m]"),
      field("seed", &C::seed, "RANSAC sampling seed: the same seed, the same path"));
};

/// A line fitted to one side's trunks.
struct RowLineFit {
  bool ok = false;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();       ///< a point on the line (inlier centroid)
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit direction, along the heading
  int inliers = 0;
};

/// The local midline estimate at one robot pose.
struct MidlineEstimate {
  bool ok = false;  ///< both sides gave a line
  RowLineFit left, right;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();       ///< the midline point abeam the robot
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit direction along the heading
  double half_width_m = 0.0;  ///< half the distance between the two lines there [m]
};

/// Fits a line by RANSAC (2-point hypotheses, deterministic for `seed`) and refines it by least
/// squares on its inliers. `heading` orients the result and bounds its angle.
RowLineFit fit_row_line_ransac(const std::vector<Eigen::Vector2d>& points,
                               const Eigen::Vector2d& heading, const RansacConfig& config,
                               std::uint64_t seed);

/// The Jiang & Ahamed step at one pose: the trunks in the local window (window_behind_m behind
/// to window_ahead_m ahead, window_lateral_m to each side), split into left and right by the sign
/// of their lateral offset from the heading (for the two rows beside the robot this is the
/// split a 2-means clustering on that offset gives), one RANSAC line per side, and the midline.
MidlineEstimate estimate_midline(const std::vector<Eigen::Vector2d>& trunks, const Pose2D& pose,
                                 const RansacConfig& config = {}, std::uint64_t seed = 42);

/// The whole baseline on a map: for each leg (start → via… → goal) a Theta* route on the cost
/// map gives the direction of travel; wherever the window shows a row on both sides the robot
/// steps along the RANSAC midline instead, and when the row ends (or the leg's target lies beside
/// the robot) Theta* takes it from there (the headland transitions). Obstacles are the cells the
/// obstacle model blocks (and the drawn row lines); poses every resample_step_m. Statuses as
/// Planner::plan (check_query).
PlanResult ransac_midline_plan(const OrchardMap& map, const Pose2D& start, const Pose2D& goal,
                               const std::vector<Eigen::Vector2d>& via,
                               const RansacConfig& config = {},
                               const ObstacleModel& obstacles = {},
                               double resample_step_m = 0.05);

}  // namespace agronav
