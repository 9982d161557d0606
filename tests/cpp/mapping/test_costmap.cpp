// SPDX-License-Identifier: Apache-2.0
// Occupancy from a hand-made cloud and the linear cost map against the formula.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/mapping/costmap.hpp"

namespace agronav {
namespace {

// The cost formula, written out independently of the library.
double expected_cost(double d, double d_max) {
  if (d <= 0.0) return 254.0;
  if (d >= d_max) return 0.0;
  return std::min(252.0, 254.0 * (1.0 - d / d_max));
}

OccupancyGrid free_grid(int w, int h, double res) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.origin_x_m = -1.0;
  g.origin_y_m = 2.0;
  return OccupancyGrid(g, occupancy::kFree);
}

// A flat ground at z = 0 (a one-cell model: heights clamp at its border).
GroundModel flat_ground(double z = 0.0) {
  GroundModel m;
  m.origin_x_m = -100.0;
  m.origin_y_m = -100.0;
  m.cell_m = 200.0;
  m.width = 1;
  m.height = 1;
  m.z_m = {static_cast<float>(z)};
  return m;
}

void add_point(std::vector<Eigen::Vector3f>* pts, double x, double y, double z) {
  pts->emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
}

PointCloud to_cloud(const std::vector<Eigen::Vector3f>& pts) {
  PointCloud c(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = pts[i];
  return c;
}

std::int8_t occ_at(const OccupancyGrid& g, double x, double y) {
  const auto c = g.geometry.world_to_cell(x, y);
  EXPECT_TRUE(c.has_value()) << "(" << x << ", " << y << ") is outside the grid";
  return c ? g.at(c->x(), c->y()) : occupancy::kUnknown;
}

TEST(Costmap, ValuesAtKnownDistancesFollowTheLinearFormula) {
  for (const double d_max : {1.0, 0.6}) {
    OccupancyGrid occ = free_grid(81, 61, 0.05);
    const int oc = 40, orow = 30;
    occ.at(oc, orow) = occupancy::kOccupied;
    const CostMap cm = build_costmap(occ, d_max);
    ASSERT_EQ(cm.geometry, occ.geometry);
    for (int r = 0; r < occ.geometry.height; ++r) {
      for (int c = 0; c < occ.geometry.width; ++c) {
        const double d = std::hypot(c - oc, r - orow) * 0.05;
        const double want = expected_cost(d, d_max);
        EXPECT_NEAR(cm.at(c, r), want, 1.0) << "cell (" << c << ", " << r << ") at d = " << d;
      }
    }
    EXPECT_EQ(cm.at(oc, orow), cost::kLethal);
    if (d_max == 1.0) {
      EXPECT_EQ(cm.at(oc + 1, orow), 241);      // d = 0.05 m: 254 · 0.95 = 241.3 → 241
      EXPECT_EQ(cm.at(oc + 10, orow), 127);     // d = 0.5 m: 127
      EXPECT_EQ(cm.at(oc + 20, orow), 0);       // d = d_max
      EXPECT_EQ(cm.at(oc + 12, orow + 16), 0);  // d = 1.0 m exactly (3-4-5)
    }
  }
}

TEST(Costmap, OnlyOccupiedCellsAreLethalAndUnknownStaysUnknown) {
  OccupancyGrid occ = free_grid(40, 40, 0.1);
  occ.at(10, 10) = occupancy::kOccupied;
  occ.at(11, 10) = occupancy::kOccupied;
  occ.at(30, 30) = 70;  // above map_server's occupied threshold (65): an obstacle
  occ.at(20, 20) = 50;  // graded but below it: not an obstacle
  for (int c = 0; c < 40; ++c) occ.at(c, 0) = occupancy::kUnknown;
  const CostMap cm = build_costmap(occ, 1.0);
  int lethal = 0;
  for (int r = 0; r < 40; ++r) {
    for (int c = 0; c < 40; ++c) {
      const int v = cm.at(c, r);
      if (v == cost::kLethal) ++lethal;
      EXPECT_NE(v, cost::kInscribed);
      if (r == 0) {
        EXPECT_EQ(v, cost::kUnknown);
      } else {
        EXPECT_LE(v, cost::kLethal);
      }
    }
  }
  EXPECT_EQ(lethal, 3);
  EXPECT_EQ(cm.at(30, 30), cost::kLethal);
  EXPECT_LT(cm.at(20, 20), cost::kMaxNonObstacle);
  // Adjacent to an obstacle, the highest non-lethal value is capped at 252.
  const CostMap steep = build_costmap(occ, 20.0);
  EXPECT_EQ(steep.at(12, 10), cost::kMaxNonObstacle);
}

TEST(Costmap, AGridWithoutObstaclesCostsNothing) {
  OccupancyGrid occ = free_grid(10, 5, 0.05);
  occ.at(3, 3) = occupancy::kUnknown;
  const CostMap cm = build_costmap(occ, 1.0);
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 10; ++c) {
      EXPECT_EQ(cm.at(c, r), (c == 3 && r == 3) ? cost::kUnknown : cost::kFree);
    }
  }
}

