// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "agronav/core/geometry.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

const Polyline2D kL{{0.0, 0.0}, {3.0, 0.0}, {3.0, 1.0}};  // an L of length 4

TEST(Geometry, LengthAndDistance) {
  EXPECT_DOUBLE_EQ(polyline_length(kL), 4.0);
  Eigen::Vector2d nearest;
  EXPECT_DOUBLE_EQ(distance_to_polyline({1.0, -0.5}, kL, &nearest), 0.5);
  EXPECT_TRUE(nearest.isApprox(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_DOUBLE_EQ(distance_to_polyline({4.0, 0.5}, kL), 1.0);
  EXPECT_TRUE(std::isinf(distance_to_polyline({0.0, 0.0}, {})));
}

TEST(Geometry, PointAtFractionOfArcLength) {
  EXPECT_TRUE(point_at_fraction(kL, 0.0).isApprox(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(point_at_fraction(kL, 0.5).isApprox(Eigen::Vector2d(2.0, 0.0)));
  EXPECT_TRUE(point_at_fraction(kL, 0.875).isApprox(Eigen::Vector2d(3.0, 0.5)));
  EXPECT_TRUE(point_at_fraction(kL, 7.0).isApprox(Eigen::Vector2d(3.0, 1.0)));  // clamped
  EXPECT_NE(test::invalid_argument_message([] { point_at_fraction({}, 0.5); }).find("empty"),
            std::string::npos);
}

TEST(Geometry, DouglasPeuckerKeepsCornersAndDropsCollinearPoints) {
  Polyline2D line;
  for (int k = 0; k <= 10; ++k) line.emplace_back(0.3 * k, 0.001 * (k % 2));  // 1 mm zig-zag
  line.emplace_back(3.0, 2.0);                                                // a corner
  const Polyline2D kept = simplify_polyline(line, 0.01);
  EXPECT_EQ(kept, (Polyline2D{line[0], line[10], line[11]}));
  EXPECT_EQ(simplify_polyline(line, 0.0).size(), line.size());  // every point deviates
}

TEST(Geometry, DouglasPeuckerKeepsAPointWhereTheShortcutIsRefused) {
  // A square detour around an obstacle: within tolerance 2 m every inner point could go, but the
  // shortcut through the obstacle's centre is refused, so the corners that avoid it stay.
  const Polyline2D line{{0, 0}, {0, 1}, {1, 1}, {2, 1}, {2, 0}};
  const auto through_obstacle = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return distance_to_segment({1.0, 0.2}, a, b) > 0.4;
  };
  SimplifyBuffers buffers;
  Polyline2D out;
  simplify_polyline_into(line, 2.0, through_obstacle, &buffers, &out);
  EXPECT_EQ(out.front(), line.front());
  EXPECT_EQ(out.back(), line.back());
  EXPECT_GT(out.size(), 2u);
  for (std::size_t k = 1; k < out.size(); ++k) EXPECT_TRUE(through_obstacle(out[k - 1], out[k]));
  EXPECT_EQ(simplify_polyline(line, 2.0).size(), 2u);  // without the condition: the chord
}

}  // namespace
}  // namespace agronav
