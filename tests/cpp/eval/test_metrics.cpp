// SPDX-License-Identifier: Apache-2.0
// The paper's metrics on hand-computed cases: two corridors between three rows along +x.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "agronav/eval/metrics.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

constexpr double kTreeSpacing = 2.5;
constexpr double kRowSpacing = 4.0;
constexpr int kTrees = 11;  // x = 0, 2.5, ..., 25: the 11 reference points fall on tree positions

/// Rows at y = 0, 4, 8 with trees every 2.5 m from x = 0 to x = 25; corridors at y = 2 and 6.
OrchardTruth three_rows(double radius = 0.1) {
  OrchardTruth t;
  for (int r = 0; r < 3; ++r) {
    const double y = r * kRowSpacing;
    for (int i = 0; i < kTrees; ++i) {
      t.trees.push_back({Eigen::Vector2d(i * kTreeSpacing, y), radius, 0, r});
    }
    t.rows.push_back({0, {Eigen::Vector2d(0.0, y), Eigen::Vector2d(25.0, y)}});
  }
  for (int c = 0; c < 2; ++c) {
    const double y = c * kRowSpacing + 0.5 * kRowSpacing;
    t.corridors.push_back(
        {0, c, c + 1, {Eigen::Vector2d(0.0, y), Eigen::Vector2d(25.0, y)}, kRowSpacing});
  }
  return t;
}

Polyline2D line(double x0, double y0, double x1, double y1, int n = 200) {
  Polyline2D out;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    out.emplace_back(x0 + t * (x1 - x0), y0 + t * (y1 - y0));
  }
  return out;
}

TEST(Metrics, StraightPathOffsetByThirtyCentimetres) {
  const auto truth = three_rows();
  const auto path = line(-5.0, 2.3, 30.0, 2.3);
  const PathMetrics m = evaluate_path(path, truth, std::vector<int>{0});
  ASSERT_EQ(m.errors_m.size(), 11u);
  for (double e : m.errors_m) EXPECT_NEAR(e, 0.3, 1e-9);
  EXPECT_NEAR(m.error.mean, 0.3, 1e-9);
  EXPECT_NEAR(m.error.std, 0.0, 1e-9);
  EXPECT_NEAR(m.error.max, 0.3, 1e-9);
  // Where the path passes each reference point it is at y = 2.3; the nearest trunk is the one at
  // the same x in the row at y = 4: 1.7 m.
  for (double c : m.clearances_m) EXPECT_NEAR(c, 1.7, 1e-9);
  EXPECT_NEAR(m.clearance.min, 1.7, 1e-9);
  EXPECT_NEAR(m.length_m, 35.0, 1e-9);
  EXPECT_NEAR(m.min_trunk_distance_m, 1.7, 1e-9);
  EXPECT_NEAR(m.min_trunk_surface_m, 1.6, 1e-9);
  EXPECT_EQ(m.row_crossings, 0);
  // The reference points are the tree positions' x on the centerline y = 2.
  for (int k = 0; k < 11; ++k) {
    EXPECT_NEAR(m.reference_points[k].x(), k * 2.5, 1e-9);
    EXPECT_NEAR(m.reference_points[k].y(), 2.0, 1e-9);
  }
}

TEST(Metrics, PathOnTheCenterlineHasZeroErrorAndHalfSpacingClearance) {
  const auto truth = three_rows();
  const PathMetrics m = evaluate_path(line(0.0, 6.0, 25.0, 6.0), truth, std::vector<int>{1});
  EXPECT_NEAR(m.error.max, 0.0, 1e-12);
  EXPECT_NEAR(m.clearance.mean, 2.0, 1e-9);
  EXPECT_NEAR(m.clearance.std, 0.0, 1e-9);
}

TEST(Metrics, DiagonalPathAcrossTheCorridor) {
  // From (0, 1) to (25, 3): the lateral offset at tree k is |0.2 k − 1|, and the distance to the
  // path is that offset times cos(atan(2/25)).
  const auto truth = three_rows();
  const PathMetrics m = evaluate_path(line(0.0, 1.0, 25.0, 3.0, 1), truth, std::vector<int>{0});
  const double c = std::cos(std::atan(2.0 / 25.0));
  EXPECT_NEAR(m.error.max, 1.0 * c, 1e-9);
  EXPECT_NEAR(m.error.min, 0.0, 1e-9);
  EXPECT_NEAR(m.error.mean, 6.0 / 11.0 * c, 1e-9);
  double var = 0.0;
  for (int k = 0; k <= 10; ++k) {
    const double e = std::abs(0.2 * k - 1.0) * c;
    var += (e - m.error.mean) * (e - m.error.mean);
  }
  EXPECT_NEAR(m.error.std, std::sqrt(var / 11.0), 1e-9);
  EXPECT_NEAR(m.length_m, std::hypot(25.0, 2.0), 1e-9);
}

