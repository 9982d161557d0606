// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <stdexcept>

#include "agronav/core/grid_search.hpp"

namespace agronav {
namespace {

CostMap make_grid(int w, int h, std::uint8_t fill = 0) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.1;
  g.origin_x_m = -1.0;
  g.origin_y_m = 2.0;
  return CostMap(g, fill);
}

/// A random cost map: graded costs, some lethal cells, some unknown.
CostMap random_grid(std::mt19937& rng, int w, int h, double p_lethal) {
  CostMap m = make_grid(w, h);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> graded(0, 252);
  for (auto& v : m.data) {
    const double r = u(rng);
    if (r < p_lethal) {
      v = cost::kLethal;
    } else if (r < p_lethal + 0.03) {
      v = cost::kUnknown;
    } else if (r < p_lethal + 0.05) {
      v = cost::kInscribed;
    } else {
      v = static_cast<std::uint8_t>(u(rng) < 0.5 ? 0 : graded(rng));
    }
  }
  return m;
}

/// Brute force: Dijkstra over all cells with A*'s step model (independent of astar()).
double brute_force_cost(const CostMap& m, Eigen::Vector2i s, Eigen::Vector2i t,
                        const ObstacleModel& cfg) {
  const GridGeometry& g = m.geometry;
  auto blocked = [&](int c, int r) {
    return !g.in_bounds(c, r) || astar_step_cost(m.at(c, r), false, cfg) < 0.0;
  };
  if (blocked(t.x(), t.y())) return std::numeric_limits<double>::infinity();
  std::vector<double> dist(g.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  dist[g.index(s.x(), s.y())] = 0.0;
  pq.push({0.0, static_cast<int>(g.index(s.x(), s.y()))});
  while (!pq.empty()) {
    auto [d, i] = pq.top();
    pq.pop();
    if (d > dist[i]) continue;
    const int c = i % g.width, r = i / g.width;
    for (int dc = -1; dc <= 1; ++dc) {
      for (int dr = -1; dr <= 1; ++dr) {
        if (dc == 0 && dr == 0) continue;
        const int nc = c + dc, nr = r + dr;
        if (blocked(nc, nr)) continue;
        const bool diag = dc != 0 && dr != 0;
        if (diag && (blocked(c + dc, r) || blocked(c, r + dr))) continue;
        const double nd = d + astar_step_cost(m.at(nc, nr), diag, cfg);
        const int j = static_cast<int>(g.index(nc, nr));
        if (nd < dist[j]) {
          dist[j] = nd;
          pq.push({nd, j});
        }
      }
    }
  }
  return dist[g.index(t.x(), t.y())];
}

bool is_lethal(const CostMap& m, const Eigen::Vector2i& c, std::uint8_t lethal_from = 253) {
  if (!m.geometry.in_bounds(c.x(), c.y())) return true;
  const std::uint8_t v = m.at(c.x(), c.y());
  return v >= lethal_from;  // unknown (255) included
}

TEST(AStar, OptimalAgainstBruteForceDijkstraOnRandomGrids) {
  std::mt19937 rng(7);
  int solved = 0, unsolvable = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 8 + trial % 9, h = 6 + trial % 7;
    CostMap m = random_grid(rng, w, h, 0.2);
    std::uniform_int_distribution<int> uc(0, w - 1), ur(0, h - 1);
    const Eigen::Vector2i s(uc(rng), ur(rng)), t(uc(rng), ur(rng));
    m.at(s.x(), s.y()) = 0;
    ObstacleModel cfg;
    cfg.allow_unknown = trial % 2 == 0;
    const double best = brute_force_cost(m, s, t, cfg);
    const auto path = astar(m, s, t, cfg);
    if (!std::isfinite(best)) {
      EXPECT_FALSE(path.has_value()) << "trial " << trial;
      ++unsolvable;
      continue;
    }
    ASSERT_TRUE(path.has_value()) << "trial " << trial;
    ++solved;
    EXPECT_EQ(path->front(), s);
    EXPECT_EQ(path->back(), t);
    for (std::size_t i = 1; i < path->size(); ++i) {
      const Eigen::Vector2i a = (*path)[i - 1], b = (*path)[i];
      EXPECT_FALSE(astar_step_cost(m.at(b.x(), b.y()), false, cfg) < 0.0);
      if (a.x() != b.x() && a.y() != b.y()) {  // no corner cutting past a blocked cell
        EXPECT_GE(astar_step_cost(m.at(b.x(), a.y()), false, cfg), 0.0);
        EXPECT_GE(astar_step_cost(m.at(a.x(), b.y()), false, cfg), 0.0);
      }
    }
    EXPECT_NEAR(astar_path_cost(m, *path, cfg), best, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(solved, 20);
  EXPECT_GT(unsolvable, 0);
}

TEST(AStar, CostModelIsNavFnNormalised) {
  EXPECT_DOUBLE_EQ(astar_step_cost(0, false), 1.0);
  EXPECT_DOUBLE_EQ(astar_step_cost(0, true), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(astar_step_cost(100, false), 130.0 / 50.0);
  EXPECT_DOUBLE_EQ(astar_step_cost(252, false), 251.0 / 50.0);  // int(50 + 0.8·252) = 251
  EXPECT_LT(astar_step_cost(253, false), 0.0);
  EXPECT_LT(astar_step_cost(254, false), 0.0);
  EXPECT_LT(astar_step_cost(255, false), 0.0);
  ObstacleModel unknown_ok;
  unknown_ok.allow_unknown = true;
  EXPECT_DOUBLE_EQ(astar_step_cost(255, false, unknown_ok), 253.0 / 50.0);
}

TEST(AStar, BadInputThrowsNamingTheCell) {
  CostMap m = make_grid(5, 5);
  try {
    astar(m, {0, 0}, {7, 1});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal"), std::string::npos);
  }
  EXPECT_THROW(astar(CostMap{}, {0, 0}, {0, 0}), std::invalid_argument);
}

/// Every cell touched by the polyline through the centres of the path's vertices.
void expect_polyline_free(const CostMap& m, const CellPath& path, const std::string& what) {
  const GridGeometry& g = m.geometry;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = g.cell_center(path[i - 1].x(), path[i - 1].y());
    const Eigen::Vector2d b = g.cell_center(path[i].x(), path[i].y());
    for (const Eigen::Vector2i& c : segment_cells(g, a, b)) {
      ASSERT_FALSE(is_lethal(m, c)) << what << ": segment " << i << " touches blocked cell ("
                                    << c.x() << ", " << c.y() << ")";
    }
  }
}

TEST(ThetaStar, NeverCrossesALethalCellOnRandomGrids) {
  std::mt19937 rng(11);
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 20 + trial % 25, h = 15 + trial % 20;
    CostMap m = random_grid(rng, w, h, 0.05 + 0.2 * (trial % 5) / 4.0);
    std::uniform_int_distribution<int> uc(0, w - 1), ur(0, h - 1);
    const Eigen::Vector2i s(uc(rng), ur(rng)), t(uc(rng), ur(rng));
    m.at(s.x(), s.y()) = 0;
    const auto path = theta_star(m, s, t);
    // Reachability must agree with a complete search under the same neighbour rule.
    const bool reachable = std::isfinite(brute_force_cost(m, s, t, ObstacleModel{}));
    ASSERT_EQ(path.has_value(), reachable) << "trial " << trial;
    if (!path) continue;
    ++solved;
    EXPECT_EQ(path->front(), s);
    EXPECT_EQ(path->back(), t);
    expect_polyline_free(m, *path, "trial " + std::to_string(trial));
  }
  EXPECT_GT(solved, 100);
}

TEST(ThetaStar, AnyAngleInOpenSpace) {
  CostMap m = make_grid(60, 40);
  const auto path = theta_star(m, {2, 3}, {55, 31});
  ASSERT_TRUE(path.has_value());
  ASSERT_EQ(path->size(), 2u);  // one straight segment, not a staircase
}

TEST(ThetaStar, DoesNotSqueezeBetweenDiagonalLethalCells) {
  // Nav2 issue #5863: a diagonal step between two lethal cells that touch at a corner.
  CostMap m = make_grid(10, 10);
  for (int i = 0; i < 10; ++i) m.at(i, 9 - i) = cost::kLethal;  // cells touch only at corners
  const auto path = theta_star(m, {0, 0}, {9, 9});
  EXPECT_FALSE(path.has_value());  // the wall is closed to a robot that cannot cut corners
  const auto a = astar(m, {0, 0}, {9, 9});
  EXPECT_FALSE(a.has_value());
}

TEST(ThetaStar, WindowRestrictsTheSearch) {
  CostMap m = make_grid(40, 40);
  for (int r = 0; r < 30; ++r) m.at(20, r) = cost::kLethal;  // wall open only at the top
  const Eigen::Vector2i s(10, 5), t(30, 5);
  ASSERT_TRUE(theta_star(m, s, t).has_value());
  const CellWindow small = window_around(m.geometry, s, t, 5);
  EXPECT_FALSE(theta_star(m, s, t, ThetaStarConfig{}, ObstacleModel{}, small).has_value());
  EXPECT_THROW(theta_star(m, {0, 0}, t, ThetaStarConfig{}, ObstacleModel{}, small), std::invalid_argument);
}

TEST(ThetaStar, TraversalCostKeepsAwayFromGradedCells) {
  // A band of high cost across the direct line; with w_traversal_cost the path goes around it.
  CostMap m = make_grid(60, 30);
  for (int r = 0; r < 22; ++r) {
    for (int c = 28; c < 32; ++c) m.at(c, r) = 250;
  }
  ThetaStarConfig cfg;
  cfg.w_traversal_cost = 50.0;
  const auto path = theta_star(m, {5, 5}, {55, 5}, cfg);
  ASSERT_TRUE(path.has_value());
  int max_row = 0;
  for (const auto& c : *path) max_row = std::max(max_row, c.y());
  EXPECT_GE(max_row, 22);
}

TEST(SegmentCells, CornerCrossingTouchesBothNeighbours) {
  GridGeometry g;
  g.width = g.height = 10;
  g.resolution_m = 1.0;
  const auto cells = segment_cells(g, {0.5, 0.5}, {2.5, 2.5});
  auto has = [&](int c, int r) {
    for (const auto& x : cells) {
      if (x.x() == c && x.y() == r) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(0, 0));
  EXPECT_TRUE(has(1, 0));
  EXPECT_TRUE(has(0, 1));
  EXPECT_TRUE(has(1, 1));
  EXPECT_TRUE(has(2, 2));
  EXPECT_FALSE(has(2, 0));
  // A shallow line crosses a border once per column it enters.
  const auto shallow = segment_cells(g, {0.2, 0.6}, {5.7, 1.4});
  EXPECT_EQ(shallow.front(), Eigen::Vector2i(0, 0));
  EXPECT_EQ(shallow.back(), Eigen::Vector2i(5, 1));
  EXPECT_EQ(shallow.size(), 7u);
}

TEST(SegmentCells, FarOrNonFiniteEndPointsAreRejectedNotWalked) {
  const CostMap m = make_grid(20, 20);
  const Eigen::Vector2d inside(0.05, 2.05);
  // Cells far beyond int range: the segment is not free, and no cell index overflows.
  EXPECT_FALSE(segment_is_free(m, inside, {1e12, 2.05}));
  EXPECT_FALSE(segment_is_free(m, {-1e15, -1e15}, inside));
  const double nan = std::nan("");
  EXPECT_FALSE(segment_is_free(m, inside, {nan, 2.05}));
  EXPECT_THROW(segment_cells(m.geometry, {nan, nan}, {nan, nan}), std::invalid_argument);
  EXPECT_THROW(segment_cells(m.geometry, inside, {1e12, 2.05}), std::invalid_argument);
  EXPECT_TRUE(segment_is_free(m, inside, {0.95, 2.95}));
}

}  // namespace
}  // namespace agronav

namespace agronav {
namespace {

TEST(SearchBudget, AnExhaustedBudgetStopsTheSearchAndSaysSo) {
  const CostMap open = make_grid(200, 200);
  for (const bool use_astar : {false, true}) {
    SearchBudget small;
    small.max_expansions = 50;
    const auto w = full_window(open.geometry);
    const Eigen::Vector2i a(5, 5), b(190, 150);
    const auto none = use_astar ? astar(open, a, b, {}, w, &small)
                                : theta_star(open, a, b, {}, {}, w, &small);
    EXPECT_FALSE(none);
    EXPECT_TRUE(small.exceeded);
    SearchBudget ample;
    const auto path = use_astar ? astar(open, a, b, {}, w, &ample)
                                : theta_star(open, a, b, {}, {}, w, &ample);
    ASSERT_TRUE(path);
    EXPECT_FALSE(ample.exceeded);
    EXPECT_GT(ample.used, 50u);
    // The same path as without a budget.
    const auto free_run = use_astar ? astar(open, a, b, {}, w) : theta_star(open, a, b, {}, {}, w);
    EXPECT_EQ(*path, *free_run);
  }
}

}  // namespace
}  // namespace agronav
