// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/turns.hpp"

#include <algorithm>
#include <cmath>

#include "agronav/core/geometry.hpp"
#include "agronav/core/grid_search.hpp"
#include "agronav/planning/smoothing.hpp"

namespace agronav {
namespace {

/// The arc from the tangent point on the side into corner b to the one on the side out of it.
Polyline2D corner_arc(const Eigen::Vector2d& b, const Eigen::Vector2d& u1, const Eigen::Vector2d& u2,
                      double radius, double tangent, double step) {
  const double turn = std::atan2(cross2(u1, u2), u1.dot(u2));  // signed, left positive
  const Eigen::Vector2d t1 = b - u1 * tangent;
  const Eigen::Vector2d normal = turn > 0.0 ? perp(u1) : Eigen::Vector2d(-perp(u1));
  const Eigen::Vector2d centre = t1 + normal * radius;
  const Eigen::Vector2d r0 = t1 - centre;
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(turn) * radius / step)));
  Polyline2D arc;
  for (int k = 0; k <= n; ++k) {
    const double a = turn * k / n;
    arc.push_back(centre + Eigen::Vector2d(std::cos(a) * r0.x() - std::sin(a) * r0.y(),
                                           std::sin(a) * r0.x() + std::cos(a) * r0.y()));
  }
  return arc;
}

/// The room a corner has for an arc (half of its shorter side) and the tangent length an arc of
/// the radius needs there; nothing to do for a straight corner (tangent 0).
struct CornerFit {
  double room = 0.0, tangent = 0.0, half_tan = 0.0;
};
CornerFit fit(const Polyline2D& p, std::size_t i, double radius) {
  const Eigen::Vector2d u1 = p[i] - p[i - 1], u2 = p[i + 1] - p[i];
  const double l1 = u1.norm(), l2 = u2.norm();
  if (!(l1 > 0.0) || !(l2 > 0.0)) return {};
  const double turn = std::abs(std::atan2(cross2(u1, u2), u1.dot(u2)));
  const double half_tan = std::tan(0.5 * std::min(turn, kPi - 1e-6));
  return {0.5 * std::min(l1, l2), radius * half_tan, half_tan};
}

/// Drops corners too tight for the radius where the shortcut past them is free and stays within
/// kMaxCut of them (a jog of a few decimetres between an entry and a corridor, say): the robot
/// drives such a jog as a gentle diagonal. The route's first and last corners (the ends of the
/// straight leads along the start and goal headings) stay.
constexpr double kMaxCut = 0.75;  ///< [m]
void cut_tight_jogs(Polyline2D* p, double radius, const CostMap& cost,
                    const ObstacleModel& obstacles) {
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = false;
    for (std::size_t i = 2; i + 2 < p->size(); ++i) {
      const CornerFit f = fit(*p, i, radius);
      if (f.tangent <= f.room) continue;
      const Eigen::Vector2d a = (*p)[i - 1], b = (*p)[i + 1];
      if (distance_to_segment((*p)[i], a, b) > kMaxCut || !segment_is_free(cost, a, b, obstacles)) {
        continue;
      }
      p->erase(p->begin() + static_cast<std::ptrdiff_t>(i));
      changed = true;
    }
    if (!changed) return;
  }
}

bool polyline_is_free(const Polyline2D& line, const CostMap& cost, const ObstacleModel& obstacles) {
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (!segment_is_free(cost, line[i - 1], line[i], obstacles)) return false;
  }
  return true;
}

}  // namespace

Polyline2D round_corners(const Polyline2D& route, double radius_m, double sample_m,
                         double simplify_m, const CostMap& cost, const ObstacleModel& obstacles,
                         std::vector<TightCorner>* tight) {
  if (!(radius_m > 0.0) || route.size() < 3) return route;
  Polyline2D p = simplify_polyline_free(route, simplify_m, cost, obstacles);
  cut_tight_jogs(&p, radius_m, cost, obstacles);
  const std::size_t n = p.size();
  Polyline2D out{p.front()};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = p[i - 1], b = p[i], c = p[i + 1];
    const double l1 = (b - a).norm(), l2 = (c - b).norm();
    if (!(l1 > 0.0) || !(l2 > 0.0)) continue;
    const Eigen::Vector2d u1 = (b - a) / l1, u2 = (c - b) / l2;
    // Each side is shared with the neighbouring corner; at the route's ends, half of the side
    // stays straight, so the path still leaves and arrives along the end headings.
    const CornerFit f = fit(p, i, radius_m);
    if (f.half_tan < 5e-4) {
      out.push_back(b);
      continue;
    }
    const double room = f.room, half = f.half_tan, tangent = f.tangent;
    if (tangent > room) {
      if (tight) tight->push_back({b, room / half, false});
      out.push_back(b);
      continue;
    }
    const Polyline2D arc = corner_arc(b, u1, u2, radius_m, tangent, sample_m);
    const bool free = segment_is_free(cost, out.back(), arc.front(), obstacles) &&
                      polyline_is_free(arc, cost, obstacles);
    if (!free) {
      if (tight) tight->push_back({b, room / half, true});
      out.push_back(b);
      continue;
    }
    out.insert(out.end(), arc.begin(), arc.end());
  }
  out.push_back(p.back());
  return out;
}

double rounding_radius(double radius_m, double control_spacing_m) {
  if (!(radius_m > 0.0)) return radius_m;
  double rho = radius_m;
  for (int k = 0; k < 3; ++k) {  // a fixed point: ρ·(4 + 2 cos φ(ρ))/6 = radius_m
    const double phi = 2.0 * std::asin(std::min(1.0, 0.5 * control_spacing_m / rho));
    rho = radius_m * 6.0 / (4.0 + 2.0 * std::cos(phi));
  }
  return rho;
}

}  // namespace agronav