TEST(Costmap, RejectsBadArguments) {
  const OccupancyGrid occ = free_grid(4, 4, 0.05);
  EXPECT_THROW(build_costmap(occ, 0.0), std::invalid_argument);
  EXPECT_THROW(build_costmap(occ, std::nan("")), std::invalid_argument);
  EXPECT_THROW(build_costmap(OccupancyGrid{}, 1.0), std::invalid_argument);
}

TEST(Occupancy, HandMadeCloudGivesOccupiedFreeAndUnknownWhereExpected) {
  std::vector<Eigen::Vector3f> pts;
  // Ground seen over [0, 4] x [0, 4] every 5 cm.
  for (int i = 0; i <= 80; ++i) {
    for (int j = 0; j <= 80; ++j) add_point(&pts, i * 0.05 + 0.01, j * 0.05 + 0.01, 0.0);
  }
  // A pole at (2.0, 2.0) in the band, 0.2 .. 1.5 m.
  for (int k = 0; k < 30; ++k) add_point(&pts, 2.02, 2.02, 0.2 + k * 0.045);
  // Canopy alone (above the band) over [6, 8] x [0, 4]: nothing is known of the floor there.
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 80; ++j) add_point(&pts, 6.0 + i * 0.05, j * 0.05, 2.6);
  }
  // A stray return 3 m under the ground over [9, 10] x [0, 1] is noise, not a sight of ground.
  add_point(&pts, 9.52, 0.52, -3.0);
  // Grass 0.2 m tall at (1, 1), below the band, is traversable, not an obstacle.
  add_point(&pts, 1.02, 1.02, 0.2);
  const PointCloud cloud = to_cloud(pts);

  GridConfig cfg;
  const OccupancyGrid g = build_occupancy(cloud, flat_ground(), cfg);
  const GridGeometry& geo = g.geometry;
  // Extent plus margin, origin on a multiple of the resolution.
  EXPECT_LE(geo.origin_x_m, 0.01 - cfg.margin_m + 1e-9);
  EXPECT_GT(geo.origin_x_m, 0.01 - cfg.margin_m - cfg.resolution_m);
  EXPECT_NEAR(std::remainder(geo.origin_x_m, cfg.resolution_m), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(geo.origin_y_m, cfg.resolution_m), 0.0, 1e-9);
  EXPECT_GE(geo.origin_x_m + geo.width * geo.resolution_m, 9.52 + cfg.margin_m - 1e-6);
  EXPECT_GE(geo.origin_y_m + geo.height * geo.resolution_m, 4.01 + cfg.margin_m - 1e-6);

  EXPECT_EQ(occ_at(g, 2.02, 2.02), occupancy::kOccupied);
  EXPECT_EQ(occ_at(g, 1.02, 1.02), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 0.5, 3.5), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 2.2, 2.02), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 7.0, 2.0), occupancy::kUnknown);    // only canopy
  EXPECT_EQ(occ_at(g, 5.0, 2.0), occupancy::kUnknown);    // no data
  EXPECT_EQ(occ_at(g, 9.52, 0.52), occupancy::kUnknown);  // only a point deep underground
  EXPECT_EQ(occ_at(g, -1.5, -1.5), occupancy::kUnknown);  // margin
  int occupied = 0;
  for (const auto v : g.data) occupied += v == occupancy::kOccupied;
  EXPECT_EQ(occupied, 1);

  // The band is configurable: raising its floor above the pole's points leaves the cell free.
  cfg.obstacle_min_m = 1.6;
  cfg.obstacle_max_m = 2.0;
  const OccupancyGrid high = build_occupancy(cloud, flat_ground(), cfg);
  EXPECT_EQ(occ_at(high, 2.02, 2.02), occupancy::kFree);
}

