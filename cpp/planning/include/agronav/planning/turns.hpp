// SPDX-License-Identifier: Apache-2.0
// Turns for a robot that cannot turn in place: the route's corners rounded by circular arcs of
// its turning radius, where they fit.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// A corner the robot's turning radius cannot round in the room there.
struct TightCorner {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double max_radius_m = 0.0;  ///< the largest radius that fits between its neighbouring corners
  bool blocked = false;       ///< an arc would fit the sides but passes a blocked cell
};

/// The route with every corner replaced by a circular arc of radius_m tangent to both of its
/// sides, sampled at most sample_m apart along the arc (the B-spline's control spacing: a uniform
/// B-spline follows evenly spaced controls without the wiggles that a change of spacing gives).
/// The route is first simplified (Douglas–Peucker at
/// simplify_m, never over a blocked cell). An arc takes from each side at most half of it, so
/// neighbouring arcs never overlap and the route's first and last sides stay half straight; a
/// corner whose arc does not fit,
/// or whose arc passes a cell the obstacle model blocks, is kept and listed in *tight.
/// radius_m ≤ 0 returns the route unchanged.
Polyline2D round_corners(const Polyline2D& route, double radius_m, double sample_m,
                         double simplify_m, const CostMap& cost, const ObstacleModel& obstacles,
                         std::vector<TightCorner>* tight);

/// The radius to round corners by so that a uniform cubic B-spline with control points every
/// control_spacing_m along the rounded route still turns no tighter than radius_m: the spline of
/// points on a circle of radius ρ at chord h is a circle of radius ρ·(4 + 2 cos φ)/6, φ = the
/// angle the chord subtends.
double rounding_radius(double radius_m, double control_spacing_m);

}  // namespace agronav
