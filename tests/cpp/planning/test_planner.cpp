// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "agronav/core/geometry.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/planning/planner.hpp"
#include "agronav/planning/smoothing.hpp"
#include "planner_scenes.hpp"

namespace agronav {
namespace {

using test::BlockScene;
using test::Route;
using test::Scene;
using test::expect_endpoints;

void expect_uniform_spacing(const PlanResult& r, double step) {
  for (std::size_t i = 1; i < r.poses.size(); ++i) {
    const double d = std::hypot(r.poses[i].x - r.poses[i - 1].x, r.poses[i].y - r.poses[i - 1].y);
    EXPECT_LE(d, step + 1e-6) << "pose " << i;
    if (i + 1 < r.poses.size()) {
      // Poses are spaced by arc length: in the tight S that brings the path onto a goal pose
      // beside the corridor's axis along the goal's yaw, a chord is a little shorter.
      EXPECT_GE(d, step * 0.85) << "pose " << i;
    }
  }
}

/// Yaw must follow the direction of travel.
void expect_yaw_from_tangent(const PlanResult& r) {
  for (std::size_t i = 1; i + 1 < r.poses.size(); ++i) {
    const double dx = r.poses[i + 1].x - r.poses[i - 1].x, dy = r.poses[i + 1].y - r.poses[i - 1].y;
    const double diff = std::remainder(std::atan2(dy, dx) - r.poses[i].yaw_rad, 2 * M_PI);
    ASSERT_LT(std::abs(diff), 1e-6) << "pose " << i;
  }
}

struct SceneCase {
  const char* name;
  BlockScene block;
};

class SerpentineTest : public ::testing::TestWithParam<SceneCase> {};

TEST_P(SerpentineTest, RowCenteredSafeAndExactAtTheEnds) {
  const BlockScene b = GetParam().block;
  const Scene scene = test::make_scene({b}, 3);
  const Planner planner(scene.map);
  for (int first = 0; first + 3 <= b.rows - 1; ++first) {
    const Route route = test::serpentine(b, 0, first, 3);
    const PlanResult r = planner.plan(route.start, route.goal, route.via);
    ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
    EXPECT_TRUE(r.fallback_legs.empty()) << r.message;
    expect_endpoints(r, route.start, route.goal);
    expect_uniform_spacing(r, 0.05);
    expect_yaw_from_tangent(r);
    EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
    const auto m = test::row_metrics(scene.truth, route.corridors, r.poses);
    EXPECT_LE(m.mean_error, 0.05);
    EXPECT_LE(m.max_error, 0.20);
    EXPECT_GE(m.min_clearance, b.row_spacing / 2 - 0.25);
    EXPECT_EQ(m.crossings, 0);
    // Length: three corridors plus two headland turns, no detours.
    const double corridor = (b.trees - 1) * b.tree_spacing;
    EXPECT_GT(r.length_m, 3 * corridor);
    EXPECT_LT(r.length_m, 3 * corridor + 4 * b.headland + 2 * b.row_spacing + 12.0);
  }
}

BlockScene dense() { return BlockScene{}; }
BlockScene sparse() {
  BlockScene b;
  b.density = 0.7;
  return b;
}
BlockScene rotated() {
  BlockScene b;
  b.heading = 0.61;
  b.row_spacing = 3.5;
  b.tree_spacing = 1.8;
  b.trees = 20;
  b.noise = 0.04;
  b.origin = {12.3, -7.9};
  return b;
}

INSTANTIATE_TEST_SUITE_P(Blocks, SerpentineTest,
                         ::testing::Values(SceneCase{"dense", dense()},
                                           SceneCase{"sparse", sparse()},
                                           SceneCase{"rotated", rotated()}),
                         [](const ::testing::TestParamInfo<SceneCase>& p) {
                           return std::string(p.param.name);
                         });

class StatusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::make_scene({b_});
    // An enclosure of lethal cells around a free spot in the headland.
    const GridGeometry& g = scene_.map->cost.geometry;
    const auto c = g.world_to_cell(enclosed_.x(), enclosed_.y());
    for (int dr = -6; dr <= 6; ++dr) {
      for (int dc = -6; dc <= 6; ++dc) {
        if (std::max(std::abs(dr), std::abs(dc)) >= 5) {
          scene_.map->cost.at(c->x() + dc, c->y() + dr) = cost::kLethal;
        }
      }
    }
    planner_ = std::make_unique<Planner>(scene_.map);
    route_ = test::serpentine(b_, 0, 0, 2);
  }
  BlockScene b_;
  Scene scene_;
  Eigen::Vector2d enclosed_{-5.0, -4.0};
  std::unique_ptr<Planner> planner_;
  Route route_;
};

