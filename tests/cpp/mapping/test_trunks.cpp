// SPDX-License-Identifier: Apache-2.0
// Trunk detection against the truth of synthetic orchards, bad input, and real VLP-16 frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "agronav/core/geometry.hpp"
#include "agronav/core/io.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/trunks.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {


struct Score {
  double recall = 0.0, precision = 0.0, rmse_m = 0.0, radius_mae_m = 0.0;
  int matched = 0;
};

/// One-to-one matching of detections to true trees within `gate` (closest pairs first).
Score score(const std::vector<Trunk>& found, const OrchardTruth& truth, double gate = 0.3) {
  struct Pair {
    double d;
    std::size_t f, t;
  };
  std::vector<Pair> pairs;
  for (std::size_t f = 0; f < found.size(); ++f) {
    for (std::size_t t = 0; t < truth.trees.size(); ++t) {
      const double d = (found[f].center_m - truth.trees[t].center_m).norm();
      if (d <= gate) pairs.push_back({d, f, t});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<bool> fu(found.size()), tu(truth.trees.size());
  Score s;
  double sse = 0.0, rad = 0.0;
  for (const Pair& p : pairs) {
    if (fu[p.f] || tu[p.t]) continue;
    fu[p.f] = tu[p.t] = true;
    ++s.matched;
    sse += p.d * p.d;
    rad += std::abs(found[p.f].radius_m - truth.trees[p.t].radius_m);
  }
  s.recall = truth.trees.empty() ? 1.0 : double(s.matched) / truth.trees.size();
  s.precision = found.empty() ? 1.0 : double(s.matched) / found.size();
  s.rmse_m = s.matched ? std::sqrt(sse / s.matched) : 0.0;
  s.radius_mae_m = s.matched ? rad / s.matched : 0.0;
  return s;
}

struct Scene {
  std::string name;
  OrchardSpec spec;
};

std::ostream& operator<<(std::ostream& os, const Scene& s) { return os << s.name; }

Scene realistic(const std::string& name, const std::string& preset, double spacing,
                void (*tweak)(OrchardSpec&) = nullptr) {
  Scene s{name, orchard_preset(preset)};
  if (spacing > 0.0) s.spec.point_spacing_m = spacing;  // else the preset's (0.09 m)
  s.spec.seed = 7;
  if (tweak) tweak(s.spec);
  return s;
}

class TrunkScenes : public ::testing::TestWithParam<Scene> {};

TEST_P(TrunkScenes, FindsEveryTrunkWithinFiveCentimetres) {
  const Scene& scene = GetParam();
  const SyntheticOrchard orchard = simulate_orchard(scene.spec);
  TrunkStats stats;
  const std::vector<Trunk> found = detect_trunks(orchard.cloud, TrunkDetectorConfig{}, &stats);
  const Score s = score(found, orchard.truth);
  std::cout << "[ scene    ] " << scene.name << ": " << orchard.cloud.rows() << " points, "
            << orchard.truth.trees.size() << " trees, " << found.size() << " found; recall "
            << s.recall << ", precision " << s.precision << ", centre RMSE " << s.rmse_m
            << " m, radius MAE " << s.radius_mae_m << " m; clusters " << stats.clusters
            << ", rejected " << stats.rejected << "\n";
  EXPECT_GE(s.recall, 0.98);
  EXPECT_GE(s.precision, 0.98);
  EXPECT_LE(s.rmse_m, 0.05);
  EXPECT_LE(s.radius_mae_m, 0.03);
  EXPECT_EQ(stats.input_points, static_cast<std::size_t>(orchard.cloud.rows()));
  EXPECT_EQ(stats.dropped_points, 0u);
  EXPECT_GT(stats.rejected, 0u);  // the clutter is there, and rejected
}

INSTANTIATE_TEST_SUITE_P(
    Orchards, TrunkScenes,
    ::testing::Values(
        // 8 rows × 40 trees, 4.0 m × 2.5 m, slope, undulation, grass, branches, outliers.
        realistic("full", "default", 0.0),
        realistic("density70", "sparse", 0.0),
        // 3.5 m × 1.8 m at 35°, 5 cm position noise.
        realistic("rotated", "rotated", 0.0),
        // a LIO-SAM-like feature map: trunk sides facing the corridors, half the points.
        realistic("lio_sam", "lio_sam", 0.0),
        // curved rows (150 m radius) and two blocks at 0° and 60°.
        realistic("curved", "curved", 0.0), realistic("two_blocks", "two_blocks", 0.0),
        // steeper and rougher ground, more clutter.
        realistic("steep", "default", 0.0,
                  [](OrchardSpec& s) {
                    s.ground_slope = 0.12;
                    s.undulation_m = 0.35;
                    s.undulation_wavelength_m = 15.0;
                    s.grass_tufts_per_100m2 = 8.0;
                    s.outlier_fraction = 0.01;
                    s.low_branch_probability = 0.6;
                    s.sucker_probability = 0.5;
                  })),
    [](const ::testing::TestParamInfo<Scene>& p) { return p.param.name; });

TEST(Trunks, EmptyCloudIsRejectedNamingTheCloud) {
  const PointCloud empty(0, 3);
  try {
    detect_trunks(empty);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cloud"), std::string::npos) << e.what();
  }
}

TEST(Trunks, NanPointsAreDroppedAndCounted) {
  OrchardSpec spec = orchard_preset("small");
  spec.point_spacing_m = 0.1;
  const SyntheticOrchard orchard = simulate_orchard(spec);
  PointCloud cloud = orchard.cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::size_t bad = 0;
  for (Eigen::Index i = 0; i < cloud.rows(); i += 97) {
    cloud(i, bad % 3) = (bad % 2) ? nan : inf;
    ++bad;
  }
  TrunkStats stats;
  const auto found = detect_trunks(cloud, TrunkDetectorConfig{}, &stats);
  EXPECT_EQ(stats.dropped_points, bad);
  const Score s = score(found, orchard.truth);
  EXPECT_GE(s.recall, 0.95);
  EXPECT_GE(s.precision, 0.95);
}

TEST(Trunks, BadSettingsAreRejectedNamingTheField) {
  const SyntheticOrchard orchard = simulate_orchard(orchard_preset("small"));
  TrunkDetectorConfig c;
  c.band_max_m = c.band_min_m;
  try {
    detect_trunks(orchard.cloud, c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("band_max_m"), std::string::npos) << e.what();
  }
}

TEST(Trunks, CircleFitFindsTheCentreOfATrunkSeenFromOneSide) {
  // Only the 120° of each trunk that faces a sensor at the origin: a centroid would be off by
  // about half the radius; the circle fit is not.
  OrchardSpec spec = orchard_preset("flat");
  spec.blocks[0].rows = 1;
  spec.blocks[0].trees_per_row = 12;
  spec.blocks[0].origin_m = {-14.0, 3.0};
  spec.trunk_radius_min_m = spec.trunk_radius_max_m = 0.15;
  spec.point_spacing_m = 0.03;
  const SyntheticOrchard orchard = simulate_orchard(spec);
  PointCloud cloud(orchard.cloud.rows(), 3);
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < orchard.cloud.rows(); ++i) {
    const Eigen::Vector2d p(orchard.cloud(i, 0), orchard.cloud(i, 1));
    bool keep = true;
    for (const auto& t : orchard.truth.trees) {
      const Eigen::Vector2d d = p - t.center_m;
      if (d.norm() < 0.25) {
        const Eigen::Vector2d to_sensor = -t.center_m.normalized();
        keep = d.normalized().dot(to_sensor) > std::cos(kPi / 3);
      }
    }
    if (keep) cloud.row(n++) = orchard.cloud.row(i);
  }
  cloud.conservativeResize(n, 3);
  const auto found = detect_trunks(cloud);
  const Score s = score(found, orchard.truth);
  EXPECT_EQ(s.matched, 12);
  EXPECT_LE(s.rmse_m, 0.03);
}

// ---- real data ---------------------------------------------------------------------------------

/// A real frame turned into the map convention (z up). The frames come from a mobile scanner whose
/// VLP-16 spins about a horizontal axis: the scanner's y is up and its z (the axis, ±15° fan) is
/// horizontal. Rotating by +90° about x gives (x, -z, y).
PointCloud lfuji_frame(const std::string& path) {
  const PointCloud raw = read_cloud(path);
  PointCloud out(raw.rows(), 3);
  out.col(0) = raw.col(0);
  out.col(1) = -raw.col(2);
  out.col(2) = raw.col(1);
  return out;
}

class LfujiFrames : public ::testing::TestWithParam<int> {};

// What a frame shows (looked at in side and top views): one vertical scan, ground 1.65 m below
// the scanner, trees about 3 m apart along the scan line, and the scanner's own frame
// (horizontal bars) right below it. Everything the ±15° fan sees lies in a slab about the scan
// line whose half-width grows with range (0.27 m per metre). The default settings find the
// sparser trunks 4-8 m away (the two nearest trees carry branches throughout the band and are
// not found; the scanner's frame is rejected); they must lie along one line at a plausible
// spacing, with plausible radii.
TEST_P(LfujiFrames, TrunksLieOnOneLineWithPlausibleSpacing) {
  char name[64];
  std::snprintf(name, sizeof(name), "lfuji_vlp16/frame_%04d.pcd", GetParam());
  const auto path = test::data_root() / name;
  AGRONAV_REQUIRE_DATA_FILE(path);
  const auto found = detect_trunks(lfuji_frame(path.string()));
  std::cout << "[ lfuji    ] " << name << ": " << found.size() << " trunks:";
  for (const auto& t : found) {
    std::cout << " (" << t.center_m.x() << ", " << t.center_m.y() << ", r " << t.radius_m << ", "
              << t.points << ")";
  }
  std::cout << "\n";
  ASSERT_GE(found.size(), 2u);

  // One line: PCA through the centres; the trunks lie near it.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& t : found) mean += t.center_m;
  mean /= static_cast<double>(found.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& t : found) cov += (t.center_m - mean) * (t.center_m - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d dir = eig.eigenvectors().col(1);
  int near = 0;
  for (const auto& t : found) {
    const Eigen::Vector2d d = t.center_m - mean;
    if (std::abs(d.x() * dir.y() - d.y() * dir.x()) <= 1.0) ++near;
  }
  EXPECT_GE(near, static_cast<int>(std::ceil(0.75 * found.size())));

  // Spacing: the median distance to the nearest other trunk.
  std::vector<double> nn;
  for (std::size_t i = 0; i < found.size(); ++i) {
    double best = 1e9;
    for (std::size_t j = 0; j < found.size(); ++j) {
      if (i != j) best = std::min(best, (found[i].center_m - found[j].center_m).norm());
    }
    nn.push_back(best);
  }
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  EXPECT_GE(nn[nn.size() / 2], 0.5);
  EXPECT_LE(nn[nn.size() / 2], 4.0);
  for (const auto& t : found) {
    EXPECT_GE(t.radius_m, 0.02);
    EXPECT_LE(t.radius_m, 0.35);
  }
}

INSTANTIATE_TEST_SUITE_P(Real, LfujiFrames, ::testing::Range(0, 10));

// ---- SLAM-density clouds: sparse random ground with holes, trunks as noisy blobs, clutter ----

struct SlamCase {
  std::string preset;
  double ground_per_m2;
};

std::ostream& operator<<(std::ostream& os, const SlamCase& c) {
  return os << c.preset << " ground " << c.ground_per_m2;
}

class SlamTrunks : public ::testing::TestWithParam<SlamCase> {};

TEST_P(SlamTrunks, FindsTheTrunksAndInventsNoneInTheGaps) {
  const SlamCase& c = GetParam();
  int trees = 0, found_total = 0, matched = 0, gaps = 0, invented = 0;
  double sse = 0.0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {  // the seeds of benchmarks/slam_realism.py
    OrchardSpec spec = orchard_preset(c.preset);
    spec.seed = seed;
    spec.ground_points_per_m2 = c.ground_per_m2;
    const SyntheticOrchard o = simulate_orchard(spec);
    TrunkStats stats;
    const std::vector<Trunk> all = detect_trunks(o.cloud, TrunkDetectorConfig{}, &stats);
    // Precision counts the orchard (the trees' extent and 2 m): the far structures' posts and
    // corners are poles, not trees of the truth.
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const auto& t : o.truth.trees) {
      lo = lo.cwiseMin(t.center_m);
      hi = hi.cwiseMax(t.center_m);
    }
    std::vector<Trunk> found;
    for (const Trunk& t : all) {
      if ((t.center_m.array() >= lo.array() - 2.0).all() &&
          (t.center_m.array() <= hi.array() + 2.0).all()) {
        found.push_back(t);
      }
    }
    const Score s = score(found, o.truth);
    std::cout << "[ slam     ] " << c << " seed " << seed << ": " << o.cloud.rows() << " points, "
              << o.truth.trees.size() << " trees, " << found.size() << " found in the orchard ("
              << all.size() - found.size() << " poles outside); recall "
              << s.recall << ", precision " << s.precision << ", RMSE " << s.rmse_m
              << " m; circles " << stats.circle_trunks << ", blobs " << stats.blob_trunks
              << ", by rows " << stats.row_trunks << ", blobs rejected " << stats.blob_rejected
              << "\n";
    EXPECT_GE(s.recall, 0.9) << c << " seed " << seed;
    EXPECT_GE(s.precision, 0.9) << c << " seed " << seed;
    EXPECT_EQ(stats.circle_trunks + stats.blob_trunks + stats.row_trunks, all.size());
    trees += static_cast<int>(o.truth.trees.size());
    found_total += static_cast<int>(found.size());
    matched += s.matched;
    sse += s.rmse_m * s.rmse_m * s.matched;
    // The empty layout positions (the block is straight, at the origin, heading +x).
    const OrchardBlockSpec& b = spec.blocks[0];
    for (int r = 0; r < b.rows; ++r) {
      for (int k = 0; k < b.trees_per_row; ++k) {
        const Eigen::Vector2d p(k * b.tree_spacing_m, r * b.row_spacing_m);
        bool held = false;
        for (const auto& t : o.truth.trees) held = held || (t.center_m - p).norm() < 1e-6;
        if (held) continue;
        ++gaps;
        for (const auto& f : found) {
          if ((f.center_m - p).norm() <= 0.3) {
            ++invented;
            break;
          }
        }
      }
    }
  }
  const double recall = double(matched) / trees, precision = double(matched) / found_total;
  const double rmse = std::sqrt(sse / matched);
  std::cout << "[ slam     ] " << c << " pooled: recall " << recall << ", precision " << precision
            << ", RMSE " << rmse << " m, " << invented << " trunks in " << gaps << " gaps\n";
  // The aim, pooled over the 20 seeds: recall and precision 0.95, RMSE 0.08 m. Before the
  // ground took the cell's lowest dense layer (GroundConfig::window_points), the recall at
  // density 0.5 was 0.936-0.948 at 5-8 ground points per m^2.
  EXPECT_GE(recall, 0.95) << c;
  EXPECT_GE(precision, 0.95) << c;
  EXPECT_LE(rmse, 0.08) << c;
  EXPECT_LE(invented, std::max(1, gaps / 50)) << c;  // at most 2 % of the empty positions
}

INSTANTIATE_TEST_SUITE_P(Slam, SlamTrunks,
                         ::testing::Values(SlamCase{"slam_half", 8.0}, SlamCase{"slam", 15.0},
                                           SlamCase{"slam_sparse", 5.0}),
                         [](const ::testing::TestParamInfo<SlamCase>& p) {
                           return p.param.preset + "_ground" +
                                  std::to_string(static_cast<int>(p.param.ground_per_m2));
                         });

}  // namespace
}  // namespace agronav
