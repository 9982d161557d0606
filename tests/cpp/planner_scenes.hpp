// SPDX-License-Identifier: Apache-2.0
// Hand-built orchard maps for the planner tests: trunk disks drawn into an occupancy grid, a
// linear cost computed here, and a corridor graph constructed here, with the ground truth.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "agronav/core/grid_search.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/planning/planner.hpp"

namespace agronav::test {

struct BlockScene {
  int rows = 5;
  int trees = 16;
  double row_spacing = 4.0;
  double tree_spacing = 2.5;
  double heading = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double density = 1.0;
  double noise = 0.0;
  double headland = 2.0;  ///< corridor graph extends this far beyond the rows' ends [m]
};

struct SceneTruth {
  std::vector<Eigen::Vector2d> trees;
  std::vector<double> radii;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> rows;       // true tree lines
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> corridors;  // centerlines
  std::vector<double> spacing;
};

inline Eigen::Vector2d block_point(const BlockScene& b, double along, double across) {
  const Eigen::Vector2d u(std::cos(b.heading), std::sin(b.heading));
  const Eigen::Vector2d v(-u.y(), u.x());
  return b.origin + along * u + across * v;
}

/// Adds one block's trees, truth and corridor graph (nodes every 0.2 m, lateral connectors at
/// both ends between adjacent corridors).
inline void add_block(const BlockScene& b, std::mt19937& rng, SceneTruth* truth, TopoGraph* g) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double len = (b.trees - 1) * b.tree_spacing;
  for (int r = 0; r < b.rows; ++r) {
    truth->rows.push_back(
        {block_point(b, 0, r * b.row_spacing), block_point(b, len, r * b.row_spacing)});
    for (int t = 0; t < b.trees; ++t) {
      if (u01(rng) >= b.density) continue;
      truth->trees.push_back(block_point(b, t * b.tree_spacing + b.noise * n01(rng),
                                         r * b.row_spacing + b.noise * n01(rng)));
      truth->radii.push_back(0.08 + 0.04 * u01(rng));
    }
  }
  const double step = 0.2;
  const int n_along = static_cast<int>(std::round((len + 2 * b.headland) / step));
  std::vector<int> first(b.rows - 1), last(b.rows - 1);
  for (int c = 0; c + 1 < b.rows; ++c) {
    const double across = (c + 0.5) * b.row_spacing;
    truth->corridors.push_back({block_point(b, 0, across), block_point(b, len, across)});
    truth->spacing.push_back(b.row_spacing);
    Corridor cor;
    cor.row_a = c;
    cor.row_b = c + 1;
    cor.spacing_m = b.row_spacing;
    for (int k = 0; k <= n_along; ++k) {
      const int id = static_cast<int>(g->nodes.size());
      g->nodes.push_back(block_point(b, -b.headland + k * step, across));
      g->node_corridor.push_back(static_cast<int>(g->corridors.size()));
      cor.nodes.push_back(id);
      if (k > 0) g->edges.push_back({id - 1, id, step, false});
    }
    cor.centerline = {g->nodes[cor.nodes.front()], g->nodes[cor.nodes.back()]};
    first[c] = cor.nodes.front();
    last[c] = cor.nodes.back();
    g->corridors.push_back(cor);
  }
  auto lateral = [&](int a, int bnode) {
    const Eigen::Vector2d pa = g->nodes[a], pb = g->nodes[bnode];
    const int n = static_cast<int>(std::ceil((pb - pa).norm() / step));
    int prev = a;
    for (int k = 1; k <= n; ++k) {
      int id = bnode;
      if (k < n) {
        id = static_cast<int>(g->nodes.size());
        g->nodes.push_back(pa + (pb - pa) * (static_cast<double>(k) / n));
        g->node_corridor.push_back(-1);
      }
      g->edges.push_back({prev, id, (g->nodes[id] - g->nodes[prev]).norm(), true});
      prev = id;
    }
  };
  for (int c = 0; c + 2 < b.rows; ++c) {
    lateral(first[c], first[c + 1]);
    lateral(last[c], last[c + 1]);
  }
}