TEST_F(StatusTest, EachStatusFromItsSituation) {
  const Pose2D outside{-100.0, 3.0, 0.0};
  const Eigen::Vector2d trunk = scene_.truth.trees[3];
  const Pose2D on_trunk{trunk.x(), trunk.y(), 0.0};
  const Pose2D in_ring{enclosed_.x(), enclosed_.y(), 0.0};

  EXPECT_EQ(planner_->plan(route_.start, route_.goal, route_.via).status, PlanStatus::kOk);
  EXPECT_EQ(planner_->plan(outside, route_.goal).status, PlanStatus::kStartOutsideMap);
  EXPECT_EQ(planner_->plan(route_.start, outside).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(planner_->plan(on_trunk, route_.goal).status, PlanStatus::kStartOccupied);
  EXPECT_EQ(planner_->plan(route_.start, on_trunk).status, PlanStatus::kGoalOccupied);
  auto via = route_.via;
  via.push_back({-100.0, 0.0});
  PlanResult r = planner_->plan(route_.start, route_.goal, via);
  EXPECT_EQ(r.status, PlanStatus::kInvalidVia);
  EXPECT_NE(r.message.find("via[4]"), std::string::npos) << r.message;
  via.back() = trunk;
  EXPECT_EQ(planner_->plan(route_.start, route_.goal, via).status, PlanStatus::kInvalidVia);
  r = planner_->plan(route_.start, in_ring, route_.via);
  EXPECT_EQ(r.status, PlanStatus::kNoValidPath);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.poses.empty());
  // A start on an unknown (unseen) cell is accepted, with a warning that says so.
  const Eigen::Vector2d p(-6.0, 10.0);
  const auto cell = scene_.map->cost.geometry.world_to_cell(p.x(), p.y());
  auto map2 = std::make_shared<OrchardMap>(*scene_.map);
  map2->cost.at(cell->x(), cell->y()) = cost::kUnknown;
  const Planner strict(map2);
  r = strict.plan({p.x(), p.y(), 0.0}, route_.goal);
  EXPECT_EQ(r.status, PlanStatus::kOk) << r.message;
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("unknown"), std::string::npos) << r.warnings.front();
}

TEST_F(StatusTest, BadInputThrowsNamingTheInput) {
  const double nan = std::nan("");
  try {
    planner_->plan({nan, 0.0, 0.0}, route_.goal);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("start"), std::string::npos);
  }
  EXPECT_THROW(planner_->plan(route_.start, route_.goal, {{0.0, nan}}), std::invalid_argument);
  PlannerConfig bad;
  bad.smoothing.resample_step_m = 0.0;
  try {
    Planner p(scene_.map, bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resample_step_m"), std::string::npos);
  }
  EXPECT_THROW(Planner(nullptr), std::invalid_argument);
  // A graph node that is not finite is a bad graph, not a blocked edge.
  auto bad_graph = std::make_shared<OrchardMap>(*scene_.map);
  ASSERT_FALSE(bad_graph->graph.nodes.empty());
  bad_graph->graph.nodes[0].x() = nan;
  try {
    Planner p(bad_graph);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("graph node 0"), std::string::npos) << e.what();
  }
  // An edge from a node to itself is named as such (it names nodes that do exist).
  auto loop_graph = std::make_shared<OrchardMap>(*scene_.map);
  ASSERT_FALSE(loop_graph->graph.edges.empty());
  loop_graph->graph.edges[0].b = loop_graph->graph.edges[0].a;
  try {
    Planner p(loop_graph);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("to itself"), std::string::npos) << e.what();
  }
}

