// SPDX-License-Identifier: Apache-2.0
// The RANSAC midline baseline: midline accuracy on ideal rows, its decline with density, and the
// whole follower on a hand-built map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "agronav/core/geometry.hpp"
#include "agronav/eval/metrics.hpp"
#include "agronav/eval/ransac.hpp"

namespace agronav {
namespace {


/// Rows along `heading` through `origin`, `rows` rows `spacing` apart, trees every `tree` metres.
std::vector<Eigen::Vector2d> row_trunks(int rows, int trees, double spacing, double tree,
                                        double heading = 0.0, double density = 1.0,
                                        double noise = 0.0, unsigned seed = 1,
                                        Eigen::Vector2d origin = Eigen::Vector2d::Zero()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Vector2d d(std::cos(heading), std::sin(heading)), n(-d.y(), d.x());
  std::vector<Eigen::Vector2d> out;
  for (int r = 0; r < rows; ++r) {
    for (int i = 0; i < trees; ++i) {
      const bool keep = u(rng) < density;
      const Eigen::Vector2d jitter(noise * gauss(rng), noise * gauss(rng));
      if (keep) out.push_back(origin + i * tree * d + r * spacing * n + jitter);
    }
  }
  return out;
}

TEST(Ransac, RecoversTheMidlineOfAnIdealRowPair) {
  const auto trunks = row_trunks(2, 21, 4.0, 2.5);
  for (double y : {1.2, 2.0, 2.7}) {
    const MidlineEstimate est = estimate_midline(trunks, {20.0, y, 0.1});
    ASSERT_TRUE(est.ok) << "y = " << y;
    EXPECT_NEAR(est.point.y(), 2.0, 0.1);
    EXPECT_NEAR(est.point.x(), 20.0, 0.3);
    EXPECT_GT(est.direction.x(), std::cos(0.01));
    EXPECT_NEAR(est.half_width_m, 2.0, 0.1);
    EXPECT_EQ(est.left.inliers, 3);  // trees at x = 20, 22.5, 25 within [-2, +6] of x = 20
  }
}

TEST(Ransac, RotatedNoisyRowsAndAFalseTrunk) {
  const double heading = 0.6;
  auto trunks = row_trunks(2, 30, 3.6, 2.0, heading, 1.0, 0.03, 3);
  const Eigen::Vector2d d(std::cos(heading), std::sin(heading)), n(-d.y(), d.x());
  const Eigen::Vector2d robot = 20.0 * d + 1.8 * n;
  trunks.push_back(robot + 3.0 * d + 1.0 * n);  // a false trunk (a post) between robot and row
  const MidlineEstimate est = estimate_midline(trunks, {robot.x(), robot.y(), heading + 0.1});
  ASSERT_TRUE(est.ok);
  EXPECT_LT(std::abs((est.point - robot).dot(n)), 0.1);
  EXPECT_GT(est.direction.dot(d), std::cos(0.05));
}

TEST(Ransac, SameSeedSameLine) {
  const auto trunks = row_trunks(1, 10, 4.0, 2.0, 0.0, 1.0, 0.1, 5);
  RansacConfig c;
  const auto a = fit_row_line_ransac(trunks, {1.0, 0.0}, c, 11);
  const auto b = fit_row_line_ransac(trunks, {1.0, 0.0}, c, 11);
  ASSERT_TRUE(a.ok);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.direction, b.direction);
}

TEST(Ransac, ErrorRisesAsDensityFalls) {
  // Over several orchards per density, the midline estimated along the corridor: the share of
  // poses without a midline rises and the error of the estimates rises as trees go missing.
  struct Figures {
    double mean_error = 0.0;
    double failures = 0.0;
  };
  auto figures = [](double density) {
    Figures f;
    int ok = 0, total = 0;
    for (unsigned seed = 1; seed <= 8; ++seed) {
      const auto trunks = row_trunks(2, 40, 4.0, 2.5, 0.0, density, 0.08, seed);
      for (double x = 5.0; x <= 90.0; x += 1.0) {
        ++total;
        const auto est = estimate_midline(trunks, {x, 2.0, 0.0}, {}, seed * 1000 + total);
        if (!est.ok) continue;
        ++ok;
        f.mean_error += std::abs(est.point.y() - 2.0);
      }
    }
    f.mean_error /= std::max(ok, 1);
    f.failures = 1.0 - static_cast<double>(ok) / total;
    return f;
  };
  const Figures full = figures(1.0), sparse = figures(0.5), sparser = figures(0.3);
  EXPECT_LT(full.failures, 0.02);
  EXPECT_LT(full.failures, sparse.failures);
  EXPECT_LT(sparse.failures, sparser.failures);
  EXPECT_LT(full.mean_error, sparse.mean_error);
  EXPECT_LT(full.mean_error, 0.1);
}

/// A map of `trunks` with the cost model of the map builder: lethal inside a trunk, a linear
/// fall-off to 0 at d_max beyond it.
OrchardMap map_of(const std::vector<Eigen::Vector2d>& trunks, double radius = 0.1,
                  double d_max = 1.0) {
  OrchardMap m;
  Eigen::Vector2d lo = trunks.front(), hi = trunks.front();
  for (const auto& t : trunks) {
    lo = lo.cwiseMin(t);
    hi = hi.cwiseMax(t);
  }
  GridGeometry g;
  g.resolution_m = 0.1;
  g.origin_x_m = lo.x() - 8.0;
  g.origin_y_m = lo.y() - 8.0;
  g.width = static_cast<int>(std::ceil((hi.x() - lo.x() + 16.0) / g.resolution_m));
  g.height = static_cast<int>(std::ceil((hi.y() - lo.y() + 16.0) / g.resolution_m));
  m.cost = CostMap(g, cost::kFree);
  for (int row = 0; row < g.height; ++row) {
    for (int col = 0; col < g.width; ++col) {
      const Eigen::Vector2d c = g.cell_center(col, row);
      double d = 1e9;
      for (const auto& t : trunks) d = std::min(d, (t - c).norm() - radius);
      if (d <= 0.0) {
        m.cost.at(col, row) = cost::kLethal;
      } else if (d < d_max) {
        m.cost.at(col, row) = static_cast<std::uint8_t>(std::lround(252.0 * (1.0 - d / d_max)));
      }
    }
  }
  for (const auto& t : trunks) m.trunks.push_back({t, radius, 50});
  return m;
}

TEST(Ransac, FollowsTheMidlineAndTurnsInTheHeadland) {
  // Three rows along +x at y = 0, 4, 8, trees every 2.5 m from x = 0 to 40.
  const auto trunks = row_trunks(3, 17, 4.0, 2.5);
  OrchardMap map = map_of(trunks);
  for (int k = 0; k < 3; ++k) map.rows.push_back({{{0.0, 4.0 * k}, {40.0, 4.0 * k}}, {}});
  // Start in the west headland beside corridor 0, via points choosing corridor 0 then corridor 1,
  // goal in the west headland beside corridor 1: a U-turn around the east end of the middle row.
  const Pose2D start{-4.0, 0.5, 0.0}, goal{-4.0, 7.0, kPi};
  const std::vector<Eigen::Vector2d> via{{36.0, 2.0}, {20.0, 6.0}};
  const PlanResult r = ransac_midline_plan(map, start, goal, via);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GT(r.poses.size(), 100u);
  EXPECT_NEAR(r.poses.front().x, start.x, 1e-9);
  EXPECT_NEAR(r.poses.front().y, start.y, 1e-9);
  EXPECT_NEAR(r.poses.back().x, goal.x, 1e-9);
  EXPECT_NEAR(r.poses.back().y, goal.y, 1e-9);
  EXPECT_TRUE(r.fallback_legs.empty());
  for (std::size_t i = 1; i < r.poses.size(); ++i) {
    EXPECT_LE(std::hypot(r.poses[i].x - r.poses[i - 1].x, r.poses[i].y - r.poses[i - 1].y),
              0.05 + 1e-9);
  }
  // Row-center error inside the corridors, away from the ends (the row follower's part).
  const Polyline2D path = path_points(r.poses);
  const std::vector<Polyline2D> inner{{{5.0, 2.0}, {35.0, 2.0}}, {{5.0, 6.0}, {35.0, 6.0}}};
  const PathMetrics m = evaluate_path(path, inner, trunks, {}, {}, {});
  EXPECT_LT(m.error.max, 0.1);
  EXPECT_GT(m.clearance.min, 1.8);
  EXPECT_GT(m.min_trunk_distance_m, 0.1);  // never inside a trunk, headland turns included
  // No crossing of a row line, and never a lethal cell.
  std::vector<Polyline2D> rows;
  for (int k = 0; k < 3; ++k) rows.push_back({{0.0, 4.0 * k}, {40.0, 4.0 * k}});
  EXPECT_EQ(count_crossings(path, rows), 0);
  for (const auto& p : r.poses) {
    const auto cell = map.cost.geometry.world_to_cell(p.x, p.y);
    ASSERT_TRUE(cell.has_value());
    EXPECT_LT(map.cost.at(cell->x(), cell->y()), cost::kLethal);
  }
  // Deterministic.
  const PlanResult again = ransac_midline_plan(map, start, goal, via);
  ASSERT_EQ(again.poses.size(), r.poses.size());
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    EXPECT_EQ(again.poses[i].x, r.poses[i].x);
    EXPECT_EQ(again.poses[i].y, r.poses[i].y);
  }
}