TEST(Occupancy, HeightsAreAboveTheLocalGround) {
  // The same pole on ground at z = 10 m.
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) add_point(&pts, i * 0.05, j * 0.05, 10.0);
  }
  for (int k = 0; k < 3; ++k) add_point(&pts, 0.51, 0.51, 10.4 + 0.1 * k);
  const OccupancyGrid g = build_occupancy(to_cloud(pts), flat_ground(10.0));
  EXPECT_EQ(occ_at(g, 0.51, 0.51), occupancy::kOccupied);
  EXPECT_EQ(occ_at(g, 0.2, 0.2), occupancy::kFree);
}

TEST(Occupancy, SparseGroundGapsAreClosedByTheSeenDilation) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 20; ++i) {  // ground every 0.15 m: two of three 5 cm cells see nothing
    for (int j = 0; j <= 20; ++j) add_point(&pts, i * 0.15 + 0.025, j * 0.15 + 0.025, 0.0);
  }
  const PointCloud cloud = to_cloud(pts);
  GridConfig cfg;
  cfg.seen_spacing_factor = 0.0;  // the fixed radius alone
  cfg.seen_dilation_m = 0.0;
  cfg.seen_closing_m = 0.0;
  const OccupancyGrid raw = build_occupancy(cloud, flat_ground(), cfg);
  EXPECT_EQ(occ_at(raw, 1.525, 1.525), occupancy::kFree);
  EXPECT_EQ(occ_at(raw, 1.6, 1.6), occupancy::kUnknown);
  cfg.seen_dilation_m = 0.1;
  const OccupancyGrid closed = build_occupancy(cloud, flat_ground(), cfg);
  for (double x = 0.1; x < 3.0; x += 0.05) {
    for (double y = 0.1; y < 3.0; y += 0.05) EXPECT_EQ(occ_at(closed, x, y), occupancy::kFree);
  }
  EXPECT_EQ(occ_at(closed, 3.4, 1.0), occupancy::kUnknown);  // beyond the dilation
}

TEST(Occupancy, NarrowUnseenGapsOpenToTheOutsideAreFreeWideOnesStayUnknown) {
  // Ground over [0, 12] x [0, 6] every 5 cm, but for two bays open to the unsurveyed land beyond
  // y = 6: A is 1.5 m wide (x in [3, 4.5], y from 3), B is 3 m wide (x in [7, 10], y from 2).
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 240; ++i) {
    for (int j = 0; j <= 120; ++j) {
      const double x = i * 0.05 + 0.01, y = j * 0.05 + 0.01;
      const bool bay_a = x > 3.0 && x < 4.5 && y > 3.0;
      const bool bay_b = x > 7.0 && x < 10.0 && y > 2.0;
      if (!bay_a && !bay_b) add_point(&pts, x, y, 0.0);
    }
  }
  const PointCloud cloud = to_cloud(pts);
  GridConfig cfg;
  cfg.seen_closing_m = 0.0;
  const OccupancyGrid open = build_occupancy(cloud, flat_ground(), cfg);
  EXPECT_EQ(occ_at(open, 3.75, 5.0), occupancy::kUnknown);
  EXPECT_EQ(occ_at(open, 8.5, 4.5), occupancy::kUnknown);

  cfg.seen_closing_m = 1.0;  // the default
  const OccupancyGrid closed = build_occupancy(cloud, flat_ground(), cfg);
  for (double x = 3.05; x < 4.5; x += 0.1) {  // the narrow bay is free up to its mouth
    for (double y = 3.05; y < 5.6; y += 0.1) {
      EXPECT_EQ(occ_at(closed, x, y), occupancy::kFree) << x << ", " << y;
    }
  }
  // The wide bay's middle and the land beyond the survey stay unknown.
  EXPECT_EQ(occ_at(closed, 8.5, 4.5), occupancy::kUnknown);
  EXPECT_EQ(occ_at(closed, 8.5, 5.9), occupancy::kUnknown);
  EXPECT_EQ(occ_at(closed, 3.75, 6.8), occupancy::kUnknown);
  EXPECT_EQ(occ_at(closed, 6.0, 7.2), occupancy::kUnknown);
  EXPECT_EQ(occ_at(closed, -1.2, 3.0), occupancy::kUnknown);
  // Closing never turns a seen cell unknown.
  for (std::size_t i = 0; i < open.data.size(); ++i) {
    if (open.data[i] != occupancy::kUnknown) {
      ASSERT_EQ(closed.data[i], open.data[i]);
    }
  }
}

