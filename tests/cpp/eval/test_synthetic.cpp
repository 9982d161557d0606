// SPDX-License-Identifier: Apache-2.0
// Synthetic orchards (determinism, truth geometry, presets, bad specs) and the ground model.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/mapping/ground.hpp"
#include "agronav/eval/synthetic.hpp"

namespace agronav {
namespace {

TEST(Synthetic, SameSeedSameOrchardOtherSeedOtherOrchard) {
  OrchardSpec spec = orchard_preset("small");
  const auto a = simulate_orchard(spec);
  const auto b = simulate_orchard(spec);
  ASSERT_EQ(a.cloud.rows(), b.cloud.rows());
  EXPECT_TRUE(a.cloud == b.cloud);
  EXPECT_EQ(truth_to_json(a.truth), truth_to_json(b.truth));
  spec.seed = 2;
  const auto c = simulate_orchard(spec);
  EXPECT_FALSE(c.cloud.rows() == a.cloud.rows() && c.cloud == a.cloud);
}

TEST(Synthetic, DensityKeepsTheExactFractionOfTrees) {
  OrchardSpec spec = orchard_preset("flat");
  spec.point_spacing_m = 0.2;
  spec.density = 0.7;
  const auto o = simulate_orchard(spec);
  EXPECT_EQ(o.truth.trees.size(), 224u);  // round(0.7 · 8 · 40)
  EXPECT_EQ(o.truth.rows.size(), 8u);
  EXPECT_EQ(o.truth.corridors.size(), 7u);
}

TEST(Synthetic, TreesLieOnTheirRowsAndCorridorsMidway) {
  for (const char* name : {"rotated", "curved", "two_blocks"}) {
    OrchardSpec spec = orchard_preset(name);
    spec.point_spacing_m = 0.25;
    spec.trunk_position_noise_m = 0.0;
    const auto o = simulate_orchard(spec);
    // Every tree on its row's true line (rows are numbered per block, in block order).
    std::vector<int> first_row;
    for (std::size_t i = 0; i < o.truth.rows.size(); ++i) {
      if (i == 0 || o.truth.rows[i].block != o.truth.rows[i - 1].block) {
        first_row.push_back(static_cast<int>(i));
      }
    }
    for (const auto& t : o.truth.trees) {
      const auto& row = o.truth.rows[first_row[t.block] + t.row];
      EXPECT_EQ(row.block, t.block);
      EXPECT_LT(distance_to_polyline(t.center_m, row.line), 0.005) << name;
    }
    // Corridor centrelines lie half a spacing from both rows.
    for (const auto& c : o.truth.corridors) {
      for (const auto& p : c.centerline) {
        EXPECT_NEAR(distance_to_polyline(p, o.truth.rows[c.row_a].line), 0.5 * c.spacing_m, 0.01)
            << name;
        EXPECT_NEAR(distance_to_polyline(p, o.truth.rows[c.row_b].line), 0.5 * c.spacing_m, 0.01)
            << name;
      }
    }
  }
}

TEST(Synthetic, CurvedRowsFollowTheirRadius) {
  OrchardSpec spec = orchard_preset("curved");
  spec.point_spacing_m = 0.25;
  const auto o = simulate_orchard(spec);
  const auto& line = o.truth.rows[0].line;
  ASSERT_GT(line.size(), 100u);
  // Curvature from three points on the polyline: 1 / 150 m.
  const Eigen::Vector2d a = line.front(), b = line[line.size() / 2], c = line.back();
  const double area2 = std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  const double radius = (b - a).norm() * (c - b).norm() * (c - a).norm() / (2.0 * area2);
  EXPECT_NEAR(radius, 150.0, 0.5);
}

TEST(Synthetic, PointCountsScaleWithSpacing) {
  OrchardSpec spec = orchard_preset("default");
  const auto o = simulate_orchard(spec);
  EXPECT_GT(o.cloud.rows(), 900000);  // "near 1 M points" (1.12 M)
  EXPECT_LT(o.cloud.rows(), 1300000);
  EXPECT_TRUE(o.cloud.allFinite());
  spec.point_spacing_m *= 2.0;
  const auto coarse = simulate_orchard(spec);
  EXPECT_NEAR(double(coarse.cloud.rows()) / o.cloud.rows(), 0.25, 0.03);
}

TEST(Synthetic, PresetsAreKnownByName) {
  for (const auto& name : orchard_preset_names()) EXPECT_NO_THROW(orchard_preset(name));
  try {
    orchard_preset("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
  }
}

TEST(Synthetic, ImpossibleSpecsAreRejectedNamingTheField) {
  auto expect_field = [](OrchardSpec s, const std::string& field) {
    try {
      simulate_orchard(s);
      FAIL() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  OrchardSpec s = orchard_preset("small");
  s.density = 1.5;
  expect_field(s, "density");
  s = orchard_preset("small");
  s.blocks[0].rows = 0;
  expect_field(s, "rows");
  s = orchard_preset("small");
  s.point_spacing_m = 0.0;
  expect_field(s, "point_spacing_m");
  s = orchard_preset("small");
  s.blocks.clear();
  expect_field(s, "blocks");
}

TEST(Truth, JsonHoldsTrunksRowsAndCorridors) {
  const auto o = simulate_orchard(orchard_preset("small"));
  const std::string j = truth_to_json(o.truth);
  EXPECT_NE(j.find("\"trunks\""), std::string::npos);
  EXPECT_NE(j.find("\"rows\""), std::string::npos);
  EXPECT_NE(j.find("\"corridors\""), std::string::npos);
}

// ---- ground ------------------------------------------------------------------------------------

TEST(Ground, FollowsSlopeAndUndulationWithinFiveCentimetres) {
  OrchardSpec spec = orchard_preset("default");
  spec.ground_slope = 0.12;
  spec.undulation_m = 0.35;
  spec.undulation_wavelength_m = 15.0;
  spec.outlier_fraction = 0.01;
  spec.point_spacing_m = 0.1;
  const auto o = simulate_orchard(spec);
  const GroundModel g = estimate_ground(o.cloud);
  double sse = 0.0, worst = 0.0;
  int n = 0;
  for (double x = 0.0; x <= 97.5; x += 1.3) {
    for (double y = -1.0; y <= 29.0; y += 1.1) {
      const double e = g.height_at(x, y) - orchard_ground_height(spec, x, y);
      sse += e * e;
      worst = std::max(worst, std::abs(e));
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(sse / n), 0.05);
  EXPECT_LT(worst, 0.15);
}

TEST(Ground, SparseGroundUnderCanopyStaysOnTheGround) {
  // A SLAM-density map: 5 ground points per m² with holes, canopy, suckers and grass. In a row's
  // 1 m cells the canopy outnumbers the ground points, so a low quantile of all heights lands
  // on the canopy (0.28 m too high at the trees, on average); the rank cap keeps it lower.
  std::vector<double> errs;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    OrchardSpec spec = orchard_preset("slam_half");
    spec.seed = seed;
    spec.ground_points_per_m2 = 5.0;
    const auto o = simulate_orchard(spec);
    const GroundModel g = estimate_ground(o.cloud);
    for (const auto& t : o.truth.trees) {
      errs.push_back(g.height_at(t.center_m.x(), t.center_m.y()) -
                     orchard_ground_height(spec, t.center_m.x(), t.center_m.y()));
    }
  }
  double sum = 0.0, sq = 0.0;
  for (const double e : errs) {
    sum += e;
    sq += e * e;
  }
  const double n = static_cast<double>(errs.size());
  EXPECT_LT(sum / n, 0.2);
  EXPECT_LT(std::sqrt(sq / n), 0.22);
}

TEST(Ground, EmptyOrNonFiniteCloudIsRejected) {
  EXPECT_THROW(estimate_ground(PointCloud(0, 3)), std::invalid_argument);
  PointCloud nan(2, 3);
  nan.setConstant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_THROW(estimate_ground(nan), std::invalid_argument);
  GroundConfig bad;
  bad.cell_m = 0.0;
  PointCloud one(1, 3);
  one.setZero();
  EXPECT_THROW(estimate_ground(one, bad), std::invalid_argument);
}

TEST(Ground, HoleCellsTakeTheNearbyGround) {
  // Two patches of flat ground at z = 1 with a 6 m gap without points.
  PointCloud c(2 * 40 * 40, 3);
  Eigen::Index k = 0;
  for (int patch = 0; patch < 2; ++patch) {
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 40; ++j) c.row(k++) << 0.1f * i + patch * 10.0f, 0.1f * j, 1.0f;
    }
  }
  const GroundModel g = estimate_ground(c);
  EXPECT_NEAR(g.height_at(7.0, 2.0), 1.0, 1e-4);
  EXPECT_NEAR(g.height_at(-50.0, 2.0), 1.0, 1e-4);  // clamped at the border
}

TEST(Ground, FarStrayReturnsDoNotBlowUpTheGrid) {
  OrchardSpec spec = orchard_preset("small");
  spec.point_spacing_m = 0.1;
  const auto o = simulate_orchard(spec);
  PointCloud c(o.cloud.rows() + 2, 3);
  c.topRows(o.cloud.rows()) = o.cloud;
  c.row(o.cloud.rows()) << 40000.0f, -25000.0f, 3.0f;  // a reflection 47 km away
  c.row(o.cloud.rows() + 1) << -30000.0f, 20000.0f, -8.0f;
  const GroundModel g = estimate_ground(c);
  EXPECT_LT(static_cast<double>(g.width) * g.height, 1e5);
  EXPECT_NEAR(g.height_at(10.0, 5.0), orchard_ground_height(spec, 10.0, 5.0), 0.05);
}

}  // namespace
}  // namespace agronav
