// SPDX-License-Identifier: Apache-2.0
#include "agronav/geometry.hpp"

#include <algorithm>
#include <limits>

namespace agronav {

double polyline_length(const Polyline2D& line) {
  double len = 0.0;
  for (std::size_t k = 1; k < line.size(); ++k) len += (line[k] - line[k - 1]).norm();
  return len;
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b, Eigen::Vector2d* closest) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  const Eigen::Vector2d c = a + t * ab;
  if (closest) *closest = c;
  return (p - c).norm();
}

double distance_to_polyline(const Eigen::Vector2d& p, const Polyline2D& line,
                            Eigen::Vector2d* nearest) {
  if (line.empty()) return std::numeric_limits<double>::infinity();
  if (line.size() == 1) {
    if (nearest) *nearest = line.front();
    return (p - line.front()).norm();
  }
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d c;
  for (std::size_t k = 1; k < line.size(); ++k) {
    const double d = distance_to_segment(p, line[k - 1], line[k], &c);
    if (d < best) {
      best = d;
      if (nearest) *nearest = c;
    }
  }
  return best;
}

}  // namespace agronav
