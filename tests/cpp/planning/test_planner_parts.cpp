// SPDX-License-Identifier: Apache-2.0
// The planner's parts one by one, each against an independent reference: grid legs, the route
// graph's chains and components, the edge index against brute-force snapping, and the route
// search against a plain Dijkstra over the uncontracted graph, find_cusps against its definition
// tested at every pair of steps.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>

#include "agronav/planning/clearance.hpp"
#include "agronav/planning/edge_index.hpp"
#include "agronav/planning/grid_leg.hpp"
#include "agronav/planning/plan_result.hpp"
#include "agronav/planning/route_graph.hpp"
#include "agronav/planning/route_search.hpp"
#include "agronav/planning/smoothing.hpp"

namespace agronav {
namespace {

/// A free 20 m × 20 m cost map at 0.1 m.
CostMap open_map() {
  GridGeometry g;
  g.width = g.height = 200;
  g.resolution_m = 0.1;
  return CostMap(g, cost::kFree);
}

void fill(CostMap* m, double x0, double y0, double x1, double y1, std::uint8_t v) {
  for (int r = 0; r < m->geometry.height; ++r) {
    for (int c = 0; c < m->geometry.width; ++c) {
      const Eigen::Vector2d p = m->geometry.cell_center(c, r);
      if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) m->at(c, r) = v;
    }
  }
}

/// A grid graph of n × n nodes `step` apart from (1, 1), 4-connected, with random edges dropped.
TopoGraph lattice(int n, double step, double drop, std::mt19937_64* rng) {
  TopoGraph g;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) g.nodes.emplace_back(1.0 + i * step, 1.0 + j * step);
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto add = [&](int a, int b) {
    if (u(*rng) < drop) return;
    g.edges.push_back({a, b, (g.nodes[a] - g.nodes[b]).norm(), false});
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n) add(j * n + i, j * n + i + 1);
      if (j + 1 < n) add(j * n + i, (j + 1) * n + i);
    }
  }
  g.node_corridor.assign(g.nodes.size(), -1);
  return g;
}

double polyline_length(const Polyline2D& l) {
  double s = 0.0;
  for (std::size_t i = 1; i < l.size(); ++i) s += (l[i] - l[i - 1]).norm();
  return s;
}

TEST(GridLeg, GoesAroundAWallAndEndsExactly) {
  CostMap m = open_map();
  fill(&m, 9.5, 0.0, 10.5, 15.0, cost::kLethal);
  const GridLegPlanner grid(m, {}, {}, true);
  const Eigen::Vector2d a(5.0, 5.0), b(15.0, 5.0);
  for (const bool use_astar : {false, true}) {
    const auto leg = grid.plan(a, b, 1.0, use_astar, false);
    ASSERT_TRUE(leg.has_value());
    EXPECT_EQ(leg->line.front(), a);
    EXPECT_EQ(leg->line.back(), b);
    EXPECT_FALSE(leg->used_unknown);
    for (std::size_t i = 1; i < leg->line.size(); ++i) {
      EXPECT_TRUE(segment_is_free(m, leg->line[i - 1], leg->line[i]));
    }
    EXPECT_GT(polyline_length(leg->line), 2 * 10.0);  // around the wall's end at y = 15
  }
  EXPECT_FALSE(grid.plan(a, {25.0, 5.0}, 1.0, false, false).has_value());  // outside the grid
}

TEST(GridLeg, CrossesUnknownCellsOnlyWhenAllowedAndSaysSo) {
  CostMap m = open_map();
  fill(&m, 9.5, 0.0, 10.5, 20.0, cost::kUnknown);  // an unsurveyed strip across the map
  const Eigen::Vector2d a(5.0, 5.0), b(15.0, 5.0);
  EXPECT_FALSE(GridLegPlanner(m, {}, {}, true).plan(a, b, 1.0, false, false).has_value());
  EXPECT_FALSE(GridLegPlanner(m, {}, {}, false).plan(a, b, 1.0, false, true).has_value());
  const auto leg = GridLegPlanner(m, {}, {}, true).plan(a, b, 1.0, false, true);
  ASSERT_TRUE(leg.has_value());
  EXPECT_TRUE(leg->used_unknown);
}