TEST(Metrics, CountsRowCrossings) {
  const auto truth = three_rows();
  // Straight up across the middle row (y = 4) and the top row (y = 8).
  EXPECT_EQ(evaluate_path(line(5.1, 2.0, 5.1, 10.0), truth, std::vector<int>{}).row_crossings, 2);
  // A zig-zag across the middle row and back.
  const Polyline2D zigzag{{3.0, 2.0}, {4.0, 6.0}, {5.0, 2.0}};
  EXPECT_EQ(evaluate_path(zigzag, truth, std::vector<int>{}).row_crossings, 2);
  // Around the end of the middle row: no crossing.
  const Polyline2D around{{20.0, 2.0}, {27.0, 2.0}, {27.0, 6.0}, {20.0, 6.0}};
  EXPECT_EQ(evaluate_path(around, truth, std::vector<int>{}).row_crossings, 0);
}

TEST(Metrics, FindsTraversedCorridors) {
  const auto truth = three_rows();
  EXPECT_EQ(traversed_corridors(line(-3.0, 2.2, 28.0, 2.2), truth.corridors),
            (std::vector<int>{0}));
  // Along the headland, across both corridor ends: neither is traversed.
  EXPECT_TRUE(traversed_corridors(line(-3.0, 0.0, -3.0, 8.0), truth.corridors).empty());
  // A serpentine through both.
  const Polyline2D serpentine{{-3.0, 2.0}, {28.0, 2.0}, {28.0, 6.0}, {-3.0, 6.0}};
  EXPECT_EQ(traversed_corridors(serpentine, truth.corridors), (std::vector<int>{0, 1}));
  // Found corridors give the same metrics as explicit ones.
  const auto found = evaluate_path(serpentine, truth);
  const auto given = evaluate_path(serpentine, truth, std::vector<int>{0, 1});
  EXPECT_EQ(found.corridors, given.corridors);
  EXPECT_EQ(found.errors_m, given.errors_m);
  EXPECT_EQ(found.errors_m.size(), 22u);
}

TEST(Metrics, CoverageIsTheFractionOfTheCenterlineFollowed) {
  const auto truth = three_rows();
  const double cov =
      corridor_coverage(line(0.0, 2.0, 12.5, 2.0), truth.corridors[0].centerline, 2.0, 0.25);
  // Points up to x = 12.5 + 2.0 lie within 2 m of the path end: 14.5 / 25 of the centerline.
  EXPECT_NEAR(cov, 14.5 / 25.0, 0.02);
  PathMetricsConfig strict;
  strict.min_coverage = 0.8;
  EXPECT_TRUE(traversed_corridors(line(0.0, 2.0, 12.5, 2.0), truth.corridors, strict).empty());
  PathMetricsConfig loose;
  loose.min_coverage = 0.5;
  EXPECT_EQ(traversed_corridors(line(0.0, 2.0, 12.5, 2.0), truth.corridors, loose),
            (std::vector<int>{0}));
}

TEST(Metrics, ReferencePointsFollowACurvedCenterline) {
  // An L-shaped centerline 10 m + 10 m: 5 points at arc lengths 0, 5, 10, 15, 20.
  const Polyline2D l{{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}};
  const auto pts = reference_points(l, 5);
  ASSERT_EQ(pts.size(), 5u);
  EXPECT_TRUE(pts[1].isApprox(Eigen::Vector2d(5.0, 0.0)));
  EXPECT_TRUE(pts[2].isApprox(Eigen::Vector2d(10.0, 0.0)));
  EXPECT_TRUE(pts[3].isApprox(Eigen::Vector2d(10.0, 5.0)));
  EXPECT_TRUE(pts[4].isApprox(Eigen::Vector2d(10.0, 10.0)));
}

