// SPDX-License-Identifier: Apache-2.0
// The baselines behind plan_with: A*, Theta* and RANSAC answer the planner's queries with its
// statuses, visit the via points and stay off obstacle cells.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "agronav/eval/baselines.hpp"
#include "agronav/planning/smoothing.hpp"
#include "planner_scenes.hpp"

namespace agronav {
namespace {

using test::BlockScene;
using test::Route;
using test::Scene;
using test::expect_endpoints;

constexpr PlanMethod kGridMethods[] = {PlanMethod::kAStar, PlanMethod::kThetaStar};

TEST(Baselines, MethodNamesRoundTripAndUnknownNamesThrow) {
  for (const auto m :
       {PlanMethod::kAgronav, PlanMethod::kAStar, PlanMethod::kThetaStar, PlanMethod::kRansac}) {
    EXPECT_EQ(plan_method_from_string(to_string(m)), m);
  }
  EXPECT_EQ(plan_method_from_string("theta_star"), PlanMethod::kThetaStar);
  EXPECT_THROW(plan_method_from_string("dijkstra"), std::invalid_argument);
}

TEST(Baselines, StatusesAsThePlanner) {
  BlockScene b;
  Scene scene = test::make_scene({b});
  // An enclosure of lethal cells around a free spot in the headland.
  const Eigen::Vector2d enclosed(-5.0, -4.0);
  const GridGeometry& g = scene.map->cost.geometry;
  const auto c = g.world_to_cell(enclosed.x(), enclosed.y());
  for (int dr = -6; dr <= 6; ++dr) {
    for (int dc = -6; dc <= 6; ++dc) {
      if (std::max(std::abs(dr), std::abs(dc)) >= 5) {
        scene.map->cost.at(c->x() + dc, c->y() + dr) = cost::kLethal;
      }
    }
  }
  const Planner planner(scene.map);
  const Route route = test::serpentine(b, 0, 0, 2);
  const Eigen::Vector2d trunk = scene.truth.trees[3];
  const Pose2D on_trunk{trunk.x(), trunk.y(), 0.0};
  const Pose2D in_ring{enclosed.x(), enclosed.y(), 0.0};
  for (const auto m : kGridMethods) {
    EXPECT_EQ(plan_with(planner, m, route.start, in_ring).status, PlanStatus::kNoValidPath);
    EXPECT_EQ(plan_with(planner, m, on_trunk, route.goal).status, PlanStatus::kStartOccupied);
  }
  EXPECT_EQ(plan_with(planner, PlanMethod::kRansac, on_trunk, route.goal).status,
            PlanStatus::kStartOccupied);
  EXPECT_THROW(plan_with(planner, PlanMethod::kAStar, {std::nan(""), 0.0, 0.0}, route.goal),
               std::invalid_argument);
}

TEST(Baselines, AgronavMethodIsThePlannerItself) {
  BlockScene b;
  b.rows = 4;
  b.trees = 8;
  const Scene scene = test::make_scene({b});
  const Planner planner(scene.map);
  const Route route = test::serpentine(b, 0, 0, 2);
  const PlanResult a = plan_with(planner, PlanMethod::kAgronav, route.start, route.goal, route.via);
  const PlanResult p = planner.plan(route.start, route.goal, route.via);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_EQ(a.poses.size(), p.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].x, p.poses[i].x);
    EXPECT_EQ(a.poses[i].y, p.poses[i].y);
  }
}

TEST(Baselines, GridBaselinesVisitTheViaPointsAndStayFree) {
  BlockScene b;
  b.rows = 4;
  b.trees = 8;
  const Scene scene = test::make_scene({b});
  const Planner planner(scene.map);
  const Route route = test::serpentine(b, 0, 0, 2);
  for (const auto m : kGridMethods) {
    const PlanResult r = plan_with(planner, m, route.start, route.goal, route.via);
    ASSERT_TRUE(r.ok()) << r.message;
    expect_endpoints(r, route.start, route.goal);
    EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
    EXPECT_GT(r.times.grid_search_ms, 0.0);
    EXPECT_NE(r.message.find(to_string(m)), std::string::npos) << r.message;
    for (const auto& v : route.via) {
      EXPECT_LT(test::point_polyline_distance(v, r.poses), 0.05) << to_string(m);
    }
  }
}

TEST(Baselines, RansacFollowsTheRowsToTheGoal) {
  BlockScene b;
  const Scene scene = test::make_scene({b});
  const Planner planner(scene.map);
  const Route route = test::serpentine(b, 0, 0, 2);
  const PlanResult r = plan_with(planner, PlanMethod::kRansac, route.start, route.goal, route.via);
  ASSERT_TRUE(r.ok()) << r.message;
  expect_endpoints(r, route.start, route.goal);
  EXPECT_TRUE(poses_are_free(r.poses, scene.map->cost));
}

}  // namespace
}  // namespace agronav