TEST(Ransac, WholeFollowerErrorRisesAsDensityFalls) {
  // The same U-turn route over three seeds per density, trunk positions with 8 cm noise: the
  // mean row-center error inside the corridors grows as trees go missing.
  auto mean_error = [](double density) {
    double sum = 0.0;
    int n = 0;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const auto trunks = row_trunks(3, 17, 4.0, 2.5, 0.0, density, 0.08, seed);
      OrchardMap map = map_of(trunks);
      for (int k = 0; k < 3; ++k) map.rows.push_back({{{0.0, 4.0 * k}, {40.0, 4.0 * k}}, {}});
      const PlanResult r =
          ransac_midline_plan(map, {-4.0, 2.5, 0.0}, {-4.0, 6.5, kPi}, {{36.0, 2.0}, {20.0, 6.0}});
      EXPECT_TRUE(r.ok()) << r.message;
      if (!r.ok()) continue;
      const std::vector<Polyline2D> inner{{{5.0, 2.0}, {35.0, 2.0}}, {{5.0, 6.0}, {35.0, 6.0}}};
      const PathMetrics m = evaluate_path(path_points(r.poses), inner, trunks, {}, {}, {});
      sum += m.error.mean;
      ++n;
    }
    return sum / std::max(n, 1);
  };
  const double full = mean_error(1.0), sparse = mean_error(0.4);
  EXPECT_LT(full, 0.1);
  EXPECT_LT(full, sparse);
}

TEST(Ransac, StatusesForBadQueries) {
  const auto trunks = row_trunks(3, 17, 4.0, 2.5);
  const OrchardMap map = map_of(trunks);
  EXPECT_EQ(ransac_midline_plan(map, {-100.0, 0.0, 0.0}, {-4.0, 2.0, 0.0}, {}).status,
            PlanStatus::kStartOutsideMap);
  EXPECT_EQ(ransac_midline_plan(map, {-4.0, 2.0, 0.0}, {0.0, 0.0, 0.0}, {}).status,
            PlanStatus::kGoalOccupied);
  const auto bad_via = ransac_midline_plan(map, {-4.0, 2.0, 0.0}, {-4.0, 6.0, 0.0}, {{5.0, 4.0}});
  EXPECT_EQ(bad_via.status, PlanStatus::kInvalidVia);
  EXPECT_NE(bad_via.message.find("via[0]"), std::string::npos);
  RansacConfig bad;
  bad.step_m = 0.0;
  try {
    ransac_midline_plan(map, {-4.0, 2.0, 0.0}, {-4.0, 6.0, 0.0}, {}, bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace agronav
