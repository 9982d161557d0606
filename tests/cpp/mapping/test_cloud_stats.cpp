// SPDX-License-Identifier: Apache-2.0
// The slam presets against the figures of a real LIO-SAM orchard map, their layout (runs of
// missing trees, voxel leaf, ground holes), and cloud_stats on known clouds and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "agronav/mapping/cloud_stats.hpp"
#include "agronav/eval/synthetic.hpp"

namespace agronav {
namespace {

std::vector<Eigen::Vector2d> centres(const OrchardTruth& truth) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& t : truth.trees) out.push_back(t.center_m);
  return out;
}

struct Figure {
  const char* name;
  double CloudStats::*member;
};

const std::vector<Figure> kFigures = {
    {"points_per_m2", &CloudStats::points_per_m2},
    {"ground_points_per_m2", &CloudStats::ground_points_per_m2},
    {"ground_empty_cell_fraction", &CloudStats::ground_empty_cell_fraction},
    {"ground_nn_median_m", &CloudStats::ground_nn_median_m},
    {"band_points_median", &CloudStats::band_points_median},
    {"band_points_min", &CloudStats::band_points_min},
    {"band_spread_rms_median_m", &CloudStats::band_spread_rms_median_m},
    {"centroid_offset_median_m", &CloudStats::centroid_offset_median_m},
    {"centroid_offset_p90_m", &CloudStats::centroid_offset_p90_m},
    {"band_non_trunk_fraction", &CloudStats::band_non_trunk_fraction},
    {"canopy_points_median", &CloudStats::canopy_points_median},
    {"bbox_to_block", &CloudStats::bbox_to_block},
};

TEST(SlamPresets, MatchTheRealLioSamFiguresWithinAFactorOfOneAndAHalf) {
  // Each figure's median over seeds within a factor of 1.5 of the real map's. The fewest band
  // points at any trunk is a floor ("at least 5 for every tree"): only its lower side counts.
  const CloudStats real = lio_sam_apple_reference();
  std::vector<CloudStats> runs;
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    OrchardSpec spec = orchard_preset("slam");
    spec.seed = seed;
    const SyntheticOrchard o = simulate_orchard(spec);
    runs.push_back(cloud_stats(o.cloud, centres(o.truth)));
  }
  for (const Figure& f : kFigures) {
    std::vector<double> v;
    for (const CloudStats& s : runs) v.push_back(s.*(f.member));
    std::sort(v.begin(), v.end());
    const double ratio = v[v.size() / 2] / real.*(f.member);
    std::cout << "[ realism  ] " << f.name << ": " << v[v.size() / 2] << " (real "
              << real.*(f.member) << ", ratio " << ratio << ")\n";
    EXPECT_GE(ratio, 1.0 / 1.5) << f.name;
    if (f.member != &CloudStats::band_points_min) {
      EXPECT_LE(ratio, 1.5) << f.name;
    }
  }
}

TEST(SlamPresets, TreeDensitiesAndRunsOfAtMostFourMissingTrees) {
  for (const auto& [name, density] :
       std::vector<std::pair<std::string, double>>{{"slam", 1.0}, {"slam_sparse", 0.7},
                                                   {"slam_half", 0.5}}) {
    for (const std::uint64_t seed : {1u, 5u, 9u}) {
      OrchardSpec spec = orchard_preset(name);
      spec.seed = seed;
      spec.voxel_leaf_m = 0.0;
      spec.far_structures_m = 0.0;
      const SyntheticOrchard o = simulate_orchard(spec);
      const OrchardBlockSpec& b = spec.blocks[0];
      const int positions = b.rows * b.trees_per_row;
      EXPECT_EQ(static_cast<long>(o.truth.trees.size()), std::lround(density * positions)) << name;
      // Positions held, per row (drift moves the points, never the truth).
      std::set<std::pair<int, int>> held;
      for (const auto& t : o.truth.trees) {
        const int k = static_cast<int>(std::lround(t.center_m.x() / b.tree_spacing_m));
        EXPECT_NEAR(t.center_m.x(), k * b.tree_spacing_m, 1e-9);
        held.insert({t.row, k});
      }
      int longest = 0;
      for (int r = 0; r < b.rows; ++r) {
        int run = 0;
        for (int k = 0; k < b.trees_per_row; ++k) {
          run = held.count({r, k}) ? 0 : run + 1;
          longest = std::max(longest, run);
        }
      }
      EXPECT_LE(longest, 4) << name << " seed " << seed;
      if (density < 1.0) {
        EXPECT_GE(longest, 2) << name << " seed " << seed;
      }
    }
  }
}