TEST(RouteGraph, ContractsChainsBetweenJunctionsAndLabelsComponents) {
  // A path 0-1-2-3 with a branch 1-4, and a separate pair 5-6.
  TopoGraph g;
  g.nodes = {{1, 1}, {2, 1}, {3, 1}, {4, 1}, {2, 2}, {8, 8}, {9, 8}};
  g.edges = {{0, 1, 1, false}, {1, 2, 1, false}, {2, 3, 1, false}, {1, 4, 1, false},
             {5, 6, 1, false}};
  g.node_corridor.assign(g.nodes.size(), -1);
  const CostMap m = open_map();
  const GridLegPlanner grid(m, {}, {}, true);
  const RouteGraph rg(g, grid);
  EXPECT_EQ(rg.usable_edges(), 5u);
  // Junctions 0, 1, 3, 4, 5, 6 (degree ≠ 2): chains 0-1, 1-3 (through 2), 1-4, 5-6.
  EXPECT_EQ(rg.chains().size(), 4u);
  EXPECT_EQ(rg.chain_of(1), rg.chain_of(2));
  EXPECT_NE(rg.chain_of(0), rg.chain_of(1));
  EXPECT_EQ(rg.component(0), rg.component(4));
  EXPECT_NE(rg.component(0), rg.component(5));
  const auto& c = rg.chains()[rg.chain_of(1)];
  EXPECT_DOUBLE_EQ(c.length, 2.0);
}

TEST(RouteGraph, AnEdgeThroughAnObstacleIsBridgedAroundIt) {
  TopoGraph g;
  g.nodes = {{2, 5}, {4, 5}, {6, 5}, {8, 5}};
  g.edges = {{0, 1, 2, false}, {1, 2, 2, false}, {2, 3, 2, false}};
  g.node_corridor.assign(g.nodes.size(), -1);
  CostMap m = open_map();
  fill(&m, 4.9, 4.8, 5.1, 5.2, cost::kLethal);  // a post on edge 1-2
  const GridLegPlanner grid(m, {}, {}, true);
  const RouteGraph rg(g, grid);
  EXPECT_FALSE(rg.usable(1));
  EXPECT_EQ(rg.usable_edges(), 2u);
  EXPECT_EQ(rg.component(0), rg.component(3));  // joined by the bridge
  // Bad graphs are named.
  TopoGraph bad = g;
  bad.edges[0].b = 9;
  EXPECT_THROW(RouteGraph(bad, grid), std::invalid_argument);
}

TEST(EdgeIndex, SnapsLikeBruteForceOverRandomPoints) {
  std::mt19937_64 rng(3);
  const TopoGraph g = lattice(12, 1.5, 0.3, &rng);
  const CostMap m = open_map();
  const GridLegPlanner grid(m, {}, {}, true);
  const RouteGraph rg(g, grid);
  const EdgeIndex index(rg);
  std::uniform_real_distribution<double> u(-3.0, 22.0);
  for (int q = 0; q < 500; ++q) {
    const double px = u(rng);
    const Eigen::Vector2d p(px, u(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& e : g.edges) {
      const Eigen::Vector2d a = g.nodes[e.a], d = g.nodes[e.b] - a;
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * d)).norm());
    }
    const auto snaps = index.snap(p, 3.0);
    if (best > 3.0) {
      EXPECT_TRUE(snaps.empty()) << "query " << q;
      continue;
    }
    ASSERT_FALSE(snaps.empty()) << "query " << q;
    EXPECT_NEAR(snaps.front().distance, best, 1e-12) << "query " << q;
    for (const Snap& s : snaps) EXPECT_LE(s.distance, best + EdgeIndex::kSnapTie_m + 1e-12);
  }
}

