// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "agronav/planning/grid_search.hpp"

namespace agronav {

ClearanceField::ClearanceField(const CostMap& cost, const ObstacleModel& obstacles)
    : geometry_(cost.geometry), obstacles_(obstacles), data_(cost.data.size()) {
  const int w = geometry_.width, h = geometry_.height;
  if (w <= 0 || h <= 0 || cost.data.size() != geometry_.size()) {
    data_.clear();
    return;
  }
  // The chessboard distance transform: 8-neighbour chamfer with unit weights is exact in two
  // passes. Outside the grid counts as an obstacle at distance 0.
  auto d = [&](int c, int r) -> int {
    return (c < 0 || r < 0 || c >= w || r >= h) ? 0 : data_[geometry_.index(c, r)];
  };
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = geometry_.index(c, r);
      if (obstacles_.blocks(cost.data[i])) {
        data_[i] = 0;
        continue;
      }
      const int m = std::min({d(c - 1, r), d(c - 1, r - 1), d(c, r - 1), d(c + 1, r - 1)});
      data_[i] = static_cast<std::uint8_t>(std::min<int>(kCap, m + 1));
    }
  }
  for (int r = h - 1; r >= 0; --r) {
    for (int c = w - 1; c >= 0; --c) {
      const std::size_t i = geometry_.index(c, r);
      if (data_[i] == 0) continue;
      const int m = std::min({d(c + 1, r), d(c + 1, r + 1), d(c, r + 1), d(c - 1, r + 1)});
      data_[i] = static_cast<std::uint8_t>(std::min<int>(data_[i], m + 1));
    }
  }
}

int ClearanceField::stride_check(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (data_.empty() || !a.allFinite() || !b.allFinite()) return 0;
  const CellLocator loc(geometry_);
  const Eigen::Vector2d d = b - a;
  // The stretch from a point p to a point q at most n cells away along each axis touches only
  // cells within n + 1 of p's cell in the chessboard metric (its cells run between those of p
  // and q, with one beside them where it runs along a border or through a corner); one more
  // cell covers the rounding of p. So it is free when p's clearance exceeds n + 2.
  const double cells = std::max(std::abs(d.x()), std::abs(d.y())) * loc.inv;  // length in cells
  double t = 0.0;
  while (true) {
    const Eigen::Vector2d p = t == 0.0 ? a : Eigen::Vector2d(a + t * d);
    int c = 0, r = 0;
    if (!loc.cell(p, &c, &r)) return 0;
    const int k = data_[geometry_.index(c, r)];
    if (k <= 3) return 0;
    const double left = (1.0 - t) * cells;  // cells still to go along the major axis
    if (left < k - 3) return 1;
    t += (k - 3) / cells;  // a stride of k − 3 ≥ 1 cells
    if (!(t < 1.0)) return 1;
  }
}

bool ClearanceField::segment_free(const CostMap& cost, const Eigen::Vector2d& a,
                                  const Eigen::Vector2d& b) const {
  return stride_check(a, b) == 1 || segment_is_free(cost, a, b, obstacles_);
}

bool ClearanceField::segment_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  return stride_check(a, b) == 1;
}

SmootherFields::SmootherFields(const CostMap& cost, const ObstacleModel& obstacles)
    : main_(cost, obstacles) {
  if (!obstacles.allow_unknown &&
      std::find(cost.data.begin(), cost.data.end(), cost::kUnknown) != cost.data.end()) {
    unknown_passable_ = ClearanceField(cost, {obstacles.lethal_from, true});
  }
}

const ClearanceField* SmootherFields::for_model(const ObstacleModel& obstacles) const {
  for (const ClearanceField* f : {&main_, &unknown_passable_}) {
    if (!f->empty() && f->obstacles() == obstacles) return f;
  }
  return nullptr;
}

}  // namespace agronav
