// SPDX-License-Identifier: Apache-2.0
// Path smoothing of the Planner: a uniform cubic B-spline over the joined route with its end
// points held, uniform resampling, and a safety check with local repair against the cost map.
#pragma once

#include <cstddef>
#include <vector>

#include "agronav/core/geometry.hpp"  // simplify_polyline
#include "agronav/core/grid.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

class ClearanceField;

/// Settings of smooth_path.
struct SmoothingConfig {
  double control_spacing_m = 1.0;      ///< B-spline control-point spacing along the route [m]
  double simplify_tolerance_m = 0.01;  ///< Douglas–Peucker tolerance before placing controls [m]
  double resample_step_m = 0.05;       ///< spacing of the output poses [m]
  int cost_margin = 40;                ///< smoothed cost may exceed the route's by this [levels]
  int max_repair_iterations = 4;       ///< halvings of the control spacing where unsafe [0, 10]
};

template <>
struct ConfigFields<SmoothingConfig> {
  static constexpr const char* name = "SmoothingConfig";
  static constexpr auto fields = std::make_tuple(
      field("control_spacing_m", &SmoothingConfig::control_spacing_m,
            "B-spline control-point spacing along the route [m]"),
      field("simplify_tolerance_m", &SmoothingConfig::simplify_tolerance_m,
            "Douglas-Peucker tolerance before placing controls [m]"),
      field("resample_step_m", &SmoothingConfig::resample_step_m, "spacing of the output poses [m]"),
      field("cost_margin", &SmoothingConfig::cost_margin,
            "smoothed cost may exceed the route's by this [cost levels]"),
      field("max_repair_iterations", &SmoothingConfig::max_repair_iterations,
            "halvings of the control spacing where unsafe, in [0, 10]"));
};

/// What smooth_path did to stay safe.
struct SmoothingReport {
  int repair_iterations = 0;  ///< refinement rounds that were needed
  int local_fallbacks = 0;    ///< stretches replaced by the unsmoothed route
  bool safe = true;           ///< false: the output still touches an obstacle cell
};

/// Poses first … last of a smoothed path that lie along one straight stretch of its curve (the
/// clear chords of collinear, evenly spaced controls): they run along one line in order, every
/// pose strictly between them with the same yaw. Runs are in order and do not overlap.
struct StraightRun {
  std::size_t first = 0, last = 0;
};

/// Douglas–Peucker that also keeps a point wherever the shortcut that would drop it touches a
/// blocked cell (segment_is_free under the obstacle model): the result is never less safe than
/// the input.
Polyline2D simplify_polyline_free(const Polyline2D& line, double tolerance_m, const CostMap& cost,
                                  const ObstacleModel& obstacles = {});

/// Points every step_m along a polyline by arc length, the first and the last point exact; yaw
/// from the direction of travel. An empty input gives an empty output.
std::vector<Pose2D> resample_polyline(const Polyline2D& line, double step_m);

/// Uniform cubic B-spline over the control points, with reflected phantom points at both ends so
/// that the curve starts exactly at the first and ends exactly at the last control point;
/// sampled at most sample_step_m apart.
Polyline2D cubic_bspline(const Polyline2D& control, double sample_step_m);

/// Smooths the route and resamples it: control points along the simplified route every
/// control_spacing_m (the route's corners among them), a cubic B-spline, resampled every
/// resample_step_m; yaw from the tangent. Safety: every output segment is checked against the
/// cost map; where the curve enters an obstacle cell, or its cost exceeds the route's cost at
/// the corresponding place by more than cost_margin, the control spacing is halved there (up to
/// max_repair_iterations times) and then the unsmoothed route is used for that stretch. The first
/// pose is the route's first point and the last pose its last point. Obstacle cells are those the
/// obstacle model blocks. Throws
/// std::invalid_argument for an empty or non-finite route, a non-positive spacing, or
/// max_repair_iterations outside [0, 10].
std::vector<Pose2D> smooth_path(const Polyline2D& route, const CostMap& cost,
                                const SmoothingConfig& config = {},
                                const ObstacleModel& obstacles = {},
                                SmoothingReport* report = nullptr);

/// The same, checking short segments with a clearance field built from this cost map under this
/// obstacle model (one lookup instead of a walk away from obstacles; the result is identical).
/// A field built for another map or model is not used. Runs on per-thread scratch buffers: after
/// a thread's first calls, the only allocation is the returned poses.
std::vector<Pose2D> smooth_path(const Polyline2D& route, const CostMap& cost,
                                const SmoothingConfig& config, const ObstacleModel& obstacles,
                                SmoothingReport* report, const ClearanceField* clearance);

/// The same, and in *straight (cleared first; its capacity is kept, so a caller that reuses it
/// does not allocate) the straight runs of the poses, for find_cusps. Where the smoother fell back
/// to the unsmoothed route it reports no runs.
std::vector<Pose2D> smooth_path(const Polyline2D& route, const CostMap& cost,
                                const SmoothingConfig& config, const ObstacleModel& obstacles,
                                SmoothingReport* report, const ClearanceField* clearance,
                                std::vector<StraightRun>* straight);

/// Bytes held by this thread's smoothing scratch buffers (they grow to the longest route seen and
/// are reused afterwards).
std::size_t smoothing_scratch_bytes();

/// True when every segment between consecutive poses passes only through passable cells.
bool poses_are_free(const std::vector<Pose2D>& poses, const CostMap& cost,
                    const ObstacleModel& obstacles = {});

}  // namespace agronav
