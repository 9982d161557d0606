// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/grid_leg.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "agronav/planning/smoothing.hpp"

namespace agronav {

GridLegPlanner::GridLegPlanner(const CostMap& cost, const ObstacleModel& obstacles,
                               const ThetaStarConfig& theta_star, bool fallback_allow_unknown)
    : cost_(cost), obstacles_(obstacles), theta_star_(theta_star) {
  retry_unknown_ = fallback_allow_unknown && !obstacles.allow_unknown &&
                   std::find(cost.data.begin(), cost.data.end(), cost::kUnknown) != cost.data.end();
}

std::optional<GridLeg> GridLegPlanner::plan(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                            double margin_m, bool use_astar,
                                            bool may_use_unknown, SearchBudget* budget) const {
  const GridGeometry& geo = cost_.geometry;
  const auto ca = geo.world_to_cell(a.x(), a.y());
  const auto cb = geo.world_to_cell(b.x(), b.y());
  if (!ca || !cb) return std::nullopt;
  const int full = std::max(geo.width, geo.height);
  const int m1 = static_cast<int>(std::min<double>(full, std::ceil(margin_m / geo.resolution_m)));
  const int m2 = static_cast<int>(std::min<long long>(full, 4LL * m1));
  struct Attempt {
    bool unknown;
    int margin;  // >= full: the whole grid
  };
  std::vector<Attempt> attempts{{false, m1}};
  if (m2 > m1) attempts.push_back({false, m2});
  if (!(may_use_unknown && retry_unknown_)) {
    if (m2 < full) attempts.push_back({false, full});
  } else {
    attempts.push_back({true, m1});
    if (m2 > m1) attempts.push_back({true, m2});
    if (m2 < full) attempts.push_back({true, full});
  }
  for (const Attempt& t : attempts) {
    const CellWindow w =
        t.margin >= full ? full_window(geo) : window_around(geo, *ca, *cb, t.margin);
    ObstacleModel model = obstacles_;
    model.allow_unknown = model.allow_unknown || t.unknown;
    const std::optional<CellPath> cells =
        use_astar ? astar(cost_, *ca, *cb, model, w, budget)
                  : theta_star(cost_, *ca, *cb, theta_star_, model, w, budget);
    if (cells) return GridLeg{to_polyline(a, b, *cells, model), t.unknown};
    if (budget && budget->exceeded) return std::nullopt;
  }
  return std::nullopt;
}

Polyline2D GridLegPlanner::to_polyline(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                       const CellPath& cells,
                                       const ObstacleModel& obstacles) const {
  const GridGeometry& geo = cost_.geometry;
  Polyline2D mid;
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
    mid.push_back(geo.cell_center(cells[i].x(), cells[i].y()));
  }
  const Eigen::Vector2d ca = geo.cell_center(cells.front().x(), cells.front().y());
  const Eigen::Vector2d cb = geo.cell_center(cells.back().x(), cells.back().y());
  Polyline2D raw{a};
  const Eigen::Vector2d first = mid.empty() ? b : mid.front();
  if (cells.size() > 1 && !segment_is_free(cost_, a, first, obstacles)) raw.push_back(ca);
  raw.insert(raw.end(), mid.begin(), mid.end());
  if (cells.size() > 1 && !segment_is_free(cost_, raw.back(), b, obstacles)) raw.push_back(cb);
  raw.push_back(b);
  // Removes the cell-centre staircase and the sub-cell jogs at the exact end points without
  // ever shortcutting over an obstacle cell.
  return simplify_polyline_free(raw, 0.75 * geo.resolution_m, cost_, obstacles);
}

}  // namespace agronav
