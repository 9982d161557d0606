// SPDX-License-Identifier: Apache-2.0
// The planner on the queries a robot sends: starts far off the graph, headings at both ends, no
// reversals inside corridors, the robot's footprint, unknown and lethal end cells, and a property
// sweep over random orchards and queries.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/planning/planner.hpp"
#include "agronav/planning/smoothing.hpp"
#include "planner_scenes.hpp"

namespace agronav {
namespace {

using test::BlockScene;
using test::Scene;

/// Crossings of the path with the true tree-row lines.
int row_crossings(const test::SceneTruth& truth, const std::vector<Pose2D>& path) {
  int n = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d p1(path[i].x, path[i].y), p2(path[i + 1].x, path[i + 1].y);
    for (const auto& [a, b] : truth.rows) n += test::segments_cross(p1, p2, a, b) ? 1 : 0;
  }
  return n;
}

/// Reversals seen from the positions alone: consecutive pose-to-pose steps pointing more than
/// 90° apart, one per run of such steps within 0.5 m.
int position_reversals(const std::vector<Pose2D>& path) {
  int n = 0;
  Eigen::Vector2d last(1e18, 1e18);
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    const Eigen::Vector2d b(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y);
    const Eigen::Vector2d here(path[i].x, path[i].y);
    if (a.dot(b) < 0.0 && (here - last).norm() > 0.5) {
      ++n;
      last = here;
    }
  }
  return n;
}

/// Largest angle between the direction of travel and `yaw` over the first (from_end = false)
/// or last 0.5 m of the path [rad].
double heading_error(const std::vector<Pose2D>& path, double yaw, bool from_end) {
  double worst = 0.0, s = 0.0;
  const std::size_t n = path.size();
  for (std::size_t k = 0; k + 1 < n && s < 0.5; ++k) {
    const std::size_t i = from_end ? n - 2 - k : k;
    const double dx = path[i + 1].x - path[i].x, dy = path[i + 1].y - path[i].y;
    s += std::hypot(dx, dy);
    worst = std::max(worst, std::abs(std::remainder(std::atan2(dy, dx) - yaw, 2 * M_PI)));
    worst = std::max(worst, std::abs(std::remainder(path[i].yaw_rad - yaw, 2 * M_PI)));
  }
  return worst;
}

void draw_lethal(const Polyline2D& line, CostMap* cost) {
  const GridGeometry& g = cost->geometry;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const int n = static_cast<int>((line[i] - line[i - 1]).norm() / 0.02) + 1;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = line[i - 1] + (line[i] - line[i - 1]) * (double(k) / n);
      const auto c = g.world_to_cell(p.x(), p.y());
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) cost->at(c->x() + dx, c->y() + dy) = cost::kLethal;
    }
  }
}

TEST(RowsAreWalls, StartsFarOffTheGraphGoAroundTheRowEnds) {
  const BlockScene b;  // rows at y = 0, 4, …, 16; corridors at y = 2, 6, 10, 14
  const Scene scene = test::make_scene_with_rows({b}, 5, 25.0);
  const Planner planner(scene.map);
  const double mid = 0.5 * (b.trees - 1) * b.tree_spacing;
  const Pose2D goal{mid, 10.0, 0.0};
  // 4.5 m (snapped across row 0), 6 m and 20 m from the nearest corridor, below the block.
  for (const double off : {4.5, 6.0, 20.0}) {
    for (const double x : {mid, 3.0}) {
      const Pose2D start{x, 2.0 - off, M_PI / 2};
      const PlanResult r = planner.plan(start, goal);
      ASSERT_TRUE(r.ok()) << off << " m: " << to_string(r.status) << ": " << r.message;
      EXPECT_EQ(row_crossings(scene.truth, r.poses), 0) << off << " m, x " << x;
      EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost)) << off << " m";
    }
  }
}