TEST(RouteSearch, ShortestLikeDijkstraOnTheUncontractedGraph) {
  std::mt19937_64 rng(5);
  const TopoGraph g = lattice(10, 1.7, 0.25, &rng);
  const CostMap m = open_map();
  const GridLegPlanner grid(m, {}, {}, true);
  const RouteGraph rg(g, grid);
  const EdgeIndex index(rg);
  // Plain Dijkstra from a node over the raw edges.
  const int n = static_cast<int>(g.nodes.size());
  std::vector<std::vector<std::pair<int, double>>> adj(n);
  for (const auto& e : g.edges) {
    const double w = (g.nodes[e.a] - g.nodes[e.b]).norm();
    adj[e.a].push_back({e.b, w});
    adj[e.b].push_back({e.a, w});
  }
  auto dijkstra = [&](int s) {
    std::vector<double> d(n, std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
    d[s] = 0.0;
    pq.push({0.0, s});
    while (!pq.empty()) {
      const auto [du, u] = pq.top();
      pq.pop();
      if (du > d[u]) continue;
      for (const auto& [v, w] : adj[u]) {
        if (du + w < d[v]) pq.push({d[v] = du + w, v});
      }
    }
    return d;
  };
  std::uniform_int_distribution<int> pick(0, n - 1);
  int compared = 0;
  for (int q = 0; q < 200; ++q) {
    const int s = pick(rng), t = pick(rng);
    const auto from = index.snap(g.nodes[s], 0.01), to = index.snap(g.nodes[t], 0.01);
    if (from.empty() || to.empty()) continue;  // an isolated node: no edge to snap to
    const double want = dijkstra(s)[t];
    Polyline2D route;
    std::size_t ti = 0;
    const bool found = shortest_route(rg, from, to, &route, &ti);
    EXPECT_EQ(found, std::isfinite(want)) << s << " → " << t;
    if (found && std::isfinite(want)) {
      EXPECT_NEAR(polyline_length(route), want, 1e-9) << s << " → " << t;
      EXPECT_LT((route.front() - g.nodes[s]).norm(), 1e-9);
      EXPECT_LT((route.back() - g.nodes[t]).norm(), 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}


/// A 12 m × 9 m map at 0.05 m with random lethal disks, unknown patches and a cost gradient.
CostMap cluttered_map(std::mt19937_64* rng) {
  GridGeometry g;
  g.width = 240;
  g.height = 180;
  g.resolution_m = 0.05;
  g.origin_x_m = -1.3;
  g.origin_y_m = 0.7;
  CostMap m(g, cost::kFree);
  std::uniform_real_distribution<double> x(g.origin_x_m, g.origin_x_m + 12.0);
  std::uniform_real_distribution<double> y(g.origin_y_m, g.origin_y_m + 9.0);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector2d c(x(*rng), y(*rng));
    const std::uint8_t v = k % 4 == 0 ? cost::kUnknown : (k % 4 == 1 ? 200 : cost::kLethal);
    fill(&m, c.x() - 0.2, c.y() - 0.15, c.x() + 0.2, c.y() + 0.15, v);
  }
  return m;
}

TEST(ClearanceField, IsTheChessboardDistanceToTheNearestObstacleOrBorder) {
  std::mt19937_64 rng(11);
  const CostMap m = cluttered_map(&rng);
  const GridGeometry& g = m.geometry;
  for (const ObstacleModel model : {ObstacleModel{}, ObstacleModel{cost::kInscribed, true},
                                    ObstacleModel{150, false}}) {
    const ClearanceField field(m, model);
    std::uniform_int_distribution<int> col(0, g.width - 1), row(0, g.height - 1);
    for (int k = 0; k < 300; ++k) {
      const int c = col(rng), r = row(rng);
      // Brute force: the nearest blocked cell, the border counting as blocked just outside.
      int best = std::min({c + 1, r + 1, g.width - c, g.height - r});
      for (int rr = 0; rr < g.height; ++rr) {
        for (int cc = 0; cc < g.width; ++cc) {
          if (!model.blocks(m.at(cc, rr))) continue;
          best = std::min(best, std::max(std::abs(cc - c), std::abs(rr - r)));
        }
      }
      ASSERT_EQ(field.at(c, r), std::min<int>(best, ClearanceField::kCap)) << c << ", " << r;
    }
  }
}

TEST(ClearanceField, SegmentsAreFreeExactlyWhenTheWalkSaysSo) {
  std::mt19937_64 rng(12);
  const CostMap m = cluttered_map(&rng);
  const ClearanceField field(m, ObstacleModel{});
  std::uniform_real_distribution<double> x(-2.0, 11.5), y(0.0, 10.5), d(-0.3, 0.3);
  int free = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d a(x(rng), y(rng));
    const Eigen::Vector2d b = k % 3 == 0 ? Eigen::Vector2d(x(rng), y(rng))
                                         : Eigen::Vector2d(a + Eigen::Vector2d(d(rng), d(rng)));
    const bool expect = segment_is_free(m, a, b, ObstacleModel{});
    ASSERT_EQ(field.segment_free(m, a, b), expect) << a.transpose() << " → " << b.transpose();
    free += expect;
  }
  EXPECT_GT(free, 5000);  // both outcomes are exercised
  EXPECT_LT(free, 19000);
}

/// find_cusps by its definition: from each step k, every later step m within 0.5 m of the pose
/// after k, its turn from k by atan2 (beyond 135°, or beyond 90° from one step to the next).
std::vector<Eigen::Vector2d> cusps_by_definition(const std::vector<Pose2D>& poses) {
  auto at = [&](std::size_t i) { return Eigen::Vector2d(poses[i].x, poses[i].y); };
  auto dir = [&](std::size_t k) {
    return std::atan2(poses[k + 1].y - poses[k].y, poses[k + 1].x - poses[k].x);
  };
  std::vector<Eigen::Vector2d> out;
  std::size_t k = 0;
  while (k + 2 < poses.size()) {
    std::size_t hit = 0;
    for (std::size_t m = k + 1; m + 1 < poses.size(); ++m) {
      if ((at(m) - at(k + 1)).squaredNorm() > 0.25) break;
      double turn = std::abs(dir(m) - dir(k));
      if (turn > M_PI) turn = 2.0 * M_PI - turn;
      if (turn > 0.75 * M_PI || (m == k + 1 && turn > 0.5 * M_PI)) {
        hit = m;
        break;
      }
    }
    if (hit == 0) {
      ++k;
      continue;
    }
    out.push_back(at(hit));
    k = hit;
    while (k + 2 < poses.size() && (at(k) - out.back()).norm() <= 0.5) ++k;
  }
  return out;
}

TEST(FindCusps, SameAsItsDefinitionOnStraightsTurnsLoopsAndReversals) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int with_cusps = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Pieces of straights, arcs of random radius (tight ones curl within the window), sharp
    // kinks, reversals and repeated poses, 0.05 m steps.
    std::vector<Pose2D> poses{{0.0, 0.0, 0.0}};
    double yaw = 2.0 * M_PI * u(rng);
    for (int piece = 0; piece < 12; ++piece) {
      const double kind = u(rng);
      const int steps = 1 + static_cast<int>(60 * u(rng));
      // Curvature up to 1 / 0.15 m: the tightest arcs curl back within the 0.5 m window.
      const double curve = kind >= 0.4 && kind < 0.8 ? (u(rng) - 0.5) * 2.0 / 0.15 : 0.0;
      if (kind >= 0.8 && kind < 0.9) yaw += M_PI * (0.4 + 0.6 * u(rng));  // a kink or reversal
      for (int i = 0; i < steps; ++i) {
        yaw += curve * 0.05;
        const Pose2D& p = poses.back();
        const double step = kind >= 0.9 && i % 7 == 0 ? 0.0 : 0.05;  // a repeated pose now and then
        poses.push_back({p.x + step * std::cos(yaw), p.y + step * std::sin(yaw), yaw});
      }
    }
    const auto fast = find_cusps(poses);
    const auto reference = cusps_by_definition(poses);
    ASSERT_EQ(fast.size(), reference.size()) << "trial " << trial;
    for (std::size_t i = 0; i < fast.size(); ++i) EXPECT_EQ(fast[i], reference[i]);
    with_cusps += !reference.empty();
  }
  EXPECT_GT(with_cusps, 100);
  EXPECT_LT(with_cusps, 300);
}

