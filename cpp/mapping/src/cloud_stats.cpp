// SPDX-License-Identifier: Apache-2.0
// Figures of a cloud around its trees (density, ground cover, trunk blobs, clutter, bounds), to
// compare simulated clouds with real SLAM maps.
#include "agronav/mapping/cloud_stats.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "agronav/core/util.hpp"

namespace agronav {
namespace {

void validate(const CloudStatsConfig& c) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("CloudStatsConfig.") + what);
  };
  need(c.margin_m >= 0.0 && std::isfinite(c.margin_m), "margin_m must be >= 0");
  need(c.cell_m > 0.0 && std::isfinite(c.cell_m), "cell_m must be positive");
  need(c.ground_percentile >= 0.0 && c.ground_percentile <= 1.0,
       "ground_percentile must be in [0, 1]");
  need(c.ground_above_m >= 0.0, "ground_above_m must be >= 0");
  need(c.band_max_m > c.band_min_m, "band_max_m must be greater than band_min_m");
  need(c.canopy_max_m > c.canopy_min_m, "canopy_max_m must be greater than canopy_min_m");
  need(c.trunk_gate_m > 0.0 && c.spread_gate_m > 0.0 && c.canopy_gate_m > 0.0,
       "trunk_gate_m, spread_gate_m and canopy_gate_m must be positive");
  need(c.robust_quantile >= 0.0 && c.robust_quantile < 0.5, "robust_quantile must be in [0, 0.5)");
}

/// The q-quantile of v (v is reordered); 0 for an empty v.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::llround(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// An oriented rectangle: centre, unit axes, half extents.
struct Block {
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), u{1.0, 0.0}, n{0.0, 1.0};
  double hu = 0.0, hn = 0.0;
  bool inside(double x, double y) const {
    const Eigen::Vector2d d(x - c.x(), y - c.y());
    return std::abs(d.dot(u)) <= hu && std::abs(d.dot(n)) <= hn;
  }
  double area() const { return 4.0 * hu * hn; }
};

/// The trunks' extent along their principal axes, grown by the margin.
Block block_of_trunks(const std::vector<Eigen::Vector2d>& t, double margin) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : t) mean += p;
  mean /= static_cast<double>(t.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : t) cov += (p - mean) * (p - mean).transpose();
  Block b;
  if (t.size() >= 2) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    b.u = es.eigenvectors().col(1).normalized();
    b.n = {-b.u.y(), b.u.x()};
  }
  double u0 = 1e300, u1 = -1e300, n0 = 1e300, n1 = -1e300;
  for (const auto& p : t) {
    u0 = std::min(u0, (p - mean).dot(b.u));
    u1 = std::max(u1, (p - mean).dot(b.u));
    n0 = std::min(n0, (p - mean).dot(b.n));
    n1 = std::max(n1, (p - mean).dot(b.n));
  }
  b.c = mean + 0.5 * (u0 + u1) * b.u + 0.5 * (n0 + n1) * b.n;
  b.hu = 0.5 * (u1 - u0) + margin;
  b.hn = 0.5 * (n1 - n0) + margin;
  return b;
}

/// The [q, 1 − q] extent of the points in x and y (axis-aligned).
Block block_of_points(const Eigen::Ref<const PointCloud>& cloud, double q) {
  std::vector<double> xs, ys;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (!cloud.row(i).allFinite()) continue;
    xs.push_back(cloud(i, 0));
    ys.push_back(cloud(i, 1));
  }
  const double x0 = quantile(xs, q), x1 = quantile(xs, 1.0 - q);
  const double y0 = quantile(ys, q), y1 = quantile(ys, 1.0 - q);
  Block b;
  b.c = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  b.hu = std::max(0.5, 0.5 * (x1 - x0));
  b.hn = std::max(0.5, 0.5 * (y1 - y0));
  return b;
}

std::int64_t cell_key(double x, double y, double cell) {
  const auto ix = static_cast<std::int64_t>(std::floor(x / cell));
  const auto iy = static_cast<std::int64_t>(std::floor(y / cell));
  return detail::pack_cell(ix, iy);
}