// Beside an outer row, a route follows the block's side lane: a graph route, half a spacing from
// the row, that never goes round the row ends or through the row.
TEST(SideLanes, ARouteBesideAnOuterRowFollowsItsLane) {
  std::vector<TreeRow> rows(3);
  for (int r = 0; r < 3; ++r) rows[r].line = {{0.0, 4.0 * r}, {30.0, 4.0 * r}};
  const auto map = std::make_shared<const OrchardMap>(build_map_from_rows(rows));
  ASSERT_EQ(map->report.side_lanes, 2u);
  const Planner planner(map);
  for (const double y : {-2.0, 10.0}) {
    const Pose2D start{5.0, y, 0.0}, goal{25.0, y, 0.0};
    const PlanResult r = planner.plan(start, goal);
    ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
    EXPECT_TRUE(r.fallback_legs.empty()) << r.message;
    EXPECT_EQ(r.cusps, 0);
    double off_lane = 0.0;
    for (const Pose2D& p : r.poses) off_lane = std::max(off_lane, std::abs(p.y - y));
    EXPECT_LT(off_lane, 0.05) << "lane at y = " << y;
    EXPECT_NEAR(r.length_m, 20.0, 0.05);
  }
}

TEST(RowsAreWalls, NoPathWithoutCrossingIsNoValidPathNamingTheLeg) {
  const BlockScene b;
  Scene scene = test::make_scene_with_rows({b}, 5);
  const double len = (b.trees - 1) * b.tree_spacing;
  // Close corridor 1 (between rows 1 and 2) at both ends, beyond the row ends.
  draw_lethal({{0.0, 4.0}, {-1.0, 4.0}, {-1.0, 8.0}, {0.0, 8.0}}, &scene.map->cost);
  draw_lethal({{len, 4.0}, {len + 1.0, 4.0}, {len + 1.0, 8.0}, {len, 8.0}}, &scene.map->cost);
  const Pose2D start{10.0, 6.0, 0.0}, goal{10.0, 10.0, 0.0};
  const PlanResult r = Planner(scene.map).plan(start, goal);
  EXPECT_EQ(r.status, PlanStatus::kNoValidPath) << r.message;
  EXPECT_NE(r.message.find("leg 0"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("tree row"), std::string::npos) << r.message;
  // Without the walls the same query squeezes between two trees of row 2.
  PlannerConfig open;
  open.rows_are_walls = false;
  const PlanResult through = Planner(scene.map, open).plan(start, goal);
  ASSERT_TRUE(through.ok()) << through.message;
  EXPECT_GT(row_crossings(scene.truth, through.poses), 0);
}

TEST(Heading, PathLeavesAlongTheStartYawAndArrivesAlongTheGoalYaw) {
  const BlockScene b;
  const Scene scene = test::make_scene_with_rows({b}, 2);
  const Planner planner(scene.map);
  const double len = (b.trees - 1) * b.tree_spacing;
  for (const double yaw : {0.0, M_PI / 2, M_PI, -M_PI / 2}) {
    const Pose2D start{-5.0, 6.0, yaw}, goal{len + 5.0, 10.0, yaw};
    const PlanResult r = planner.plan(start, goal);
    ASSERT_TRUE(r.ok()) << yaw << ": " << r.message;
    EXPECT_LE(heading_error(r.poses, yaw, false), 10.0 * M_PI / 180) << "start yaw " << yaw;
    EXPECT_LE(heading_error(r.poses, yaw, true), 10.0 * M_PI / 180) << "goal yaw " << yaw;
    EXPECT_EQ(row_crossings(scene.truth, r.poses), 0);
    EXPECT_GE(r.cusps, position_reversals(r.poses)) << r.message;
    // Facing the corridor at both ends the route needs no reversal.
    if (yaw == 0.0) {
      EXPECT_EQ(r.cusps, 0) << r.message;
    }
  }
}

TEST(Heading, ViaPosesFixTheDirectionOfTravel) {
  const BlockScene b;
  const Scene scene = test::make_scene_with_rows({b}, 2);
  const Planner planner(scene.map);
  const double len = (b.trees - 1) * b.tree_spacing;
  const Pose2D start{-4.0, 2.0, 0.0}, goal{len + 4.0, 10.0, 0.0};
  // Corridor 1 driven in -x (a via pose facing -x), corridor 3 in +x.
  const std::vector<Pose2D> via{{20.0, 6.0, M_PI}, {20.0, 14.0, 0.0}};
  const PlanResult r = planner.plan_through(start, goal, via);
  ASSERT_TRUE(r.ok()) << r.message;
  auto yaw_near = [&](double x, double y) {
    std::size_t k = 0;
    test::point_polyline_distance({x, y}, r.poses, &k);
    return r.poses[k].yaw_rad;
  };
  EXPECT_LT(std::abs(std::remainder(yaw_near(20.0, 6.0) - M_PI, 2 * M_PI)), 0.2);
  EXPECT_LT(std::abs(std::remainder(yaw_near(20.0, 14.0), 2 * M_PI)), 0.2);
  EXPECT_EQ(r.cusps, 0) << r.message;
  EXPECT_EQ(position_reversals(r.poses), 0);
  EXPECT_EQ(row_crossings(scene.truth, r.poses), 0);
}

/// The routes the README shows, on a block of the default preset's layout (8 × 40 trees,
/// 4.0 m × 2.5 m, corridors at y = 2, 6, …, 26).
TEST(Reversals, TheReadmeRoutesHaveNoCusp) {
  BlockScene b;
  b.rows = 8;
  b.trees = 40;
  const Scene scene = test::make_scene_with_rows({b}, 4);
  const Planner planner(scene.map);
  struct Q {
    Pose2D start, goal;
    std::vector<Eigen::Vector2d> via;
  };
  const std::vector<Q> routes{
      {{-3.5, 10.0, 0.0}, {101.0, 18.0, 0.0}, {{80.0, 10.0}, {20.0, 14.0}}},
      {{-3.5, 2.0, 0.0}, {41.0, 10.0, 0.0}, {{7.5, 2.0}, {30.0, 2.0}, {30.0, 6.0}, {7.5, 6.0}}},
      {{-3.5, 2.0, 0.0}, {41.0, 10.0, 0.0}, {{7.5, 2.0}, {30.0, 2.0}}},
  };
  for (std::size_t i = 0; i < routes.size(); ++i) {
    const PlanResult r = planner.plan(routes[i].start, routes[i].goal, routes[i].via);
    ASSERT_TRUE(r.ok()) << "route " << i << ": " << r.message;
    EXPECT_EQ(r.cusps, 0) << "route " << i << ": " << r.message;
    EXPECT_EQ(position_reversals(r.poses), 0) << "route " << i;
    EXPECT_EQ(row_crossings(scene.truth, r.poses), 0) << "route " << i;
    EXPECT_TRUE(r.fallback_legs.empty()) << "route " << i << ": " << r.message;
  }
}

TEST(Footprint, InscribedCellsAndNarrowCorridorsAreReported) {
  BlockScene b;
  b.row_spacing = 3.0;
  const Scene scene = test::make_scene_with_rows({b}, 1);
  PlannerConfig c;
  c.robot_radius_m = 0.4;
  const Planner planner(scene.map, c);
  const CostMap& inflated = planner.planning_cost();
  // Every cell within the radius of a trunk is inscribed or lethal, none beyond 0.45 m is.
  const Eigen::Vector2d t = scene.truth.trees[3];
  const double r0 = scene.truth.radii[3];
  const auto near = inflated.geometry.world_to_cell(t.x(), t.y() + r0 + 0.3);
  const auto far = inflated.geometry.world_to_cell(t.x(), t.y() + r0 + 0.5);
  ASSERT_TRUE(near && far);
  EXPECT_EQ(inflated.at(near->x(), near->y()), cost::kInscribed);
  EXPECT_LT(inflated.at(far->x(), far->y()), cost::kInscribed);
  EXPECT_TRUE(planner.notes().empty());  // 3 m rows leave 1.1 m > 0.4 m each side
  PlannerConfig wide = c;
  wide.robot_radius_m = 1.6;
  const Planner fat(scene.map, wide);
  ASSERT_FALSE(fat.notes().empty());
  EXPECT_NE(fat.notes().front().find("narrower than the robot"), std::string::npos);
  const test::Route route = test::serpentine(b, 0, 0, 2);
  const PlanResult r = fat.plan(route.start, route.goal, route.via);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("narrower than the robot") != std::string::npos;
  EXPECT_TRUE(warned || !r.ok()) << r.message;
}

TEST(Footprint, DefaultPresetSerpentineWithHalfMetreRadius) {
  const SyntheticOrchard orchard = simulate_orchard(orchard_preset("default"));
  const auto map = std::make_shared<const OrchardMap>(build_map(orchard.cloud));
  PlannerConfig c;
  c.robot_radius_m = 0.5;
  const Planner planner(map, c);
  const auto& cors = orchard.truth.corridors;
  const int first = static_cast<int>(cors.size()) / 2 - 1;
  std::vector<Eigen::Vector2d> via;
  for (int k = 0; k < 3; ++k) {
    const Polyline2D& cl = cors[first + k].centerline;
    via.push_back(point_at_fraction(cl, k % 2 == 0 ? 0.2 : 0.8));
    via.push_back(point_at_fraction(cl, k % 2 == 0 ? 0.8 : 0.2));
  }
  auto beyond = [](const Polyline2D& cl, bool at_end) {
    const Eigen::Vector2d p = at_end ? cl.back() : cl.front();
    const Eigen::Vector2d q = at_end ? cl[cl.size() - 2] : cl[1];
    return Eigen::Vector2d(p + (p - q).normalized() * 3.5);
  };
  const Polyline2D& c0 = cors[first].centerline;
  const double yaw = std::atan2(c0[1].y() - c0[0].y(), c0[1].x() - c0[0].x());
  const Eigen::Vector2d s = beyond(c0, false), g = beyond(cors[first + 2].centerline, true);
  const PlanResult r = planner.plan({s.x(), s.y(), yaw}, {g.x(), g.y(), yaw}, via);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.fallback_legs.empty()) << r.message;
  EXPECT_GE(r.cusps, position_reversals(r.poses)) << r.message;
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i <= 10; ++i) {
      sum += test::point_polyline_distance(point_at_fraction(cors[first + k].centerline, i / 10.0),
                                           r.poses);
      ++n;
    }
  }
  EXPECT_LE(sum / n, 0.05);
  EXPECT_TRUE(poses_are_free(r.poses, planner.planning_cost()));
  std::printf("radius 0.5 m serpentine: mean error %.4f m, %zu poses, %d cusps; %s\n", sum / n,
              r.poses.size(), r.cusps, r.message.c_str());
}