TEST_F(StatusTest, ACostMapChangedAfterConstructionIsRefusedNotReadOutOfBounds) {
  auto map = std::make_shared<OrchardMap>(*scene_.map);
  const Planner planner(map);
  ASSERT_TRUE(planner.plan(route_.start, route_.goal, route_.via).ok());
  // Grown geometry over the same cells: world_to_cell would accept points beyond the data.
  map->cost.geometry.width *= 2;
  EXPECT_THROW(planner.plan(route_.start, route_.goal, route_.via), std::logic_error);
  map->cost.geometry.width /= 2;
  map->cost.data.pop_back();
  EXPECT_THROW(planner.plan(route_.start, route_.goal, route_.via), std::logic_error);
}

TEST(Planner, CrossBlockLegAndFarViaFallBackToTheGridAndAreFlagged) {
  BlockScene a;
  a.rows = 4;
  a.trees = 10;
  BlockScene b = a;
  b.origin = {45.0, 6.0};
  b.heading = 0.3;
  const Scene scene = test::make_scene({a, b});
  const Planner planner(scene.map);
  Route ra = test::serpentine(a, 0, 0, 1);
  Route rb = test::serpentine(b, 3, 1, 1);
  // Leave block A at the far end of its corridor and enter block B at the near end of its one.
  const double len = (a.trees - 1) * a.tree_spacing;
  ra.via.back() = test::block_point(a, len + 1.0, 0.5 * a.row_spacing);
  rb.via.front() = test::block_point(b, -1.0, 1.5 * b.row_spacing);
  std::vector<Eigen::Vector2d> via = ra.via;
  via.insert(via.end(), rb.via.begin(), rb.via.end());
  PlanResult r = planner.plan(ra.start, rb.goal, via);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.fallback_legs, std::vector<int>{2});  // via[1] (block A) → via[2] (block B)
  EXPECT_NE(r.message.find("cost map"), std::string::npos) << r.message;
  expect_endpoints(r, ra.start, rb.goal);
  EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
  std::vector<int> corridors = ra.corridors;
  corridors.insert(corridors.end(), rb.corridors.begin(), rb.corridors.end());
  const auto m = test::row_metrics(scene.truth, corridors, r.poses);
  EXPECT_LE(m.mean_error, 0.05);
  EXPECT_LE(m.max_error, 0.20);
  EXPECT_EQ(m.crossings, 0);

  // A via point far from every corridor: the legs to and from it are grid legs.
  const Eigen::Vector2d far(20.0, 30.0);
  ASSERT_TRUE(scene.map->cost.geometry.world_to_cell(far.x(), far.y()).has_value());
  r = planner.plan(ra.start, ra.goal, {ra.via[0], far, ra.via[1]});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.fallback_legs, (std::vector<int>{1, 2}));
  // The path turns back at the via point; smoothing rounds that turn by about a quarter of the
  // control spacing.
  EXPECT_LT(test::point_polyline_distance(far, r.poses),
            0.3 * PlannerConfig{}.smoothing.control_spacing_m + 0.05);
  EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
}

TEST(Planner, EdgesThroughObstaclesAreNotUsed) {
  BlockScene b;
  b.rows = 3;
  b.trees = 10;
  Scene scene = test::make_scene({b});
  // A post in the middle of corridor 0, on the centerline.
  const Eigen::Vector2d post = test::block_point(b, 11.0, 2.0);
  scene.truth.trees.push_back(post);
  scene.truth.radii.push_back(0.15);
  test::rasterize(scene.truth, 8.0, 1.0, scene.map.get());
  const Planner planner(scene.map);
  EXPECT_GT(planner.blocked_edges(), 0u);
  const Pose2D s{test::block_point(b, 2.0, 2.0).x(), test::block_point(b, 2.0, 2.0).y(), 0.0};
  const Pose2D g{test::block_point(b, 20.0, 2.0).x(), test::block_point(b, 20.0, 2.0).y(), 0.0};
  const PlanResult r = planner.plan(s, g);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
  expect_endpoints(r, s, g);
}

