// SPDX-License-Identifier: Apache-2.0
// Dubins and Reeds–Shepp curves: every word ends at the goal pose, the shortest Dubins curve is
// as long as OMPL's DubinsStateSpace says, and samples keep to the radius.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include "agronav/planning/curves.hpp"
#include "agronav/planning/plan_result.hpp"

namespace agronav {
namespace {

template <class Space>
double ompl_distance(const Pose2D& a, const Pose2D& b, double r) {
  Space space(r);
  auto* s1 = space.allocState()->template as<typename Space::StateType>();
  auto* s2 = space.allocState()->template as<typename Space::StateType>();
  s1->setXY(a.x, a.y);
  s1->setYaw(a.yaw_rad);
  s2->setXY(b.x, b.y);
  s2->setYaw(b.yaw_rad);
  const double d = space.distance(s1, s2);
  space.freeState(s1);
  space.freeState(s2);
  return d;
}

void expect_ends_at(const Curve& c, const Pose2D& from, const Pose2D& to) {
  const Pose2D e = curve_end(c, from);
  EXPECT_NEAR(e.x, to.x, 1e-6) << c.word();
  EXPECT_NEAR(e.y, to.y, 1e-6) << c.word();
  EXPECT_NEAR(std::remainder(e.yaw_rad - to.yaw_rad, 2 * M_PI), 0.0, 1e-6) << c.word();
}

TEST(Curves, EveryDubinsWordEndsAtTheGoalAndTheShortestMatchesOmpl) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-12.0, 12.0), yaw(-M_PI, M_PI), rad(0.5, 4.0);
  int words = 0;
  for (int k = 0; k < 500; ++k) {
    const Pose2D a{pos(rng), pos(rng), yaw(rng)}, b{pos(rng), pos(rng), yaw(rng)};
    const double r = rad(rng);
    const std::vector<Curve> cs = dubins_curves(a, b, r);
    ASSERT_FALSE(cs.empty());  // LSL and RSR always exist
    for (std::size_t i = 0; i < cs.size(); ++i) {
      expect_ends_at(cs[i], a, b);
      EXPECT_FALSE(cs[i].reverses());
      if (i > 0) {
        EXPECT_LE(cs[i - 1].length_m(), cs[i].length_m());
      }
      ++words;
    }
    EXPECT_NEAR(cs.front().length_m(), ompl_distance<ompl::base::DubinsStateSpace>(a, b, r), 1e-6);
  }
  EXPECT_GT(words, 500 * 4);  // most pairs have four or more words
}

TEST(Curves, ReedsSheppEndsAtTheGoalAndIsNeverLongerThanDubins) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-10.0, 10.0), yaw(-M_PI, M_PI), rad(0.5, 4.0);
  int reversing = 0;
  for (int k = 0; k < 500; ++k) {
    const Pose2D a{pos(rng), pos(rng), yaw(rng)}, b{pos(rng), pos(rng), yaw(rng)};
    const double r = rad(rng);
    const Curve c = reeds_shepp_curve(a, b, r);
    expect_ends_at(c, a, b);
    EXPECT_NEAR(c.length_m(), ompl_distance<ompl::base::ReedsSheppStateSpace>(a, b, r), 1e-6);
    EXPECT_LE(c.length_m(), dubins_curves(a, b, r).front().length_m() + 1e-9);
    reversing += c.reverses();
  }
  EXPECT_GT(reversing, 100);
}

TEST(Curves, SamplesAreEvenlySpacedAndKeepTheRadius) {
  const Pose2D a{0, 0, 0}, b{0, 4, M_PI};  // a U-turn into the next corridor, 4 m over
  const std::vector<Curve> cs = dubins_curves(a, b, 1.5);
  std::vector<signed char> dir;
  const std::vector<Pose2D> poses = sample_curve(cs.front(), a, 0.05, &dir);
  ASSERT_EQ(poses.size(), dir.size());
  for (std::size_t i = 1; i < poses.size(); ++i) {
    EXPECT_LE(std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y), 0.05 + 1e-9);
    EXPECT_EQ(dir[i], 1);
  }
  EXPECT_NEAR(poses.back().x, b.x, 1e-9);
  EXPECT_NEAR(poses.back().y, b.y, 1e-9);
  EXPECT_GE(tightest_turn(poses).first, 1.5 * 0.98);
  EXPECT_EQ(cs.front().word(), "LSL");
  // A turn onto the next corridor 2 m over needs a bulb at radius 1.5 m: the shortest word loops.
  const std::vector<Curve> bulb = dubins_curves(a, {0, 2, M_PI}, 1.5);
  EXPECT_GT(bulb.front().length_m(), M_PI * 1.5);
}

TEST(Curves, BadInputThrows) {
  EXPECT_THROW(dubins_curves({0, 0, 0}, {1, 1, 0}, 0.0), std::invalid_argument);
  EXPECT_THROW(reeds_shepp_curve({0, 0, NAN}, {1, 1, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(sample_curve(Curve{}, {0, 0, 0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace agronav
