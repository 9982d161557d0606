// SPDX-License-Identifier: Apache-2.0
// Coverage routes on hand-built blocks: every corridor driven once end to end, turns of the
// robot's radius in free headland space, the order that a wide turning circle needs, and the
// exact shortest order against the heuristic.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "agronav/planning/planner.hpp"
#include "planner_scenes.hpp"

namespace agronav {
namespace {

using test::BlockScene;
using test::Scene;

/// Each corridor's nodes within 0.05 m of some row pose of that corridor.
void expect_every_corridor_driven(const Scene& s, const CoverageResult& r) {
  ASSERT_EQ(r.poses.size(), r.pose_kind.size());
  ASSERT_EQ(r.poses.size(), r.pose_corridor.size());
  for (int c : r.order) {
    const Corridor& cor = s.map->graph.corridors[c];
    for (int node : cor.nodes) {
      const Eigen::Vector2d p = s.map->graph.nodes[node];
      double best = 1e9;
      for (std::size_t k = 0; k < r.poses.size(); ++k) {
        if (r.pose_corridor[k] != c) continue;
        best = std::min(best, std::hypot(r.poses[k].x - p.x(), r.poses[k].y - p.y()));
      }
      EXPECT_LE(best, 0.05) << "corridor " << c << " node " << node;
    }
  }
}

/// Every pose on a free cell of the planning cost map.
void expect_free(const Planner& planner, const CoverageResult& r) {
  const CostMap& cost = planner.planning_cost();
  for (const Pose2D& p : r.poses) {
    const auto cell = cost.geometry.world_to_cell(p.x, p.y);
    ASSERT_TRUE(cell.has_value());
    EXPECT_FALSE(planner.config().obstacles.blocks(cost.at(cell->x(), cell->y())))
        << "(" << p.x << ", " << p.y << ")";
  }
}

BlockScene block(int rows, double headland = 2.0) {
  BlockScene b;
  b.rows = rows;
  b.trees = 12;
  b.headland = headland;
  return b;
}

TEST(Coverage, SnakeDrivesEveryCorridorOnceWithOneTurnBetweenEach) {
  const Scene s = test::make_scene_with_rows({block(6)});
  const Planner planner(s.map);
  const CoverageResult r = planner.cover({-6.0, 2.0, 0.0});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(r.directions, (std::vector<int>{1, -1, 1, -1, 1}));
  EXPECT_EQ(r.metrics.turns, 4);
  EXPECT_EQ(r.cusps, 0);
  expect_every_corridor_driven(s, r);
  expect_free(planner, r);
  EXPECT_GT(r.metrics.row_share, 0.7);
  EXPECT_NEAR(r.metrics.row_length_m + r.metrics.turn_length_m + r.metrics.transit_length_m,
              r.length_m, 0.05 * r.length_m);
  // The kinds run row, turn, row, ... with the corridor set on the row poses only.
  for (std::size_t k = 0; k < r.poses.size(); ++k) {
    EXPECT_EQ(r.pose_corridor[k] >= 0, r.pose_kind[k] == SegmentKind::kRow);
  }
}

TEST(Coverage, ForwardTurnsKeepTheTurningRadius) {
  const Scene s = test::make_scene_with_rows({block(5)});
  const Planner planner(s.map);
  CoverageRequest req;
  req.min_turning_radius_m = 1.5;
  const CoverageResult r = planner.cover({-6.0, 2.0, 0.0}, req);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.cusps, 0);
  EXPECT_GE(r.metrics.min_turn_radius_m, 1.5 * 0.97);
  expect_every_corridor_driven(s, r);
  expect_free(planner, r);
}

TEST(Coverage, AWideTurningCircleNeedsSkipAndTheSnakeNamesItsBlockedTurns) {
  // 4 m rows, a 3 m radius and 5.5 m of free headland beyond the row ends: the next corridor
  // over is out of reach, the one after it is not.
  const Scene s = test::make_scene_with_rows({block(7)}, 1, 3.5);
  const Planner planner(s.map);
  CoverageRequest req;
  req.min_turning_radius_m = 3.0;
  const CoverageResult snake = planner.cover({-4.0, 2.0, 0.0}, req);
  ASSERT_FALSE(snake.ok());
  EXPECT_NE(snake.message.find("cannot be driven"), std::string::npos) << snake.message;
  EXPECT_NE(snake.message.find("corridor 0 to corridor 1"), std::string::npos) << snake.message;
  req.order = CoverageOrder::kSkip;
  req.skip = 1;
  const CoverageResult skip = planner.cover({-4.0, 2.0, 0.0}, req);
  ASSERT_TRUE(skip.ok()) << skip.message;
  EXPECT_EQ(std::set<int>(skip.order.begin(), skip.order.end()).size(), 6u);
  for (std::size_t k = 0; k + 1 < skip.order.size(); ++k) {
    EXPECT_GE(std::abs(skip.order[k + 1] - skip.order[k]), 2) << k;
  }
  EXPECT_EQ(skip.cusps, 0);
  EXPECT_GE(skip.metrics.min_turn_radius_m, 3.0 * 0.97);
  expect_every_corridor_driven(s, skip);
  expect_free(planner, skip);
}

TEST(Coverage, ShortestHeuristicMatchesTheExactOrderOnSmallBlocks) {
  for (int rows : {4, 6, 8}) {
    const Scene s = test::make_scene_with_rows({block(rows)});
    const Planner planner(s.map);
    CoverageRequest req;
    req.order = CoverageOrder::kShortest;
    req.min_turning_radius_m = 1.0;
    const CoverageResult exact = planner.cover({-6.0, 2.0, 0.0}, req);
    req.exact_max_corridors = 0;
    const CoverageResult heuristic = planner.cover({-6.0, 2.0, 0.0}, req);
    ASSERT_TRUE(exact.ok()) << exact.message;
    ASSERT_TRUE(heuristic.ok()) << heuristic.message;
    EXPECT_LE(exact.metrics.order_cost_m, heuristic.metrics.order_cost_m + 1e-9);
    EXPECT_LE(heuristic.metrics.order_cost_m, 1.05 * exact.metrics.order_cost_m) << rows;
    expect_every_corridor_driven(s, exact);
  }
}

TEST(Coverage, GivenOrderAndSelectionsAreKept) {
  const Scene s = test::make_scene_with_rows({block(6)});
  const Planner planner(s.map);
  CoverageRequest req;
  req.order = CoverageOrder::kGiven;
  req.corridors = {3, 1, 4};
  req.goal = Pose2D{-6.0, 22.0, M_PI};
  const CoverageResult r = planner.cover({-6.0, 2.0, 0.0}, req);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.order, (std::vector<int>{3, 1, 4}));
  EXPECT_NEAR(r.poses.back().x, -6.0, 1e-6);
  EXPECT_NEAR(r.poses.back().y, 22.0, 1e-6);
  expect_every_corridor_driven(s, r);
  req.corridors = {9};
  EXPECT_THROW(
      {
        try {
          planner.cover({-6.0, 2.0, 0.0}, req);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("corridor 9 does not exist"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  int skip = 0;
  EXPECT_EQ(parse_coverage_order("skip:2", &skip), CoverageOrder::kSkip);
  EXPECT_EQ(skip, 2);
  EXPECT_THROW(parse_coverage_order("spiral", &skip), std::invalid_argument);
  EXPECT_THROW(parse_coverage_order("skip:x", &skip), std::invalid_argument);
}

TEST(Coverage, ReversingJoinsAdjacentCorridorsWhereForwardTurnsCannot) {
  const Scene s = test::make_scene_with_rows({block(5)}, 1, 2.5);
  const Planner planner(s.map);
  CoverageRequest req;
  req.min_turning_radius_m = 3.0;
  req.allow_reverse = true;
  const CoverageResult r = planner.cover({-4.0, 2.0, 0.0}, req);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_GT(r.cusps, 0);
  expect_every_corridor_driven(s, r);
  expect_free(planner, r);
}

}  // namespace
}  // namespace agronav