TEST(Metrics, ClearanceProfileAndSummary) {
  const std::vector<Eigen::Vector2d> trunks{{0.0, 0.0}, {10.0, 0.0}};
  const auto prof = clearance_profile({{0.0, 3.0}, {5.0, 0.0}, {10.0, 4.0}}, trunks);
  ASSERT_EQ(prof.size(), 3u);
  EXPECT_NEAR(prof[0], 3.0, 1e-12);
  EXPECT_NEAR(prof[1], 5.0, 1e-12);
  EXPECT_NEAR(prof[2], 4.0, 1e-12);
  const Summary s = summarize({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(summarize({}).count, 0);
}

TEST(Metrics, BadInputNamesTheInput) {
  const auto truth = three_rows();
  EXPECT_NE(
      test::invalid_argument_message([&] { evaluate_path(Polyline2D{}, truth); }).find("path"),
      std::string::npos);
  EXPECT_NE(test::invalid_argument_message([&] {
              evaluate_path(line(0, 2, 25, 2), truth, std::vector<int>{5});
            }).find("corridors"),
            std::string::npos);
  EXPECT_NE(test::invalid_argument_message([&] {
              clearance_profile(line(0, 2, 25, 2), {});
            }).find("trunks"),
            std::string::npos);
  PathMetricsConfig bad;
  bad.points_per_corridor = 0;
  EXPECT_NE(test::invalid_argument_message([&] {
              evaluate_path(line(0, 2, 25, 2), truth, std::vector<int>{0}, bad);
            }).find("points_per_corridor"),
            std::string::npos);
  const Polyline2D nan_path{{0.0, 0.0}, {std::nan(""), 1.0}};
  EXPECT_NE(
      test::invalid_argument_message([&] { evaluate_path(nan_path, truth); }).find("not finite"),
      std::string::npos);
}

}  // namespace
}  // namespace agronav

namespace agronav {
namespace {

TEST(MetricsOnSimulatedOrchard, CenterlinesAreExactAndFoundAsTraversed) {
  OrchardSpec spec = orchard_preset("small");
  spec.density = 0.7;
  const SyntheticOrchard orchard = simulate_orchard(spec);
  const OrchardTruth& truth = orchard.truth;
  ASSERT_GE(truth.corridors.size(), 2u);
  for (std::size_t k = 0; k < truth.corridors.size(); ++k) {
    const auto& c = truth.corridors[k];
    const PathMetrics m = evaluate_path(c.centerline, truth);
    EXPECT_EQ(m.corridors, (std::vector<int>{static_cast<int>(k)}));
    EXPECT_LT(m.error.max, 1e-9);
    EXPECT_EQ(m.row_crossings, 0);
    // No trunk is nearer to the centerline than half the row spacing (up to position noise).
    EXPECT_GE(m.clearance.min, 0.5 * c.spacing_m - 3.0 * spec.trunk_position_noise_m - 1e-6);
    EXPECT_GE(m.min_trunk_distance_m, 0.5 * c.spacing_m - 3.0 * spec.trunk_position_noise_m - 1e-6);
  }
  // Straight across the block from the first corridor to the last crosses every inner row once.
  const auto& first = truth.corridors.front().centerline;
  const auto& last = truth.corridors.back().centerline;
  const Eigen::Vector2d a = 0.5 * (first.front() + first.back());
  const Eigen::Vector2d b = 0.5 * (last.front() + last.back());
  const PathMetrics across = evaluate_path({a, b}, truth, std::vector<int>{});
  EXPECT_EQ(across.row_crossings, static_cast<int>(truth.corridors.size()) - 1);
}

}  // namespace
}  // namespace agronav

namespace agronav {
namespace {

TEST(Metrics, RowsCountFromTheirFirstToTheirLastStandingTree) {
  OrchardTruth t;
  // Two rows at y = 0 and y = 4 along x ∈ [0, 25]; the top row has lost its trees beyond x = 15,
  // and the tree at x = 7.5 (a gap inside the row).
  for (int i = 0; i <= 10; ++i) {
    t.trees.push_back({Eigen::Vector2d(2.5 * i, 0.0), 0.1, 0, 0});
    if (2.5 * i <= 15.0 && i != 3) t.trees.push_back({Eigen::Vector2d(2.5 * i, 4.0), 0.1, 0, 1});
  }
  t.rows.push_back({0, {{0.0, 0.0}, {25.0, 0.0}}});
  t.rows.push_back({0, {{0.0, 4.0}, {25.0, 4.0}}});
  t.corridors.push_back({0, 0, 1, {{0.0, 2.0}, {25.0, 2.0}}, 4.0});
  const auto ext = row_extent(t.rows[1].line, {{0.0, 4.1}, {15.0, 3.9}, {5.0, 4.0}});
  ASSERT_EQ(ext.size(), 2u);
  EXPECT_TRUE(ext.front().isApprox(Eigen::Vector2d(0.0, 4.0)));
  EXPECT_TRUE(ext.back().isApprox(Eigen::Vector2d(15.0, 4.0)));
  EXPECT_TRUE(row_extent(t.rows[1].line, {}).empty());
  // Across the top row beyond its last standing tree: no crossing; through the inner gap: one.
  EXPECT_EQ(evaluate_path({{20.0, 2.0}, {20.0, 6.0}}, t, std::vector<int>{}).row_crossings, 0);
  EXPECT_EQ(evaluate_path({{7.5, 2.0}, {7.5, 6.0}}, t, std::vector<int>{}).row_crossings, 1);
}

}  // namespace
}  // namespace agronav
