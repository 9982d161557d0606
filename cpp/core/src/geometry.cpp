// SPDX-License-Identifier: Apache-2.0
#include "agronav/core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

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

Eigen::Vector2d point_at_fraction(const Polyline2D& line, double fraction) {
  if (line.empty()) throw std::invalid_argument("point_at_fraction: the polyline is empty");
  double want = std::clamp(fraction, 0.0, 1.0) * polyline_length(line);
  for (std::size_t k = 1; k < line.size(); ++k) {
    const double len = (line[k] - line[k - 1]).norm();
    if (want <= len || k + 1 == line.size()) {
      return line[k - 1] + (line[k] - line[k - 1]) * (len > 0 ? std::min(1.0, want / len) : 0.0);
    }
    want -= len;
  }
  return line.front();
}

std::vector<int> simplify_polyline_indices(const Polyline2D& line, double tolerance_m) {
  const int n = static_cast<int>(line.size());
  if (n <= 2) {
    std::vector<int> all(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) all[static_cast<std::size_t>(k)] = k;
    return all;
  }
  std::vector<char> keep(line.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<int, int>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [lo, hi] = stack.back();
    stack.pop_back();
    const Eigen::Vector2d a = line[lo], ab = line[hi] - a;
    const double l = ab.norm();
    double worst = -1.0;
    int at = lo;
    for (int k = lo + 1; k < hi; ++k) {
      const Eigen::Vector2d ap = line[k] - a;
      const double d = l > 0 ? std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / l : ap.norm();
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (worst > tolerance_m) {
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

}  // namespace agronav
