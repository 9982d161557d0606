// SPDX-License-Identifier: Apache-2.0
// Small planar geometry shared by the stages.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agronav/core/types.hpp"

namespace agronav {

/// Sum of the segment lengths of a polyline [m].
double polyline_length(const Polyline2D& line);

/// Distance from `p` to segment [a, b] [m]; `closest`, when given, receives the nearest point.
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b, Eigen::Vector2d* closest = nullptr);

/// Distance from `p` to a polyline [m] (a single point counts as a degenerate polyline; infinite
/// for an empty one); `nearest`, when given, receives the closest point of the polyline.
double distance_to_polyline(const Eigen::Vector2d& p, const Polyline2D& line,
                            Eigen::Vector2d* nearest = nullptr);

/// The point at `fraction` ∈ [0, 1] of a polyline's arc length (clamped; the first point of an
/// empty-length polyline). Throws std::invalid_argument for an empty polyline.
Eigen::Vector2d point_at_fraction(const Polyline2D& line, double fraction);

/// Douglas–Peucker: the indices (ascending, first and last included) of the points kept so that
/// no dropped point lies farther than `tolerance_m` from the chord that replaces it.
std::vector<int> simplify_polyline_indices(const Polyline2D& line, double tolerance_m);

}  // namespace agronav