TEST(SlamPresets, VoxelLeafKeepsOnePointPerVoxel) {
  OrchardSpec spec = orchard_preset("slam_half");
  spec.far_structures_m = 0.0;
  const SyntheticOrchard o = simulate_orchard(spec);
  std::set<std::tuple<long, long, long>> voxels;
  for (Eigen::Index i = 0; i < o.cloud.rows(); ++i) {
    voxels.insert({std::lround(std::floor(o.cloud(i, 0) / spec.voxel_leaf_m)),
                   std::lround(std::floor(o.cloud(i, 1) / spec.voxel_leaf_m)),
                   std::lround(std::floor(o.cloud(i, 2) / spec.voxel_leaf_m))});
  }
  // A centroid stays in its voxel (float rounding can move one across a face).
  EXPECT_GE(static_cast<double>(voxels.size()), 0.999 * static_cast<double>(o.cloud.rows()));
  spec.voxel_leaf_m = 0.0;
  EXPECT_GT(simulate_orchard(spec).cloud.rows(), o.cloud.rows());
}

TEST(SlamPresets, GroundDensityAndHolesAreTheSpecs) {
  OrchardSpec spec = orchard_preset("slam");
  spec.voxel_leaf_m = 0.0;
  spec.far_structures_m = 0.0;
  spec.ground_hole_fraction = 0.0;
  for (const double g : {5.0, 25.0}) {
    spec.ground_points_per_m2 = g;
    const SyntheticOrchard o = simulate_orchard(spec);
    const CloudStats s = cloud_stats(o.cloud, centres(o.truth));
    // Ground points plus the low clutter (grass, the trunks' feet) counted as ground.
    EXPECT_GE(s.ground_points_per_m2, g) << g;
    EXPECT_LE(s.ground_points_per_m2, g + 4.0) << g;
  }
  spec.ground_hole_fraction = 0.5;
  spec.ground_points_per_m2 = 25.0;
  const CloudStats holes = cloud_stats(simulate_orchard(spec).cloud, {});
  EXPECT_GT(holes.ground_empty_cell_fraction, 0.15);
}

TEST(CloudStats, CountsAKnownCloud) {
  // 10 × 10 m of ground at 0.1 m spacing (100 points per m²), one 0.1 m trunk at (5, 5).
  std::vector<float> pts;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) pts.insert(pts.end(), {0.05f + 0.1f * i, 0.05f + 0.1f * j, 0.f});
  }
  for (int k = 0; k < 60; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / 12.0;
    pts.insert(pts.end(), {static_cast<float>(5.0 + 0.1 * std::cos(a)),
                           static_cast<float>(5.0 + 0.1 * std::sin(a)),
                           static_cast<float>(0.31 + 0.1 * (k / 12))});
  }
  PointCloud cloud(static_cast<Eigen::Index>(pts.size() / 3), 3);
  std::copy(pts.begin(), pts.end(), cloud.data());
  CloudStatsConfig config;
  config.margin_m = 2.0;
  const CloudStats s = cloud_stats(cloud, {Eigen::Vector2d(5.0, 5.0)}, config);
  EXPECT_NEAR(s.block_area_m2, 16.0, 1e-9);
  EXPECT_NEAR(s.ground_points_per_m2, 100.0, 1.0);
  EXPECT_NEAR(s.ground_empty_cell_fraction, 0.0, 1e-12);
  EXPECT_NEAR(s.ground_nn_median_m, 0.1, 1e-4);
  EXPECT_EQ(s.band_points_median, 60.0);  // five rings, 0.31-0.71 m up
  EXPECT_NEAR(s.band_spread_rms_median_m, 0.1, 1e-3);
  EXPECT_NEAR(s.centroid_offset_median_m, 0.0, 1e-3);
  EXPECT_NEAR(s.band_non_trunk_fraction, 0.0, 1e-12);
  EXPECT_NEAR(s.bbox_to_block, 99.0 * 0.1 * 99.0 * 0.1 / 16.0, 0.01);
}

TEST(CloudStats, BadInputIsRejectedNamingIt) {
  const PointCloud empty(0, 3);
  EXPECT_THROW(cloud_stats(empty, {}), std::invalid_argument);
  PointCloud one(1, 3);
  one << 0.f, 0.f, 0.f;
  CloudStatsConfig bad;
  bad.band_max_m = 0.1;
  try {
    cloud_stats(one, {}, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("band_max_m"), std::string::npos) << e.what();
  }
  try {
    cloud_stats(one, {Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0)});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trunks"), std::string::npos) << e.what();
  }
}

TEST(Truth, TrunksReadBackFromJson) {
  const auto o = simulate_orchard(orchard_preset("small"));
  const auto back = truth_trunks_from_json(truth_to_json(o.truth), "t.json");
  ASSERT_EQ(back.size(), o.truth.trees.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_NEAR((back[i] - o.truth.trees[i].center_m).norm(), 0.0, 1e-12);
  }
  try {
    truth_trunks_from_json("{\"trunks\": [{\"x\": 1}]}", "t.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("t.json: trunks[0]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(truth_trunks_from_json("not json", "t.json"), std::invalid_argument);
}

}  // namespace
}  // namespace agronav
