// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/edge_index.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace agronav {

EdgeIndex::EdgeIndex(const RouteGraph& graph) : graph_(graph) {
  const TopoGraph& g = graph.graph();
  if (graph.usable_edges() == 0) return;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    if (!graph.usable(static_cast<int>(e))) continue;
    for (const int v : {g.edges[e].a, g.edges[e].b}) {
      lo = lo.cwiseMin(g.nodes[v]);
      hi = hi.cwiseMax(g.nodes[v]);
    }
  }
  // About 2 usable edges per bucket on average, at least 0.5 m.
  const Eigen::Vector2d ext = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-3));
  bucket_m_ = std::max(
      0.5, std::sqrt(ext.x() * ext.y() * 2.0 / static_cast<double>(graph.usable_edges())));
  origin_ = lo;
  bx_ = static_cast<int>(ext.x() / bucket_m_) + 1;
  by_ = static_cast<int>(ext.y() / bucket_m_) + 1;
  std::vector<int> count(static_cast<std::size_t>(bx_) * by_ + 1, 0);
  const int n_edges = static_cast<int>(g.edges.size());
  for (int e = 0; e < n_edges; ++e) {
    if (graph.usable(e)) for_buckets(e, [&](std::size_t b) { ++count[b + 1]; });
  }
  for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  offsets_ = count;
  edges_.resize(count.back());
  for (int e = 0; e < n_edges; ++e) {
    if (graph.usable(e)) for_buckets(e, [&](std::size_t b) { edges_[count[b]++] = e; });
  }
}

template <typename F>
void EdgeIndex::for_buckets(int e, F&& f) const {
  const TopoGraph& g = graph_.graph();
  const Eigen::Vector2d a = g.nodes[g.edges[e].a], b = g.nodes[g.edges[e].b];
  const int x0 = bucket_x(std::min(a.x(), b.x())), x1 = bucket_x(std::max(a.x(), b.x()));
  const int y0 = bucket_y(std::min(a.y(), b.y())), y1 = bucket_y(std::max(a.y(), b.y()));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) f(static_cast<std::size_t>(y) * bx_ + x);
  }
}

int EdgeIndex::bucket_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / bucket_m_)), 0, bx_ - 1);
}
int EdgeIndex::bucket_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / bucket_m_)), 0, by_ - 1);
}

template <typename Keep>
void EdgeIndex::scan_bucket(int x, int y, const Eigen::Vector2d& p, double max_d, Keep&& keep,
                            Snap* best, std::vector<Snap>* found) const {
  const TopoGraph& g = graph_.graph();
  const std::size_t b = static_cast<std::size_t>(y) * bx_ + x;
  for (int k = offsets_[b]; k < offsets_[b + 1]; ++k) {
    const int e = edges_[k];
    const Eigen::Vector2d a = g.nodes[g.edges[e].a], d = g.nodes[g.edges[e].b] - a;
    if (!keep(d)) continue;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * d;
    const double dist = (p - q).norm();
    if (dist <= std::min(best->distance, max_d) + kSnapTie_m) {
      found->push_back({e, t, q, dist});
      if (dist < best->distance) *best = found->back();
    }
  }
}

// The buckets in rings around p's, nearest first, until no unvisited bucket can hold an edge
// within the tie distance of the best so far (or within max_d).
template <typename Keep>
void EdgeIndex::scan_rings(const Eigen::Vector2d& p, double max_d, Keep&& keep, Snap* best,
                           std::vector<Snap>* found) const {
  if (graph_.usable_edges() == 0) return;
  // Distance from p to the bucket grid's box (0 inside).
  const Eigen::Vector2d box_hi = origin_ + Eigen::Vector2d(bx_, by_) * bucket_m_;
  const double outside = (p - p.cwiseMax(origin_).cwiseMin(box_hi)).norm();
  if (outside > max_d) return;
  const int cx = static_cast<int>(std::floor((p.x() - origin_.x()) / bucket_m_));
  const int cy = static_cast<int>(std::floor((p.y() - origin_.y()) / bucket_m_));
  const int max_ring = std::max(bx_, by_) + std::abs(cx) + std::abs(cy) + 1;
  for (int ring = 0; ring <= max_ring; ++ring) {
    // Every bucket not yet visited is at least (ring − 1)·bucket_m away.
    const double ring_min = std::max(0.0, (ring - 1) * bucket_m_);
    if (ring_min > std::min(best->distance + kSnapTie_m, max_d)) break;
    for (int y = cy - ring; y <= cy + ring; ++y) {
      if (y < 0 || y >= by_) continue;
      const bool edge_row = (y == cy - ring || y == cy + ring);
      for (int x = cx - ring; x <= cx + ring; x += (edge_row ? 1 : 2 * ring)) {
        if (x >= 0 && x < bx_) scan_bucket(x, y, p, max_d, keep, best, found);
        if (ring == 0) break;
      }
    }
  }
}

std::vector<Snap> EdgeIndex::snap(const Eigen::Vector2d& p, double max_d) const {
  std::vector<Snap> found;
  Snap best;
  scan_rings(p, max_d, [](const Eigen::Vector2d&) { return true; }, &best, &found);
  std::vector<Snap> out;
  for (const Snap& c : found) {
    if (c.distance > max_d || c.distance > best.distance + kSnapTie_m) continue;
    bool dup = false;  // an edge can sit in several buckets
    for (const Snap& o : out) dup = dup || o.edge == c.edge;
    if (!dup) out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const Snap& x, const Snap& y) { return x.distance < y.distance; });
  if (out.size() > 8) out.resize(8);
  return out;
}

Snap EdgeIndex::snap_along(const Eigen::Vector2d& p, const Eigen::Vector2d& dir,
                           double max_d) const {
  const Eigen::Vector2d u = dir.normalized();
  std::vector<Snap> found;
  Snap best;
  scan_rings(
      p, max_d,
      [&](const Eigen::Vector2d& d) { return std::abs(d.dot(u)) > kAlongCos * d.norm(); }, &best,
      &found);
  return best.distance <= max_d ? best : Snap{};
}

}  // namespace agronav
