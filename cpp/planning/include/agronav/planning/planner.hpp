// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/core/types.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/core/grid_search.hpp"
#include "agronav/planning/coverage.hpp"
#include "agronav/planning/plan_result.hpp"
#include "agronav/planning/smoothing.hpp"

namespace agronav {

/// Settings of the online stage. The obstacle model is shared by every search, check and the
/// smoother of a query; the smoothing and Theta* settings are those structs' own.
struct PlannerConfig {
  double max_snap_distance_m = 5.0;  ///< farther from every usable edge, a point is off-graph [m]
  double entry_window_margin_m = 3.0;      ///< margin of the local Theta* window for entry/exit [m]
  double fallback_window_margin_m = 10.0;  ///< margin of the first window of a grid leg [m]
  bool fallback_allow_unknown = true;  ///< grid legs the graph cannot serve (and the baselines)
                                       ///< may cross unknown cells when known ones give no path
  double robot_radius_m = 0.0;  ///< cells nearer than this to a lethal cell are inscribed (253) [m]
  Polyline2D footprint;  ///< the robot's outline in its own frame (x forward), as Nav2's
                         ///< `footprint`: at least 3 corners around the origin; its inscribed
                         ///< radius takes robot_radius_m's place (set one of the two) [m]
  double min_turning_radius_m = 0.0;  ///< tightest turn the robot drives; 0: turns in place [m]
  double goal_tolerance_m = 0.0;  ///< a start, goal or via point on an obstacle cell moves to the
                                  ///< nearest free cell within this; 0 refuses it [m]
  double heading_lead_m = 1.5;  ///< the route leaves the start and reaches the goal straight along
                                ///< their yaw over this length; the smoothed path is straight over
                                ///< the first and last 0.9 m when this is ≥ 1.5 ×
                                ///< smoothing.control_spacing_m [m]
  bool rows_are_walls = true;   ///< no leg passes between two trees of a row (the row lines are
                                ///< drawn into the planner's cost map as lethal)
  int max_via_points = 1000;    ///< a query with more via points is refused (LIMIT_EXCEEDED)
  int max_poses = 2000000;      ///< a path that would hold more poses is refused (LIMIT_EXCEEDED)
  int max_grid_expansions = 2000000;  ///< cells the grid legs of one query may expand in all
                                      ///< (entry, exit, fallback legs); beyond: LIMIT_EXCEEDED
  ObstacleModel obstacles;             ///< which cost-map cells are obstacles
  SmoothingConfig smoothing;           ///< B-spline smoothing; resample_step_m spaces the poses
  ThetaStarConfig theta_star;          ///< entry, exit, fallback legs and bridges
};

template <>
struct ConfigFields<PlannerConfig> {
  static constexpr const char* name = "PlannerConfig";
  static constexpr auto fields = std::make_tuple(
      field("max_snap_distance_m", &PlannerConfig::max_snap_distance_m,
            "farther from every usable edge, a point is off-graph [m]"),
      field("entry_window_margin_m", &PlannerConfig::entry_window_margin_m,
            "margin of the local Theta* window for entry/exit [m]"),
      field("fallback_window_margin_m", &PlannerConfig::fallback_window_margin_m,
            "margin of the first window of a grid leg [m]"),
      field("fallback_allow_unknown", &PlannerConfig::fallback_allow_unknown,
            "grid legs the graph cannot serve (and the baselines) may cross unknown cells when "
            "known ones give no path"),
      field("robot_radius_m", &PlannerConfig::robot_radius_m,
            "cells nearer than this to a lethal cell are inscribed (253) [m]"),
      field("footprint", &PlannerConfig::footprint,
            "the robot's outline in its own frame as Nav2's footprint, [[x, y], ...]; its "
            "inscribed radius takes robot_radius_m's place [m]"),
      field("min_turning_radius_m", &PlannerConfig::min_turning_radius_m,
            "tightest turn the robot drives; 0: turns in place [m]"),
      field("goal_tolerance_m", &PlannerConfig::goal_tolerance_m,
            "a start, goal or via point on an obstacle cell moves to the nearest free cell "
            "within this; 0 refuses it [m]"),
      field("heading_lead_m", &PlannerConfig::heading_lead_m,
            "the route leaves the start and reaches the goal straight along their yaw over this "
            "length; >= 1.5 x smoothing.control_spacing_m keeps the first and last 0.9 m "
            "straight [m]"),
      field("rows_are_walls", &PlannerConfig::rows_are_walls,
            "no leg passes between two trees of a row (row lines are walls)"),
      field("max_via_points", &PlannerConfig::max_via_points,
            "a query with more via points is refused (LIMIT_EXCEEDED)"),
      field("max_poses", &PlannerConfig::max_poses,
            "a path that would hold more poses is refused (LIMIT_EXCEEDED)"),
      field("max_grid_expansions", &PlannerConfig::max_grid_expansions,
            "cells the grid legs of one query may expand in all (entry, exit, fallback legs); "
            "beyond: LIMIT_EXCEEDED"),
      field("obstacles", &PlannerConfig::obstacles, "which cost-map cells are obstacles"),
      field("smoothing", &PlannerConfig::smoothing, "B-spline smoothing and pose spacing"),
      field("theta_star", &PlannerConfig::theta_star,
            "Theta* of the entry, exit and fallback legs"));
};

/// A planner config from YAML text (the keys of dump_planner_config; absent keys keep their
/// default). Throws std::invalid_argument naming `source` and the bad or unknown key.
PlannerConfig parse_planner_config(const std::string& text,
                                   const std::string& source = "<string>");
/// The same from a file; errors name the file.
PlannerConfig load_planner_config(const std::string& path);
/// Every planner setting as YAML, the defaults when called without a config.
std::string dump_planner_config(const PlannerConfig& config = {});

/// Throws std::invalid_argument naming the first bad member.
void validate(const PlannerConfig& config);

/// The radius the planner inflates the cost map by (253): the footprint's inscribed radius (the
/// distance from the origin to its nearest edge, as Nav2 computes it) when a footprint is set,
/// else robot_radius_m.
double inscribed_radius_m(const PlannerConfig& config);

/// The row-centered planner over a built OrchardMap. Immutable after construction; plan() is
/// const and safe to call from several threads at once (its scratch buffers are per thread).
class Planner {
 public:
  /// Precomputes everything query-independent: the route graph (edges checked against the cost
  /// map, blocked stretches bridged by Theta* paths, chains contracted, components) and the edge
  /// index. Throws std::invalid_argument for a null map, an empty cost map, a bad graph or a bad
  /// config.
  explicit Planner(std::shared_ptr<const OrchardMap> map, PlannerConfig config = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// A path from start to goal through the via points in order: snap to the graph, the route
  /// through them that never reverses inside a corridor (else Dijkstra leg by leg, the cusps
  /// counted and warned about), Theta* entry/exit and grid fallback legs on the planning cost map
  /// (rows are walls), B-spline smoothing with the safety check, poses every
  /// smoothing.resample_step_m with yaw from the tangent; the first heading_lead_m straight along
  /// the start's yaw and the last along the goal's, the first pose at the start and the last at
  /// the goal. A point on an unknown cell is accepted with a warning; one on an obstacle cell is
  /// moved within goal_tolerance_m (a warning) or refused. The result's status says why there is no path; non-finite
  /// input throws std::invalid_argument. Throws std::logic_error when the map's cost map was
  /// resized or moved after construction. The paper's baselines are in agronav::eval.
  PlanResult plan(const Pose2D& start, const Pose2D& goal,
                  const std::vector<Eigen::Vector2d>& via = {}) const;
  /// The same through via poses: each one's yaw also fixes the direction of travel along the
  /// corridor it lies in.
  PlanResult plan_through(const Pose2D& start, const Pose2D& goal,
                          const std::vector<Pose2D>& via) const;

  /// A coverage route from `start`: every selected corridor driven once, end to end, in the
  /// request's order, each turn between two corridors a headland turn of the turning radius
  /// (Dubins curves forward only; Reeds–Shepp when reversing is allowed) that stays in free
  /// space and out of every other corridor, or else a route over the graph that keeps the radius;
  /// then to the goal when one is given. Poses every smoothing.resample_step_m (each piece in
  /// equal steps), with the corridor and segment kind of each. A turn that cannot be driven
  /// fails the query (kNoValidPath) with a message naming every such turn; bad requests (a
  /// corridor or block that does not exist, non-finite poses) throw std::invalid_argument.
  CoverageResult cover(const Pose2D& start, const CoverageRequest& request = {}) const;

  /// The cost map the planner plans on: the map's, with the robot's inscribed radius (253) and,
  /// with rows_are_walls, the tree-row lines (254) drawn in.
  const CostMap& planning_cost() const;
  /// What the constructor found that limits the routes: corridors narrower than the robot.
  const std::vector<std::string>& notes() const;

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