TEST(Planner, WithoutAGraphEveryLegIsAGridLeg) {
  BlockScene b;
  b.rows = 3;
  b.trees = 8;
  Scene scene = test::make_scene({b});
  scene.map->graph = TopoGraph{};
  const Planner planner(scene.map);
  EXPECT_EQ(planner.usable_edges(), 0u);
  const Route route = test::serpentine(b, 0, 0, 1);
  const PlanResult r = planner.plan(route.start, route.goal, route.via);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.fallback_legs, (std::vector<int>{0, 1, 2}));
  expect_endpoints(r, route.start, route.goal);
  EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
}

TEST(Planner, IsolatedHolesOnTheCenterlineAreBridged) {
  // Single unknown or lethal cells on a corridor's centerline (holes in the ground data, a
  // stray return): the edges there are left out and bridged; the path goes around, never over.
  BlockScene b;
  b.rows = 3;
  b.trees = 12;
  Scene scene = test::make_scene({b});
  const GridGeometry& g = scene.map->cost.geometry;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(1.0, 26.0), uy(-0.12, 0.12), u(-0.3, 0.3);
  for (int k = 0; k < 60; ++k) {
    const auto c = g.world_to_cell(ux(rng), (k % 2 == 0 ? 2.0 : 6.0) + uy(rng));
    scene.map->cost.at(c->x(), c->y()) = (k % 3 == 0) ? cost::kLethal : cost::kUnknown;
  }
  const Planner planner(scene.map);
  EXPECT_GT(planner.blocked_edges(), 0u);
  for (int q = 0; q < 20; ++q) {
    Route route = test::serpentine(b, 0, 0, 2);
    for (auto& v : route.via) v.y() += u(rng);
    const PlanResult r = planner.plan(route.start, route.goal, route.via);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost)) << "query " << q;
    const auto m = test::row_metrics(scene.truth, route.corridors, r.poses);
    EXPECT_LE(m.mean_error, 0.05);
    EXPECT_LE(m.max_error, 0.20);
  }
}

TEST(Smoothing, RepairsWhereTheCurveWouldCutIntoAnObstacle) {
  // An L-shaped route around the corner of a wall; the B-spline cuts the corner towards it.
  GridGeometry geo;
  geo.width = geo.height = 200;
  geo.resolution_m = 0.05;
  CostMap cost(geo, 0);
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 200; ++c) {
      const Eigen::Vector2d p = geo.cell_center(c, r);
      if (p.x() < 4.8 && p.y() > 5.2)
        cost.at(c, r) = cost::kLethal;  // the wall's corner (4.8, 5.2)
    }
  }
  const Polyline2D route{{1.0, 5.0}, {5.0, 5.0}, {5.0, 9.0}};
  SmoothingConfig cfg;
  cfg.control_spacing_m = 2.0;
  SmoothingReport rep;
  const auto poses = smooth_path(route, cost, cfg, {}, &rep);
  EXPECT_TRUE(rep.safe);
  EXPECT_TRUE(poses_are_free(poses, cost));
  EXPECT_GT(rep.repair_iterations + rep.local_fallbacks, 0);
  EXPECT_LT(std::hypot(poses.front().x - 1.0, poses.front().y - 5.0), 1e-9);
  EXPECT_LT(std::hypot(poses.back().x - 5.0, poses.back().y - 9.0), 1e-9);
  // Without the obstacle the same route is smoothed once, with no repair.
  const CostMap open(geo, 0);
  SmoothingReport rep2;
  const auto smooth = smooth_path(route, open, cfg, {}, &rep2);
  EXPECT_EQ(rep2.repair_iterations, 0);
  double cut = 0.0;  // how far the free curve cuts the corner
  for (const auto& p : smooth) cut = std::max(cut, std::min(5.0 - p.x, p.y - 5.0));
  EXPECT_GT(cut, 0.2);
}