/// Occupancy (trunk disks) and the linear cost of the trunks (254 inside, 254·(1 − d/d_max)
/// beyond, capped at 252, 0 from d_max on).
inline void rasterize(const SceneTruth& truth, double margin, double d_max, OrchardMap* map) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (const auto& t : truth.trees) {
    lo = lo.cwiseMin(t);
    hi = hi.cwiseMax(t);
  }
  for (const auto& n : map->graph.nodes) {
    lo = lo.cwiseMin(n);
    hi = hi.cwiseMax(n);
  }
  GridGeometry geo;
  geo.resolution_m = 0.05;
  geo.origin_x_m = std::floor(lo.x() - margin);
  geo.origin_y_m = std::floor(lo.y() - margin);
  geo.width = static_cast<int>(std::ceil((hi.x() + margin - geo.origin_x_m) / geo.resolution_m));
  geo.height = static_cast<int>(std::ceil((hi.y() + margin - geo.origin_y_m) / geo.resolution_m));
  map->occupancy = OccupancyGrid(geo, occupancy::kFree);
  map->cost = CostMap(geo, cost::kFree);
  std::vector<double> dist(geo.size(), 1e9);
  for (std::size_t i = 0; i < truth.trees.size(); ++i) {
    const Eigen::Vector2d t = truth.trees[i];
    const double reach = truth.radii[i] + d_max + geo.resolution_m;
    const int c0 = static_cast<int>((t.x() - reach - geo.origin_x_m) / geo.resolution_m);
    const int r0 = static_cast<int>((t.y() - reach - geo.origin_y_m) / geo.resolution_m);
    const int n = static_cast<int>(2 * reach / geo.resolution_m) + 2;
    for (int r = r0; r < r0 + n; ++r) {
      for (int c = c0; c < c0 + n; ++c) {
        if (!geo.in_bounds(c, r)) continue;
        const double d = (geo.cell_center(c, r) - t).norm() - truth.radii[i];
        double& cur = dist[geo.index(c, r)];
        cur = std::min(cur, d);
      }
    }
  }
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const double d = dist[i];
    if (d <= 0.0) {
      map->occupancy.data[i] = occupancy::kOccupied;
      map->cost.data[i] = cost::kLethal;
    } else if (d < d_max) {
      map->cost.data[i] = static_cast<std::uint8_t>(std::min(252.0, 254.0 * (1.0 - d / d_max)));
    }
  }
  map->trunks.clear();
  for (std::size_t i = 0; i < truth.trees.size(); ++i) {
    map->trunks.push_back({truth.trees[i], truth.radii[i], 50});
  }
}

struct Scene {
  std::shared_ptr<OrchardMap> map;
  SceneTruth truth;
};

/// margin_m: free map around the trees and the graph [m].
inline Scene make_scene(const std::vector<BlockScene>& blocks, unsigned seed = 1,
                        double margin_m = 8.0) {
  Scene s;
  s.map = std::make_shared<OrchardMap>();
  std::mt19937 rng(seed);
  for (const auto& b : blocks) add_block(b, rng, &s.truth, &s.map->graph);
  rasterize(s.truth, margin_m, 1.0, s.map.get());
  return s;
}

/// The same with the true tree-row lines as the map's rows (a built map always has them; the
/// planner draws them in as walls).
inline Scene make_scene_with_rows(const std::vector<BlockScene>& blocks, unsigned seed = 1,
                                  double margin_m = 8.0) {
  Scene s = make_scene(blocks, seed, margin_m);
  for (const auto& [a, b] : s.truth.rows) s.map->rows.push_back({{a, b}, {}});
  return s;
}

/// A serpentine over corridors [first, first + count) of a block: two via points per corridor
/// choose it and its direction; start and goal in the headlands beyond the first and last
/// corridor's ends.
struct Route {
  Pose2D start, goal;
  std::vector<Eigen::Vector2d> via;
  std::vector<int> corridors;  // indices into truth.corridors
};