TEST(Footprint, PolygonInscribedRadiusAsNav2) {
  PlannerConfig c;
  c.footprint = {{0.5, 0.3}, {0.5, -0.3}, {-0.5, -0.3}, {-0.5, 0.3}};  // 1.0 × 0.6 m, centred
  EXPECT_NEAR(inscribed_radius_m(c), 0.3, 1e-12);
  c.footprint = {{0.8, 0.35}, {-0.2, 0.35}, {-0.2, -0.35}, {0.8, -0.35}};  // the other turn, off
  EXPECT_NEAR(inscribed_radius_m(c), 0.2, 1e-12);                        // centre: the rear edge
  std::vector<Eigen::Vector2d> hexagon;
  for (int k = 0; k < 6; ++k) hexagon.emplace_back(std::cos(k * kPi / 3), std::sin(k * kPi / 3));
  c.footprint = hexagon;
  EXPECT_NEAR(inscribed_radius_m(c), std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NO_THROW(validate(c));
  PlannerConfig both = c;
  both.robot_radius_m = 0.4;
  EXPECT_THROW(validate(both), std::invalid_argument);
  PlannerConfig outside;
  outside.footprint = {{0.2, 0.1}, {0.8, 0.1}, {0.8, 0.5}};  // the origin is not inside
  EXPECT_EQ(inscribed_radius_m(outside), 0.0);
  EXPECT_THROW(validate(outside), std::invalid_argument);
  PlannerConfig line;
  line.footprint = {{0.5, 0.0}, {-0.5, 0.0}};
  EXPECT_THROW(validate(line), std::invalid_argument);
  // YAML as Nav2 writes it, and back.
  const PlannerConfig y =
      parse_planner_config("footprint: [[0.5, 0.3], [0.5, -0.3], [-0.5, -0.3], [-0.5, 0.3]]");
  ASSERT_EQ(y.footprint.size(), 4u);
  EXPECT_EQ(y.footprint[1], Eigen::Vector2d(0.5, -0.3));
  EXPECT_EQ(parse_planner_config(dump_planner_config(y)).footprint, y.footprint);
  try {
    parse_planner_config("footprint: [[0.5, 0.3, 1.0]]", "robot.yaml");
    ADD_FAILURE() << "a three-number corner was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot.yaml: footprint: point 0"), std::string::npos)
        << e.what();
  }
}