TEST(Smoothing, RejectsMoreRepairRoundsThanTheSpacingCanBeHalved) {
  // Past 10 halvings the local spacing control_spacing / 2^level degenerates (and the shift
  // overflows past 31); such a config is bad input, not a request to loop.
  GridGeometry geo;
  geo.width = geo.height = 100;
  geo.resolution_m = 0.1;
  CostMap cost(geo, 0);
  for (int r = 55; r < 100; ++r) {
    for (int c = 0; c < 48; ++c) cost.at(c, r) = cost::kLethal;
  }
  const Polyline2D route{{1.0, 5.0}, {5.0, 5.0}, {5.0, 9.0}};
  SmoothingConfig cfg;
  cfg.control_spacing_m = 2.0;
  for (const int bad : {11, 33, 40}) {
    cfg.max_repair_iterations = bad;
    try {
      smooth_path(route, cost, cfg);
      FAIL() << "expected std::invalid_argument for max_repair_iterations " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("max_repair_iterations"), std::string::npos);
    }
  }
  cfg.max_repair_iterations = 10;
  SmoothingReport rep;
  const auto poses = smooth_path(route, cost, cfg, {}, &rep);
  EXPECT_TRUE(rep.safe);
  EXPECT_TRUE(poses_are_free(poses, cost));
}

TEST(Planner, PlanIsThreadSafe) {
  const BlockScene b;
  const Scene scene = test::make_scene({b});
  const Planner planner(scene.map);
  const Route r0 = test::serpentine(b, 0, 0, 3), r1 = test::serpentine(b, 0, 1, 3);
  const PlanResult s0 = planner.plan(r0.start, r0.goal, r0.via);
  const PlanResult s1 = planner.plan(r1.start, r1.goal, r1.via);
  std::vector<PlanResult> a(20), c(20);
  std::thread t1([&] {
    for (auto& x : a) x = planner.plan(r0.start, r0.goal, r0.via);
  });
  std::thread t2([&] {
    for (auto& x : c) x = planner.plan(r1.start, r1.goal, r1.via);
  });
  t1.join();
  t2.join();
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(a[i].poses.size(), s0.poses.size());
    ASSERT_EQ(c[i].poses.size(), s1.poses.size());
    for (std::size_t k = 0; k < s0.poses.size(); ++k) {
      ASSERT_EQ(a[i].poses[k].x, s0.poses[k].x);
      ASSERT_EQ(a[i].poses[k].y, s0.poses[k].y);
    }
    for (std::size_t k = 0; k < s1.poses.size(); ++k) ASSERT_EQ(c[i].poses[k].y, s1.poses[k].y);
  }
}

// ---- The whole pipeline on synthetic orchards (simulate → build_map → plan) -----------------

