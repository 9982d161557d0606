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

bool segments_intersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                        const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
  const Eigen::Vector2d r = p2 - p1, s = q2 - q1;
  const double den = cross2(r, s);
  const Eigen::Vector2d qp = q1 - p1;
  if (std::abs(den) < 1e-12) {
    if (std::abs(cross2(qp, r)) > 1e-9) return false;  // parallel, not collinear
    const double rr = r.squaredNorm();
    if (rr <= 0.0) return false;
    const double t0 = qp.dot(r) / rr, t1 = (q2 - p1).dot(r) / rr;
    return std::max(t0, t1) >= 0.0 && std::min(t0, t1) <= 1.0;
  }
  const double t = cross2(qp, s) / den, u = cross2(qp, r) / den;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

bool segment_hits_polyline(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Polyline2D& line) {
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    if (segments_intersect(a, b, line[k], line[k + 1])) return true;
  }
  return false;
}

bool inside_polygon(const Eigen::Vector2d& p, const Polyline2D& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

Polyline2D simplify_polyline(const Polyline2D& line, double tolerance_m) {
  SimplifyBuffers buffers;
  Polyline2D out;
  simplify_polyline_into(
      line, tolerance_m, [](const Eigen::Vector2d&, const Eigen::Vector2d&) { return true; },
      &buffers, &out);
  return out;
}

}  // namespace agronav