TEST(Footprint, APolygonInflatesTheCostMapByItsInscribedRadius) {
  const BlockScene b;
  const Scene scene = test::make_scene_with_rows({b}, 1);
  PlannerConfig round;
  round.robot_radius_m = 0.35;
  PlannerConfig box;
  box.footprint = {{0.6, 0.35}, {-0.4, 0.35}, {-0.4, -0.35}, {0.6, -0.35}};
  const Planner a(scene.map, round), p(scene.map, box);
  EXPECT_EQ(a.planning_cost().data, p.planning_cost().data);
  const test::Route route = test::serpentine(b, 0, 0, 2);
  const PlanResult ra = a.plan(route.start, route.goal, route.via);
  const PlanResult rp = p.plan(route.start, route.goal, route.via);
  ASSERT_TRUE(rp.ok()) << rp.message;
  ASSERT_EQ(ra.poses.size(), rp.poses.size());
  EXPECT_TRUE(poses_are_free(rp.poses, p.planning_cost()));
}

TEST(Endpoints, UnknownCellsAcceptedWithAWarningLethalOnesMovedWithinTolerance) {
  const BlockScene b;
  Scene scene = test::make_scene_with_rows({b}, 2);
  const GridGeometry& g = scene.map->cost.geometry;
  // An unseen patch around the start.
  const Eigen::Vector2d ps(-5.0, 6.0);
  const auto cs = g.world_to_cell(ps.x(), ps.y());
  for (int dy = -10; dy <= 10; ++dy)
    for (int dx = -10; dx <= 10; ++dx)
      scene.map->cost.at(cs->x() + dx, cs->y() + dy) = cost::kUnknown;
  const double len = (b.trees - 1) * b.tree_spacing;
  const Pose2D goal_on_trunk{scene.truth.trees.back().x(), scene.truth.trees.back().y(), 0.0};
  const Pose2D start{ps.x(), ps.y(), 0.0}, goal{len + 4.0, 10.0, 0.0};
  const PlanResult r = Planner(scene.map).plan(start, goal);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("unknown"), std::string::npos) << r.warnings.front();
  // A goal on a trunk: refused by default, moved by goal_tolerance_m.
  EXPECT_EQ(Planner(scene.map).plan(start, goal_on_trunk).status, PlanStatus::kGoalOccupied);
  PlannerConfig c;
  c.goal_tolerance_m = 0.5;
  const PlanResult moved = Planner(scene.map, c).plan(start, goal_on_trunk);
  ASSERT_TRUE(moved.ok()) << moved.message;
  bool said = false;
  for (const auto& w : moved.warnings) said |= w.find("moved") != std::string::npos;
  EXPECT_TRUE(said) << moved.message;
  const Eigen::Vector2d end(moved.poses.back().x, moved.poses.back().y);
  EXPECT_LE((end - Eigen::Vector2d(goal_on_trunk.x, goal_on_trunk.y)).norm(), 0.5);
}