namespace synth {

Eigen::Vector2d beyond(const Polyline2D& c, bool at_end, double d, double lateral) {
  const Eigen::Vector2d p = at_end ? c.back() : c.front();
  const Eigen::Vector2d q = at_end ? c[c.size() - 2] : c[1];
  const Eigen::Vector2d u = (p - q).normalized();
  return p + u * d + Eigen::Vector2d(-u.y(), u.x()) * lateral;
}

/// Corridors of one block in row order.
std::vector<int> block_corridors(const OrchardTruth& t, int block) {
  std::vector<int> out;
  for (std::size_t i = 0; i < t.corridors.size(); ++i) {
    if (t.corridors[i].block == block) out.push_back(static_cast<int>(i));
  }
  std::sort(out.begin(), out.end(), [&](int a, int b) {
    return std::min(t.corridors[a].row_a, t.corridors[a].row_b) <
           std::min(t.corridors[b].row_a, t.corridors[b].row_b);
  });
  return out;
}

/// Two via points per corridor (20 % and 80 %, alternating direction), off-center by a little.
void add_serpentine(const OrchardTruth& t, const std::vector<int>& corridors,
                    std::vector<Eigen::Vector2d>* via) {
  for (std::size_t k = 0; k < corridors.size(); ++k) {
    const Polyline2D& c = t.corridors[corridors[k]].centerline;
    const bool forward = k % 2 == 0;
    via->push_back(point_at_fraction(c, forward ? 0.2 : 0.8));
    via->push_back(point_at_fraction(c, forward ? 0.8 : 0.2));
  }
}

struct Metrics {
  double mean = 0.0, max = 0.0;
  double min_clearance_margin = 1e9;  // clearance − (spacing / 2 − 0.25), worst over points
  int crossings = 0;
};

Metrics measure(const OrchardTruth& t, const std::vector<int>& corridors,
                const std::vector<Pose2D>& path) {
  Metrics m;
  int n = 0;
  for (const int c : corridors) {
    for (int k = 0; k <= 10; ++k) {
      const Eigen::Vector2d q = point_at_fraction(t.corridors[c].centerline, k / 10.0);
      std::size_t near = 0;
      const double e = test::point_polyline_distance(q, path, &near);
      m.mean += e;
      m.max = std::max(m.max, e);
      ++n;
      const Eigen::Vector2d p(path[near].x, path[near].y);
      double clearance = 1e9;
      for (const auto& tree : t.trees)
        clearance = std::min(clearance, (p - tree.center_m).norm() - tree.radius_m);
      m.min_clearance_margin =
          std::min(m.min_clearance_margin, clearance - (t.corridors[c].spacing_m / 2 - 0.25));
    }
  }
  m.mean /= std::max(1, n);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d p1(path[i].x, path[i].y), p2(path[i + 1].x, path[i + 1].y);
    for (const auto& row : t.rows) {
      for (std::size_t j = 0; j + 1 < row.line.size(); ++j) {
        m.crossings += test::segments_cross(p1, p2, row.line[j], row.line[j + 1]) ? 1 : 0;
      }
    }
  }
  return m;
}

struct Case {
  const char* name;
  OrchardSpec spec;
};

OrchardSpec small_block(const char* preset, int rows, int trees) {
  OrchardSpec s = orchard_preset(preset);
  for (auto& b : s.blocks) {
    b.rows = rows;
    b.trees_per_row = trees;
  }
  return s;
}

}  // namespace synth

class SyntheticSerpentine : public ::testing::TestWithParam<synth::Case> {};

