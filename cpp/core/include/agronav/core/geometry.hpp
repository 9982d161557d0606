// SPDX-License-Identifier: Apache-2.0
// Small planar geometry shared by the stages.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <utility>
#include <vector>

#include "agronav/core/types.hpp"

namespace agronav {

/// π, for the stages' angles (std::numbers::pi is C++20).
inline constexpr double kPi = 3.14159265358979323846;

/// The z component of the cross product of two planar vectors (positive: b is left of a).
inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// a turned by +90°.
inline Eigen::Vector2d perp(const Eigen::Vector2d& a) { return {-a.y(), a.x()}; }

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
/// no dropped point lies farther than `tolerance_m` from the chord (segment) that replaces it, and
/// every chord that replaces points passes shortcut_ok(a, b) (e.g. stays off obstacle cells).
template <typename ShortcutOk>
std::vector<int> simplify_polyline_indices_if(const Polyline2D& line, double tolerance_m,
                                              ShortcutOk&& shortcut_ok) {
  const int n = static_cast<int>(line.size());
  std::vector<char> keep(line.size(), n <= 2 ? 1 : 0);
  if (n > 2) keep.front() = keep.back() = 1;
  std::vector<std::pair<int, int>> stack;
  if (n > 2) stack.push_back({0, n - 1});
  while (!stack.empty()) {
    const auto [lo, hi] = stack.back();
    stack.pop_back();
    if (hi <= lo + 1) continue;
    const Eigen::Vector2d a = line[lo], ab = line[hi] - a;
    const double len2 = ab.squaredNorm();
    double worst = -1.0;
    int at = lo;
    for (int k = lo + 1; k < hi; ++k) {
      const Eigen::Vector2d ap = line[k] - a;
      const double t = len2 > 0.0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (ap - t * ab).norm();
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (worst > tolerance_m || !shortcut_ok(line[lo], line[hi])) {
      keep[at] = 1;
      stack.push_back({lo, at});
      stack.push_back({at, hi});
    }
  }
  std::vector<int> out;
  for (int k = 0; k < n; ++k) {
    if (keep[k]) out.push_back(k);
  }
  return out;
}

/// Douglas–Peucker without a shortcut condition.
std::vector<int> simplify_polyline_indices(const Polyline2D& line, double tolerance_m);

/// The points of `line` at `indices`.
Polyline2D select_points(const Polyline2D& line, const std::vector<int>& indices);

}  // namespace agronav