/// Random orchards (rows, trees, spacings, heading, density, noise) and random queries: every
/// result has a status and a message; a path never crosses a row, never touches a lethal cell
/// and every reversal it makes is counted.
struct SweepCounts {
  int queries = 0, ok = 0, crossings = 0, lethal = 0, unreported = 0, silent = 0;
};

SweepCounts sweep(int orchards, int queries_each, unsigned seed) {
  SweepCounts n;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int o = 0; o < orchards; ++o) {
    BlockScene b;
    b.rows = 3 + static_cast<int>(u(rng) * 3);
    b.trees = 8 + static_cast<int>(u(rng) * 8);
    b.row_spacing = 3.2 + 1.5 * u(rng);
    b.tree_spacing = 1.5 + 1.5 * u(rng);
    b.heading = (u(rng) - 0.5) * M_PI;
    b.density = 0.6 + 0.4 * u(rng);
    b.noise = 0.04 * u(rng);
    const Scene scene = test::make_scene_with_rows({b}, seed + o);
    const Planner planner(scene.map);
    const GridGeometry& g = scene.map->cost.geometry;
    auto random_pose = [&] {
      return Pose2D{g.origin_x_m + u(rng) * g.width * g.resolution_m,
                    g.origin_y_m + u(rng) * g.height * g.resolution_m, (u(rng) - 0.5) * 2 * M_PI};
    };
    for (int q = 0; q < queries_each; ++q) {
      std::vector<Eigen::Vector2d> via;
      for (int k = static_cast<int>(u(rng) * 3); k > 0; --k) {
        const Pose2D p = random_pose();
        via.emplace_back(p.x, p.y);
      }
      const PlanResult r = planner.plan(random_pose(), random_pose(), via);
      ++n.queries;
      n.silent += r.message.empty() ? 1 : 0;
      if (!r.ok()) continue;
      ++n.ok;
      n.crossings += row_crossings(scene.truth, r.poses);
      n.lethal += poses_are_free(r.poses, scene.map->cost, {cost::kLethal, true}) ? 0 : 1;
      n.unreported += position_reversals(r.poses) > r.cusps ? 1 : 0;
    }
  }
  return n;
}

