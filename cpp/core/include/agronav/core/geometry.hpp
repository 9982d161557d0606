// SPDX-License-Identifier: Apache-2.0
// Small planar geometry shared by the stages.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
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

/// Whether segments p1–p2 and q1–q2 meet (touching and collinear overlap count).
bool segments_intersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                        const Eigen::Vector2d& q1, const Eigen::Vector2d& q2);

/// Whether segment a–b meets any segment of `line`.
bool segment_hits_polyline(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Polyline2D& line);

/// Whether p lies inside the polygon (closed implicitly; even-odd rule).
bool inside_polygon(const Eigen::Vector2d& p, const Polyline2D& polygon);

/// Working space of simplify_polyline_into, kept by callers that simplify on every query.
struct SimplifyBuffers {
  std::vector<char> keep;
  std::vector<std::pair<std::size_t, std::size_t>> stack;
};

/// Douglas–Peucker into *out (first and last point kept): no dropped point lies farther than
/// `tolerance_m` from the chord that replaces it, and every chord that replaces points passes
/// shortcut_ok(a, b) (e.g. stays off obstacle cells), so the result is never less safe than the
/// input when shortcut_ok checks safety.
template <typename ShortcutOk>
void simplify_polyline_into(const Polyline2D& line, double tolerance_m, ShortcutOk&& shortcut_ok,
                            SimplifyBuffers* buffers, Polyline2D* out) {
  if (line.size() <= 2) {
    *out = line;
    return;
  }
  std::vector<char>& keep = buffers->keep;
  auto& stack = buffers->stack;
  keep.assign(line.size(), 0);
  keep.front() = keep.back() = 1;
  stack.assign(1, {0, line.size() - 1});
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const Eigen::Vector2d pa = line[a], ab = line[b] - line[a];
    const double len2 = ab.squaredNorm();
    double worst = -1.0, worst2 = -1.0;
    std::size_t wi = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const Eigen::Vector2d ap = line[i] - pa;
      const double t = len2 > 0.0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d2 = (ap - t * ab).squaredNorm();
      if (d2 < worst2) continue;  // its distance cannot exceed the worst so far
      const double d = std::sqrt(d2);
      if (d > worst) {
        worst = d;
        worst2 = d2;
        wi = i;
      }
    }
    if (worst > tolerance_m || !shortcut_ok(line[a], line[b])) {
      keep[wi] = 1;
      stack.push_back({a, wi});
      stack.push_back({wi, b});
    }
  }
  out->clear();
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (keep[i]) out->push_back(line[i]);
  }
}

/// Douglas–Peucker without a shortcut condition.
Polyline2D simplify_polyline(const Polyline2D& line, double tolerance_m);

}  // namespace agronav