/// Ground figures of the block: points per m², empty cells, nearest-neighbour spacing.
void ground_figures(const Eigen::Ref<const PointCloud>& cloud, const Block& b,
                    const CloudStatsConfig& c, CloudStats& s) {
  std::unordered_map<std::int64_t, std::vector<double>> cells;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (!cloud.row(i).allFinite() || !b.inside(cloud(i, 0), cloud(i, 1))) continue;
    cells[cell_key(cloud(i, 0), cloud(i, 1), c.cell_m)].push_back(cloud(i, 2));
  }
  std::unordered_map<std::int64_t, double> level;
  for (auto& [key, z] : cells) level[key] = quantile(z, c.ground_percentile);
  pcl::PointCloud<pcl::PointXYZ>::Ptr g(new pcl::PointCloud<pcl::PointXYZ>);
  std::unordered_map<std::int64_t, int> ground_count;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (!cloud.row(i).allFinite() || !b.inside(cloud(i, 0), cloud(i, 1))) continue;
    const std::int64_t key = cell_key(cloud(i, 0), cloud(i, 1), c.cell_m);
    if (cloud(i, 2) > level[key] + c.ground_above_m) continue;
    g->points.emplace_back(cloud(i, 0), cloud(i, 1), cloud(i, 2));
    ++ground_count[key];
  }
  s.ground_points_per_m2 = static_cast<double>(g->points.size()) / b.area();
  // Block cells (centre inside the block) without a ground point.
  const double r = std::hypot(b.hu, b.hn);
  std::size_t total = 0, empty = 0;
  for (double y = std::floor((b.c.y() - r) / c.cell_m); y * c.cell_m <= b.c.y() + r; y += 1.0) {
    for (double x = std::floor((b.c.x() - r) / c.cell_m); x * c.cell_m <= b.c.x() + r; x += 1.0) {
      const double cx = (x + 0.5) * c.cell_m, cy = (y + 0.5) * c.cell_m;
      if (!b.inside(cx, cy)) continue;
      ++total;
      if (ground_count.count(cell_key(cx, cy, c.cell_m)) == 0) ++empty;
    }
  }
  s.ground_empty_cell_fraction = total ? static_cast<double>(empty) / total : 0.0;
  if (g->points.size() < 2) return;
  g->width = static_cast<std::uint32_t>(g->points.size());
  g->height = 1;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(g);
  std::vector<int> idx(2);
  std::vector<float> d2(2);
  std::vector<double> nn;
  nn.reserve(g->points.size());
  for (const auto& p : g->points) {
    if (tree.nearestKSearch(p, 2, idx, d2) == 2) nn.push_back(std::sqrt(d2[1]));
  }
  s.ground_nn_median_m = quantile(nn, 0.5);
  s.ground_nn_p90_m = quantile(nn, 0.9);
}