TEST(Properties, RandomOrchardsAndQueries) {
  const SweepCounts n = sweep(20, 10, 77);
  std::printf("%d queries, %d OK: %d row crossings, %d paths on a lethal cell, %d with an "
              "unreported reversal, %d without a message\n",
              n.queries, n.ok, n.crossings, n.lethal, n.unreported, n.silent);
  EXPECT_GE(n.ok, n.queries / 4);  // the sweep must exercise paths, not only refusals
  EXPECT_EQ(n.crossings, 0);
  EXPECT_EQ(n.lethal, 0);
  EXPECT_EQ(n.unreported, 0);
  EXPECT_EQ(n.silent, 0);
}

}  // namespace
}  // namespace agronav

namespace agronav {
namespace {

// Bounded queries: each limit ends in LIMIT_EXCEEDED naming it, where the same query within the
// limit is planned.
TEST(Limits, ViaPointsPosesAndGridExpansionsEndInAStatusNamingTheLimit) {
  const BlockScene b;
  const Scene scene = test::make_scene_with_rows({b}, 5, 25.0);
  const test::Route route = test::serpentine(b, 0, 0, 2);
  ASSERT_EQ(route.via.size(), 4u);
  PlannerConfig c;
  c.max_via_points = 3;
  PlanResult r = Planner(scene.map, c).plan(route.start, route.goal, route.via);
  EXPECT_EQ(r.status, PlanStatus::kLimitExceeded);
  EXPECT_NE(r.message.find("4 via points, over PlannerConfig.max_via_points = 3"),
            std::string::npos)
      << r.message;
  c.max_via_points = 4;
  ASSERT_TRUE(Planner(scene.map, c).plan(route.start, route.goal, route.via).ok());

  PlannerConfig p;
  p.max_poses = 100;  // 5 m at 0.05 m
  r = Planner(scene.map, p).plan(route.start, route.goal, route.via);
  EXPECT_EQ(r.status, PlanStatus::kLimitExceeded);
  EXPECT_NE(r.message.find("max_poses = 100"), std::string::npos) << r.message;
  EXPECT_TRUE(r.poses.empty());

  // A start 20 m below the block: the entry is a grid leg around the row ends.
  const Pose2D far{3.0, -18.0, M_PI / 2}, goal{30.0, 10.0, 0.0};
  PlannerConfig g;
  g.max_grid_expansions = 500;
  r = Planner(scene.map, g).plan(far, goal);
  EXPECT_EQ(r.status, PlanStatus::kLimitExceeded);
  EXPECT_NE(r.message.find("the entry stopped after 500 cell expansions"), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("max_grid_expansions = 500"), std::string::npos) << r.message;
  const PlanResult ok = Planner(scene.map).plan(far, goal);
  ASSERT_TRUE(ok.ok()) << ok.message;

  PlannerConfig bad;
  bad.max_poses = 0;
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

/// The tightest turn over any 0.3 m of path (Δs / Δyaw) [m].
double tightest_radius(const std::vector<Pose2D>& poses) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = 0; i < poses.size(); ++i) {
    double s = 0.0;
    for (j = i; j + 1 < poses.size() && s < 0.3; ++j) {
      s += std::hypot(poses[j + 1].x - poses[j].x, poses[j + 1].y - poses[j].y);
    }
    if (s < 0.3) break;
    const double turn = std::abs(std::remainder(poses[j].yaw_rad - poses[i].yaw_rad, 2 * M_PI));
    if (turn > 1e-9) best = std::min(best, s / turn);
  }
  return best;
}

// A robot that cannot turn in place: the headland U-turns between corridors 4 m apart are arcs
// of its radius up to 2 m, and beyond that the result says which turns cannot take it.
TEST(Turns, TheRouteTurnsNoTighterThanTheRobotWhereTheHeadlandHasRoom) {
  for (const double heading : {0.0, 0.6}) {
    BlockScene b;
    b.heading = heading;
    const Scene scene = test::make_scene_with_rows({b}, 3);
    const test::Route route = test::serpentine(b, 0, 0, 3);
    const PlanResult pivot = Planner(scene.map).plan(route.start, route.goal, route.via);
    ASSERT_TRUE(pivot.ok()) << pivot.message;
    EXPECT_LT(tightest_radius(pivot.poses), 1.2);  // the default turns as tight as the map allows
    for (const double radius : {1.2, 1.5, 1.8}) {
      PlannerConfig c;
      c.min_turning_radius_m = radius;
      const PlanResult r = Planner(scene.map, c).plan(route.start, route.goal, route.via);
      ASSERT_TRUE(r.ok()) << r.message;
      if (radius <= 1.5) {
        EXPECT_GE(tightest_radius(r.poses), 0.97 * radius) << radius << " m: " << r.message;
        EXPECT_TRUE(r.warnings.empty()) << radius << " m: " << r.message;
      } else if (tightest_radius(r.poses) < 0.97 * radius) {
        // 1.8 m arcs reach the edge of the 2 m headland, where the smoother's safety repairs
        // may tighten them again: then the result says so.
        EXPECT_NE(r.message.find("turns tighter than min_turning_radius_m"), std::string::npos);
      }
      EXPECT_EQ(r.cusps, 0);
      EXPECT_EQ(row_crossings(scene.truth, r.poses), 0);
      EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
    }
    PlannerConfig wide;
    wide.min_turning_radius_m = 3.0;  // a U-turn between corridors 4 m apart needs ≤ 2 m
    const PlanResult r = Planner(scene.map, wide).plan(route.start, route.goal, route.via);
    ASSERT_TRUE(r.ok()) << r.message;
    int tight = 0;
    for (const auto& w : r.warnings) tight += w.find("cannot take min_turning_radius_m") != std::string::npos;
    EXPECT_GE(tight, 4) << r.message;  // two corners per U-turn, two U-turns
    EXPECT_NE(r.message.find("room for a radius of 2"), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace agronav
