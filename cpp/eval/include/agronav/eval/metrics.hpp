// SPDX-License-Identifier: Apache-2.0
// The path metrics of the AGRO-Nav paper (Table I): row-center error and trunk clearance at
// reference points on the true corridor centerlines, path length, the closest approach to a trunk
// and the number of tree-row crossings.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// Settings of the path metrics.
struct PathMetricsConfig {
  int points_per_corridor = 11;  ///< reference points per traversed corridor, first to last tree
  double min_coverage = 0.5;     ///< a corridor counts as traversed when the path stays within half
                                 ///< the row spacing of this fraction of its centerline [0, 1]
  double coverage_step_m = 0.25;  ///< sampling of a centerline for the coverage test [m]
};

/// Mean, population standard deviation (ddof = 0), minimum and maximum of a set of values.
struct Summary {
  double mean = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  int count = 0;
};
/// Summary of `values`; all zero with count 0 when `values` is empty.
Summary summarize(const std::vector<double>& values);

/// The metrics of one path against ground truth.
struct PathMetrics {
  std::vector<int> corridors;                     ///< traversed corridors (indices into the truth)
  std::vector<Eigen::Vector2d> reference_points;  ///< points_per_corridor per corridor, in order
  std::vector<double> errors_m;       ///< per reference point: distance to the path polyline [m]
  std::vector<double> clearances_m;   ///< per reference point: from the path point nearest to it to
                                      ///< the nearest trunk centre [m]
  Summary error;                      ///< of errors_m [m]
  Summary clearance;                  ///< of clearances_m [m]
  double length_m = 0.0;              ///< polyline length of the path [m]
  double min_trunk_distance_m = 0.0;  ///< closest approach of the whole path to a trunk centre [m]
  double min_trunk_surface_m = 0.0;   ///< the same minus that trunk's radius (0 radii: the centre)
  int row_crossings = 0;              ///< intersections of path segments with true tree-row lines
                                      ///< (each row from its first to its last standing tree)
};

/// The (x, y) of each pose.
Polyline2D path_points(const std::vector<Pose2D>& poses);

/// `count` points evenly spaced by arc length along `centerline`, from its first to its last
/// vertex (count ≥ 2; count 1 gives the midpoint). Throws for an empty centerline or count < 1.
std::vector<Eigen::Vector2d> reference_points(const Polyline2D& centerline, int count = 11);

/// Fraction of `centerline` (sampled every `step_m`) that lies within `radius_m` of the path.
double corridor_coverage(const Polyline2D& path, const Polyline2D& centerline, double radius_m,
                         double step_m = 0.25);

/// Corridors whose centerline the path follows: coverage within half the corridor's row spacing
/// of at least config.min_coverage.
std::vector<int> traversed_corridors(const Polyline2D& path,
                                     const std::vector<OrchardTruth::Corridor>& corridors,
                                     const PathMetricsConfig& config = {});

/// Number of proper intersections of path segments with the segments of the given lines.
int count_crossings(const Polyline2D& path, const std::vector<Polyline2D>& lines);

/// The part of a row line between the extreme projections of its standing trees onto it: a
/// path that passes beyond the last standing tree of a row does not cross that row, one that
/// passes through a gap of missing trees inside it does. Empty when `trees` is empty.
Polyline2D row_extent(const Polyline2D& line, const std::vector<Eigen::Vector2d>& trees);

/// For each path vertex, the distance to the nearest trunk centre [m] (the clearance profile
/// along the path). Throws when `trunks` is empty.
std::vector<double> clearance_profile(const Polyline2D& path,
                                      const std::vector<Eigen::Vector2d>& trunks);

/// Every metric of `path` against explicit reference centerlines, trunks (centres, and radii or
/// an empty vector) and tree-row lines. `corridor_ids` only labels the result.
PathMetrics evaluate_path(const Polyline2D& path, const std::vector<Polyline2D>& centerlines,
                          const std::vector<Eigen::Vector2d>& trunks,
                          const std::vector<double>& trunk_radii,
                          const std::vector<Polyline2D>& row_lines,
                          const PathMetricsConfig& config = {},
                          const std::vector<int>& corridor_ids = {});

/// Every metric of `path` against a synthetic orchard's truth. `corridors` names the traversed
/// corridors (indices into truth.corridors); without it they are found by traversed_corridors().
PathMetrics evaluate_path(const Polyline2D& path, const OrchardTruth& truth,
                          const std::optional<std::vector<int>>& corridors = std::nullopt,
                          const PathMetricsConfig& config = {});

}  // namespace agronav
