// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/clearance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "agronav/core/grid_search.hpp"

namespace agronav {

ClearanceField::ClearanceField(const CostMap& cost, const ObstacleModel& obstacles)
    : geometry_(cost.geometry), obstacles_(obstacles), data_(cost.data.size()) {
  const int w = geometry_.width, h = geometry_.height;
  if (w <= 0 || h <= 0 || cost.data.size() != geometry_.size()) {
    data_.clear();
    return;
  }
  std::array<bool, 256> blocked{};
  for (int v = 0; v < 256; ++v) blocked[v] = obstacles_.blocks(static_cast<std::uint8_t>(v));
  // The chessboard distance transform: the 8-neighbour chamfer with unit weights is exact in two
  // raster passes, each taking the minimum over the four neighbours already visited, + 1.
  // Outside the grid counts as an obstacle (distance 0).
  auto pass = [&](int r, int r_prev, int dc) {
    std::uint8_t* cur = data_.data() + static_cast<std::size_t>(r) * w;
    const std::uint8_t* prev =
        r_prev >= 0 && r_prev < h ? data_.data() + static_cast<std::size_t>(r_prev) * w : nullptr;
    const std::uint8_t* in = cost.data.data() + static_cast<std::size_t>(r) * w;
    const int c_begin = dc > 0 ? 0 : w - 1, c_end = dc > 0 ? w : -1;
    const bool first_pass = dc > 0;
    for (int c = c_begin; c != c_end; c += dc) {
      if (first_pass ? blocked[in[c]] : cur[c] == 0) {
        cur[c] = 0;
        continue;
      }
      const int back = c - dc;  // the neighbour in this row already visited
      int m = back >= 0 && back < w ? cur[back] : 0;
      if (!prev) {
        m = 0;
      } else {
        m = std::min<int>(m, prev[c]);
        m = std::min<int>(m, c > 0 ? prev[c - 1] : 0);
        m = std::min<int>(m, c + 1 < w ? prev[c + 1] : 0);
      }
      const int v = std::min<int>(kCap, m + 1);
      cur[c] = static_cast<std::uint8_t>(first_pass ? v : std::min<int>(cur[c], v));
    }
  };
  for (int r = 0; r < h; ++r) pass(r, r - 1, +1);
  for (int r = h - 1; r >= 0; --r) pass(r, r + 1, -1);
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