/// Per-trunk figures: band points near each trunk, their spread and centroid, canopy points,
/// and the band points of the block that belong to no trunk.
void trunk_figures(const Eigen::Ref<const PointCloud>& cloud, const std::vector<Eigen::Vector2d>& t,
                   const GroundModel& ground, const Block& b, const CloudStatsConfig& c,
                   CloudStats& s) {
  const double gate = std::max({c.trunk_gate_m, c.spread_gate_m, c.canopy_gate_m});
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  for (std::size_t k = 0; k < t.size(); ++k) grid[cell_key(t[k].x(), t[k].y(), gate)].push_back(k);
  std::vector<int> near(t.size(), 0), canopy(t.size(), 0), spread_n(t.size(), 0);
  std::vector<Eigen::Vector2d> sum(t.size(), Eigen::Vector2d::Zero());
  std::vector<double> sum2(t.size(), 0.0);
  std::size_t band = 0, band_free = 0;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (!cloud.row(i).allFinite()) continue;
    const Eigen::Vector2d p(cloud(i, 0), cloud(i, 1));
    const double h = cloud(i, 2) - ground.height_at(p.x(), p.y());
    const bool in_band = h >= c.band_min_m && h <= c.band_max_m;
    const bool in_canopy = h >= c.canopy_min_m && h <= c.canopy_max_m;
    if (!in_band && !in_canopy) continue;
    double nearest = 1e300;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const auto it = grid.find(cell_key(p.x() + dx * gate, p.y() + dy * gate, gate));
        if (it == grid.end()) continue;
        for (const std::size_t k : it->second) {
          const double d = (p - t[k]).norm();
          nearest = std::min(nearest, d);
          if (in_canopy && d <= c.canopy_gate_m) ++canopy[k];
          if (in_band && d <= c.trunk_gate_m) ++near[k];
          if (in_band && d <= c.spread_gate_m) {
            ++spread_n[k];
            sum[k] += p;
            sum2[k] += p.squaredNorm();
          }
        }
      }
    }
    if (in_band && b.inside(p.x(), p.y())) {
      ++band;
      if (nearest > c.trunk_gate_m) ++band_free;
    }
  }
  std::vector<double> counts, rms, offset, canopies;
  for (std::size_t k = 0; k < t.size(); ++k) {
    counts.push_back(near[k]);
    canopies.push_back(canopy[k]);
    if (spread_n[k] == 0) continue;
    const Eigen::Vector2d centroid = sum[k] / spread_n[k];
    rms.push_back(std::sqrt(std::max(0.0, sum2[k] / spread_n[k] - centroid.squaredNorm())));
    offset.push_back((centroid - t[k]).norm());
  }
  s.band_points_min = *std::min_element(counts.begin(), counts.end());
  s.band_points_median = quantile(counts, 0.5);
  s.canopy_points_median = quantile(canopies, 0.5);
  s.band_spread_rms_median_m = quantile(rms, 0.5);
  s.centroid_offset_median_m = quantile(offset, 0.5);
  s.centroid_offset_p90_m = quantile(offset, 0.9);
  s.band_non_trunk_fraction = band ? static_cast<double>(band_free) / band : 0.0;
}

}  // namespace

CloudStats cloud_stats(const Eigen::Ref<const PointCloud>& cloud,
                       const std::vector<Eigen::Vector2d>& trunks, const CloudStatsConfig& config) {
  validate(config);
  CloudStats s;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (!cloud.row(i).allFinite()) continue;
    ++s.points;
    lo = lo.cwiseMin(Eigen::Vector2d(cloud(i, 0), cloud(i, 1)));
    hi = hi.cwiseMax(Eigen::Vector2d(cloud(i, 0), cloud(i, 1)));
  }
  if (s.points == 0) throw std::invalid_argument("cloud: has no finite points");
  for (const auto& t : trunks) {
    if (!t.allFinite()) throw std::invalid_argument("trunks: a centre is not finite");
  }
  const Block b = trunks.empty() ? block_of_points(cloud, config.robust_quantile)
                                 : block_of_trunks(trunks, config.margin_m);
  s.trunks = trunks.size();
  s.block_area_m2 = b.area();
  s.bbox_area_m2 = (hi - lo).prod();
  s.bbox_to_block = s.bbox_area_m2 / s.block_area_m2;
  std::size_t inside = 0;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (cloud.row(i).allFinite() && b.inside(cloud(i, 0), cloud(i, 1))) ++inside;
  }
  s.points_per_m2 = static_cast<double>(inside) / s.block_area_m2;
  ground_figures(cloud, b, config, s);
  if (!trunks.empty()) {
    const GroundModel ground = estimate_ground(cloud, config.ground);
    trunk_figures(cloud, trunks, ground, b, config, s);
  }
  return s;
}

CloudStats lio_sam_apple_reference() {
  CloudStats s;
  s.points = 166000;
  s.trunks = 157;
  s.bbox_to_block = 15.0;
  s.points_per_m2 = 45.0;
  s.ground_points_per_m2 = 15.0;
  s.ground_empty_cell_fraction = 0.25;
  s.ground_nn_median_m = 0.11;
  s.band_points_median = 20.0;
  s.band_points_min = 5.0;
  s.band_spread_rms_median_m = 0.27;
  s.centroid_offset_median_m = 0.08;
  s.centroid_offset_p90_m = 0.14;
  s.band_non_trunk_fraction = 2.0 / 3.0;
  s.canopy_points_median = 260.0;
  return s;
}

}  // namespace agronav