inline Route serpentine(const BlockScene& b, int corridor_offset, int first, int count) {
  Route r;
  const double len = (b.trees - 1) * b.tree_spacing;
  for (int k = 0; k < count; ++k) {
    const int c = first + k;
    const double across = (c + 0.5) * b.row_spacing;
    const bool forward = k % 2 == 0;
    const double a0 = forward ? 0.2 * len : 0.8 * len, a1 = forward ? 0.8 * len : 0.2 * len;
    r.via.push_back(block_point(b, a0, across + 0.3));
    r.via.push_back(block_point(b, a1, across - 0.2));
    r.corridors.push_back(corridor_offset + c);
  }
  const Eigen::Vector2d s = block_point(b, -3.5, (first + 0.5) * b.row_spacing - 0.6);
  const bool last_forward = count % 2 == 1;
  const Eigen::Vector2d g =
      block_point(b, last_forward ? len + 3.5 : -3.5, (first + count - 0.5) * b.row_spacing + 0.5);
  r.start = {s.x(), s.y(), b.heading};
  r.goal = {g.x(), g.y(), last_forward ? b.heading : b.heading + M_PI};  // along the travel
  return r;
}

inline double point_polyline_distance(const Eigen::Vector2d& q, const std::vector<Pose2D>& path,
                                      std::size_t* nearest = nullptr) {
  double best = 1e18;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a(path[i].x, path[i].y), b(path[i + 1].x, path[i + 1].y);
    const Eigen::Vector2d d = b - a;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0 ? std::clamp((q - a).dot(d) / l2, 0.0, 1.0) : 0.0;
    const double dist = (q - (a + t * d)).norm();
    if (dist < best) {
      best = dist;
      if (nearest) *nearest = t < 0.5 ? i : i + 1;
    }
  }
  return best;
}

inline bool segments_cross(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                           const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  const double d1 = cross(q2 - q1, p1 - q1), d2 = cross(q2 - q1, p2 - q1);
  const double d3 = cross(p2 - p1, q1 - p1), d4 = cross(p2 - p1, q2 - p1);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

/// The paper's metric: 11 reference points per traversed corridor centerline, distance to the
/// path; clearance there from the nearest path point to the nearest trunk surface.
struct RowMetrics {
  double mean_error = 0.0;
  double max_error = 0.0;
  double min_clearance = 1e18;
  int crossings = 0;
};

inline RowMetrics row_metrics(const SceneTruth& truth, const std::vector<int>& corridors,
                              const std::vector<Pose2D>& path) {
  RowMetrics m;
  int n = 0;
  for (const int c : corridors) {
    const auto [a, b] = truth.corridors[c];
    for (int k = 0; k <= 10; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (k / 10.0);
      std::size_t near = 0;
      const double e = point_polyline_distance(q, path, &near);
      m.mean_error += e;
      m.max_error = std::max(m.max_error, e);
      ++n;
      const Eigen::Vector2d p(path[near].x, path[near].y);
      for (std::size_t t = 0; t < truth.trees.size(); ++t) {
        m.min_clearance = std::min(m.min_clearance, (p - truth.trees[t]).norm() - truth.radii[t]);
      }
    }
  }
  m.mean_error /= std::max(n, 1);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d p1(path[i].x, path[i].y), p2(path[i + 1].x, path[i + 1].y);
    for (const auto& [r1, r2] : truth.rows) m.crossings += segments_cross(p1, p2, r1, r2) ? 1 : 0;
  }
  return m;
}

/// The path starts within 1 cm of the start and ends within 1 cm of the goal.
inline void expect_endpoints(const PlanResult& r, const Pose2D& start, const Pose2D& goal) {
  ASSERT_GE(r.poses.size(), 2u);
  EXPECT_LT(std::hypot(r.poses.front().x - start.x, r.poses.front().y - start.y), 0.01);
  EXPECT_LT(std::hypot(r.poses.back().x - goal.x, r.poses.back().y - goal.y), 0.01);
}

}  // namespace agronav::test