TEST(Smoothing, TheClearanceFieldGivesTheSamePosesAsTheWalk) {
  std::mt19937_64 rng(13);
  const CostMap m = cluttered_map(&rng);
  const ClearanceField field(m, ObstacleModel{});
  std::uniform_real_distribution<double> x(0.0, 10.0), y(1.5, 9.0);
  int repaired = 0;
  for (int k = 0; k < 60; ++k) {
    Polyline2D route{{x(rng), y(rng)}};
    for (int j = 0; j < 4; ++j) route.emplace_back(x(rng), y(rng));
    SmoothingReport ra, rb;
    const auto a = smooth_path(route, m, {}, {}, &ra);
    const auto b = smooth_path(route, m, {}, {}, &rb, &field);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].x, b[i].x);
      ASSERT_EQ(a[i].y, b[i].y);
      ASSERT_EQ(a[i].yaw_rad, b[i].yaw_rad);
    }
    EXPECT_EQ(ra.repair_iterations, rb.repair_iterations);
    EXPECT_EQ(ra.local_fallbacks, rb.local_fallbacks);
    EXPECT_EQ(ra.safe, rb.safe);
    repaired += ra.repair_iterations > 0;
  }
  EXPECT_GT(repaired, 5);  // the random routes run through the clutter
}

