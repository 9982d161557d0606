// SPDX-License-Identifier: Apache-2.0
// Small planar geometry shared by the stages.
#pragma once

#include <Eigen/Core>

#include "agronav/types.hpp"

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

}  // namespace agronav