TEST(Occupancy, MinObstaclePointsRejectsLoneOutliers) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) add_point(&pts, i * 0.05, j * 0.05, 0.0);
  }
  add_point(&pts, 0.26, 0.26, 1.0);  // a lone point in the band
  for (int k = 0; k < 3; ++k) add_point(&pts, 0.76, 0.76, 0.5 + 0.1 * k);
  GridConfig cfg;
  cfg.min_obstacle_points = 2;
  const OccupancyGrid g = build_occupancy(to_cloud(pts), flat_ground(), cfg);
  EXPECT_EQ(occ_at(g, 0.26, 0.26), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 0.76, 0.76), occupancy::kOccupied);
}

TEST(Occupancy, StrayReturnsAreClearedButSmallObstaclesStay) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) add_point(&pts, i * 0.05 + 0.01, j * 0.05 + 0.01, 0.0);
  }
  add_point(&pts, 0.51, 0.51, 1.2);  // one stray return in the band
  add_point(&pts, 1.51, 1.51, 0.4);  // a thin post: three returns over two cells
  add_point(&pts, 1.51, 1.51, 0.7);
  add_point(&pts, 1.56, 1.51, 0.9);
  const PointCloud cloud = to_cloud(pts);
  const OccupancyGrid g = build_occupancy(cloud, flat_ground());
  EXPECT_EQ(occ_at(g, 0.51, 0.51), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 1.51, 1.51), occupancy::kOccupied);
  EXPECT_EQ(occ_at(g, 1.56, 1.51), occupancy::kOccupied);
  GridConfig keep_all;
  keep_all.min_blob_points = 1;
  EXPECT_EQ(occ_at(build_occupancy(cloud, flat_ground(), keep_all), 0.51, 0.51),
            occupancy::kOccupied);
}

TEST(Occupancy, RejectsEmptyCloudsAndBadSettings) {
  EXPECT_THROW(build_occupancy(PointCloud(0, 3), flat_ground()), std::invalid_argument);
  PointCloud one(1, 3);
  one << 0.0f, 0.0f, 0.0f;
  GridConfig cfg;
  cfg.resolution_m = 0.0;
  try {
    build_occupancy(one, flat_ground(), cfg);
    FAIL() << "a zero resolution was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution_m"), std::string::npos) << e.what();
  }
  cfg = GridConfig{};
  cfg.obstacle_min_m = 2.5;
  EXPECT_THROW(build_occupancy(one, flat_ground(), cfg), std::invalid_argument);
  // An extent that would need billions of cells is refused, not allocated.
  PointCloud far(2, 3);
  far << 0.0f, 0.0f, 0.0f, 5.0e4f, 5.0e4f, 0.0f;
  EXPECT_THROW(build_occupancy(far, flat_ground(), GridConfig{}), std::invalid_argument);
}

TEST(Occupancy, RasterisedTrunksAndLines) {
  std::vector<Trunk> trunks(2);
  trunks[0].center_m = {1.0, 1.0};
  trunks[0].radius_m = 0.2;
  trunks[1].center_m = {3.0, 1.0};  // no radius: the configured default (0.1 m)
  const std::vector<Polyline2D> lines{{{0.0, 4.0}, {5.0, 4.0}}};
  GridConfig cfg;
  const OccupancyGrid g = rasterize_occupancy(trunks, lines, {0.0, 0.0}, {5.0, 4.0}, cfg);
  EXPECT_EQ(occ_at(g, 1.0, 1.0), occupancy::kOccupied);
  EXPECT_EQ(occ_at(g, 1.17, 1.0), occupancy::kOccupied);
  EXPECT_EQ(occ_at(g, 1.28, 1.0), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 3.07, 1.0), occupancy::kOccupied);
  EXPECT_EQ(occ_at(g, 3.18, 1.0), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 2.5, 4.1), occupancy::kOccupied);  // within the line's half width 0.15
  EXPECT_EQ(occ_at(g, 2.5, 3.9), occupancy::kOccupied);
  EXPECT_EQ(occ_at(g, 2.5, 4.3), occupancy::kFree);
  EXPECT_EQ(occ_at(g, 2.5, 2.5), occupancy::kFree);
  EXPECT_EQ(occ_at(g, -1.9, -1.9), occupancy::kFree);  // the margin is free too
}

}  // namespace
}  // namespace agronav