TEST_P(SyntheticSerpentine, RowCenteredOnTheBuiltMap) {
  const OrchardSpec spec = GetParam().spec;
  const SyntheticOrchard orchard = simulate_orchard(spec);
  const auto map = std::make_shared<const OrchardMap>(build_map(orchard.cloud));
  const Planner planner(map);
  const OrchardTruth& t = orchard.truth;
  const std::vector<int> cors = synth::block_corridors(t, 0);
  ASSERT_GE(cors.size(), 3u);
  for (std::size_t first = 0; first + 3 <= cors.size(); first += 2) {
    const std::vector<int> route(cors.begin() + first, cors.begin() + first + 3);
    std::vector<Eigen::Vector2d> via;
    synth::add_serpentine(t, route, &via);
    const Eigen::Vector2d s = synth::beyond(t.corridors[route[0]].centerline, false, 3.5, -0.5);
    const Eigen::Vector2d g = synth::beyond(t.corridors[route[2]].centerline, true, 3.5, 0.4);
    const Pose2D start{s.x(), s.y(), 0.0}, goal{g.x(), g.y(), 0.0};
    const PlanResult r = planner.plan(start, goal, via);
    ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
    EXPECT_TRUE(r.fallback_legs.empty()) << r.message;
    expect_endpoints(r, start, goal);
    EXPECT_TRUE(poses_are_free(r.poses, map->cost));
    const synth::Metrics m = synth::measure(t, route, r.poses);
    EXPECT_LE(m.mean, 0.05) << "corridors from " << first;
    EXPECT_LE(m.max, 0.20) << "corridors from " << first;
    EXPECT_GE(m.min_clearance_margin, 0.0) << "corridors from " << first;
    EXPECT_EQ(m.crossings, 0) << "corridors from " << first;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Orchards, SyntheticSerpentine,
    ::testing::Values(synth::Case{"dense", synth::small_block("default", 5, 16)},
                      synth::Case{"sparse", synth::small_block("sparse", 5, 16)},
                      synth::Case{"rotated_slope_noise", synth::small_block("rotated", 5, 20)},
                      synth::Case{"curved_150m", synth::small_block("curved", 5, 30)}),
    [](const ::testing::TestParamInfo<synth::Case>& p) { return std::string(p.param.name); });

// Two blocks apart, the second turned by 60°: the map joins them by a connector, so a route
// through corridors of both is a graph route, and no leg crosses a tree row.
TEST(SyntheticTwoBlocks, CrossBlockRouteIsAGraphRoute) {
  for (const unsigned seed : {3u, 4u, 5u}) {
    OrchardSpec spec = synth::small_block("two_blocks", 4, 12);
    spec.seed = seed;
    const SyntheticOrchard orchard = simulate_orchard(spec);
    const auto map = std::make_shared<const OrchardMap>(build_map(orchard.cloud));
    ASSERT_EQ(map->report.components, 1u) << "seed " << seed;
    EXPECT_EQ(map->report.connectors, 1u) << "seed " << seed;
    const Planner planner(map);
    const OrchardTruth& t = orchard.truth;
    const std::vector<int> a = synth::block_corridors(t, 0), b = synth::block_corridors(t, 1);
    ASSERT_GE(a.size(), 2u);
    ASSERT_GE(b.size(), 2u);
    // Two corridors of block A, then two of block B.
    const std::vector<int> ra(a.begin(), a.begin() + 2), rb(b.begin(), b.begin() + 2);
    std::vector<Eigen::Vector2d> via;
    synth::add_serpentine(t, ra, &via);
    std::vector<Eigen::Vector2d> via_b;
    synth::add_serpentine(t, rb, &via_b);
    via.insert(via.end(), via_b.begin(), via_b.end());
    const Eigen::Vector2d s = synth::beyond(t.corridors[ra[0]].centerline, false, 3.5, 0.3);
    const Polyline2D& last = t.corridors[rb[1]].centerline;
    const Eigen::Vector2d g = synth::beyond(last, false, 3.5, -0.3);
    const Eigen::Vector2d out = last.front() - last[1];  // the goal faces out of the corridor
    const Pose2D start{s.x(), s.y(), 0.0}, goal{g.x(), g.y(), std::atan2(out.y(), out.x())};
    const PlanResult r = planner.plan(start, goal, via);
    ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
    EXPECT_TRUE(r.fallback_legs.empty()) << r.message;
    EXPECT_TRUE(r.unknown_legs.empty()) << r.message;
    EXPECT_EQ(r.cusps, 0) << r.message;
    expect_endpoints(r, start, goal);
    // The simulated blocks lie apart with unsurveyed ground between them: the connector may
    // cross unknown cells (the route then says so), never a lethal or inscribed one.
    bool over_unknown = false;
    for (const auto& w : r.warnings) over_unknown |= w.find("did not see") != std::string::npos;
    EXPECT_TRUE(poses_are_free(r.poses, map->cost, {cost::kInscribed, over_unknown}));
    std::vector<int> all = ra;
    all.insert(all.end(), rb.begin(), rb.end());
    EXPECT_EQ(synth::measure(t, all, r.poses).crossings, 0) << "seed " << seed;
    for (const int c : all) {
      const synth::Metrics m = synth::measure(t, {c}, r.poses);
      EXPECT_LE(m.mean, 0.05) << "seed " << seed << ", corridor " << c;
      EXPECT_LE(m.max, 0.20) << "seed " << seed << ", corridor " << c;
    }
  }
}

}  // namespace
}  // namespace agronav