TEST(Smoothing, StraightRunsLieOnClearLinesAndFindCuspsAgreesWithAndWithoutThem) {
  std::mt19937_64 rng(17);
  const CostMap m = cluttered_map(&rng);
  const ClearanceField field(m, ObstacleModel{});
  std::uniform_real_distribution<double> x(0.0, 10.0), y(1.5, 9.0);
  std::vector<StraightRun> runs{{7, 9}};  // (cleared by smooth_path)
  std::size_t in_runs = 0, poses_total = 0;
  int repaired = 0;
  for (int k = 0; k < 200; ++k) {
    Polyline2D route{{x(rng), y(rng)}};
    for (int j = 0; j < 3; ++j) route.emplace_back(x(rng), y(rng));
    SmoothingReport ra, rb;
    const auto a = smooth_path(route, m, {}, {}, &ra, &field);
    const auto b = smooth_path(route, m, {}, {}, &rb, &field, &runs);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].x, b[i].x);
      ASSERT_EQ(a[i].y, b[i].y);
      ASSERT_EQ(a[i].yaw_rad, b[i].yaw_rad);
    }
    repaired += ra.repair_iterations > 0;
    if (rb.local_fallbacks > 0) {
      EXPECT_TRUE(runs.empty());
    }
    std::size_t prev_last = 0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const StraightRun& run = runs[r];
      ASSERT_LT(run.first, run.last);
      ASSERT_LT(run.last, b.size());
      if (r > 0) {
        ASSERT_GT(run.first, prev_last) << "runs in order, disjoint";
      }
      prev_last = run.last;
      const Eigen::Vector2d p0(b[run.first].x, b[run.first].y), p1(b[run.last].x, b[run.last].y);
      const Eigen::Vector2d u = (p1 - p0).normalized();
      for (std::size_t i = run.first; i <= run.last; ++i) {
        const Eigen::Vector2d p(b[i].x, b[i].y);
        EXPECT_LT(std::abs(cross2(u, p - p0)), 1e-9) << "on the run's line";
        if (i > run.first) {
          const Eigen::Vector2d q(b[i - 1].x, b[i - 1].y);
          EXPECT_GT((p - q).dot(u), 0.0) << "in order along it";
          EXPECT_TRUE(segment_is_free(m, q, p, ObstacleModel{})) << "clear of obstacles";
        }
        if (i > run.first + 1 && i < run.last) {
          EXPECT_EQ(b[i].yaw_rad, b[run.first + 1].yaw_rad);
        }
      }
      in_runs += run.last - run.first + 1;
    }
    poses_total += b.size();
    double with = 0.0, without = 0.0;
    const auto cusps_with = find_cusps(b, runs, &with);
    const auto cusps_without = find_cusps(b, &without);
    EXPECT_EQ(with, without);
    ASSERT_EQ(cusps_with.size(), cusps_without.size());
    for (std::size_t i = 0; i < cusps_with.size(); ++i) EXPECT_EQ(cusps_with[i], cusps_without[i]);
  }
  EXPECT_GT(repaired, 5);               // some routes run through the clutter
  EXPECT_GT(in_runs * 25, poses_total);  // and straights were found (6 % of the poses here)
}

TEST(Smoothing, ARouteGivenEveryFewDecimetresGivesThePosesOfItsCorners) {
  // The graph hands the smoother its corridors as chains of collinear points: the smoother
  // drops them before Douglas-Peucker, and the path is the one of the corners alone.
  GridGeometry g;
  g.width = g.height = 400;
  g.resolution_m = 0.05;
  const CostMap m(g, cost::kFree);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> xy(1.0, 19.0), gap(0.1, 0.4);
  for (int k = 0; k < 100; ++k) {
    Polyline2D corners{{xy(rng), xy(rng)}}, dense{corners[0]};
    for (int j = 0; j < 4; ++j) {
      corners.emplace_back(xy(rng), xy(rng));
      const Eigen::Vector2d a = corners[corners.size() - 2], b = corners.back();
      const double len = (b - a).norm();
      for (double s = gap(rng); s < len; s += gap(rng)) dense.push_back(a + (s / len) * (b - a));
      dense.push_back(b);
    }
    const auto from_corners = smooth_path(corners, m);
    const auto from_dense = smooth_path(dense, m);
    ASSERT_EQ(from_corners.size(), from_dense.size()) << "route " << k;
    for (std::size_t i = 0; i < from_corners.size(); ++i) {
      ASSERT_EQ(from_corners[i].x, from_dense[i].x) << "route " << k << ", pose " << i;
      ASSERT_EQ(from_corners[i].y, from_dense[i].y);
      ASSERT_EQ(from_corners[i].yaw_rad, from_dense[i].yaw_rad);
    }
  }
}

}  // namespace
}  // namespace agronav
