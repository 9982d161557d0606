// SPDX-License-Identifier: Apache-2.0
// Trunk detection: the band above the local ground, a voxel grid, PCL Euclidean clustering,
// filters, and a robust circle fit per cluster. PCL types stay inside this file.
#include "agronav/mapping/trunks.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/core/util.hpp"

namespace agronav {
namespace {

using detail::Clock;
using detail::ms_since;
void validate(const TrunkDetectorConfig& c) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("TrunkDetectorConfig.") + what);
  };
  need(std::isfinite(c.band_min_m) && c.band_min_m >= 0.0, "band_min_m must be >= 0");
  need(std::isfinite(c.band_max_m) && c.band_max_m > c.band_min_m,
       "band_max_m must be greater than band_min_m");
  need(c.voxel_m >= 0.0 && std::isfinite(c.voxel_m), "voxel_m must be >= 0 (0: no voxel grid)");
  need(c.cluster_tolerance_m > 0.0, "cluster_tolerance_m must be positive");
  need(c.min_cluster_points >= 3, "min_cluster_points must be >= 3");
  need(c.max_cluster_points >= c.min_cluster_points,
       "max_cluster_points must be >= min_cluster_points");
  need(c.min_radius_m > 0.0 && c.max_radius_m > c.min_radius_m,
       "radii must satisfy 0 < min_radius_m < max_radius_m");
  need(c.max_footprint_m > 0.0, "max_footprint_m must be positive");
  need(c.min_vertical_fraction >= 0.0 && c.min_vertical_fraction <= 1.0,
       "min_vertical_fraction must be in [0, 1]");
  need(c.circle_inlier_m > 0.0, "circle_inlier_m must be positive");
  need(c.min_inlier_fraction >= 0.0 && c.min_inlier_fraction <= 1.0,
       "min_inlier_fraction must be in [0, 1]");
  need(c.max_fit_rmse_m > 0.0, "max_fit_rmse_m must be positive");
}

/// A band point (or voxel centroid): position, height above ground, supporting cloud points.
struct BandPoint {
  float x, y, z, h;
  int count;
};

/// Averages band points per voxel (the centroid, as pcl::VoxelGrid does). Own implementation:
/// pcl::VoxelGrid's 32-bit voxel indices overflow on large maps with small voxels.
std::vector<BandPoint> voxelize(std::vector<BandPoint> pts, double voxel) {
  if (voxel <= 0.0 || pts.empty()) return pts;
  struct Key {
    std::int64_t x, y, z;
    std::uint32_t i;
    bool operator<(const Key& o) const {
      return x != o.x ? x < o.x : y != o.y ? y < o.y : z != o.z ? z < o.z : i < o.i;
    }
    bool same_voxel(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  const double inv = 1.0 / voxel;
  std::vector<Key> keys(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    keys[i] = {static_cast<std::int64_t>(std::floor(pts[i].x * inv)),
               static_cast<std::int64_t>(std::floor(pts[i].y * inv)),
               static_cast<std::int64_t>(std::floor(pts[i].z * inv)),
               static_cast<std::uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<BandPoint> out;
  for (std::size_t b = 0; b < keys.size();) {
    std::size_t e = b;
    double sx = 0, sy = 0, sz = 0, sh = 0;
    int cnt = 0;
    while (e < keys.size() && keys[e].same_voxel(keys[b])) {
      const BandPoint& p = pts[keys[e].i];
      sx += p.x;
      sy += p.y;
      sz += p.z;
      sh += p.h;
      cnt += p.count;
      ++e;
    }
    const double k = 1.0 / static_cast<double>(e - b);
    out.push_back({static_cast<float>(sx * k), static_cast<float>(sy * k),
                   static_cast<float>(sz * k), static_cast<float>(sh * k), cnt});
    b = e;
  }
  return out;
}

struct Circle {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double r = 0.0;
  bool ok = false;
};

/// Kåsa's algebraic fit: least squares of x² + y² + D x + E y + F = 0 (points centred first).
Circle kasa_fit(const std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& mean) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& q0 : p) {
    const Eigen::Vector2d q = q0 - mean;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    A += row * row.transpose();
    b -= row * q.squaredNorm();
  }
  Circle out;
  const Eigen::Vector3d s = A.ldlt().solve(b);
  if (!s.allFinite()) return out;
  out.c = mean + Eigen::Vector2d(-0.5 * s(0), -0.5 * s(1));
  const double r2 = 0.25 * (s(0) * s(0) + s(1) * s(1)) - s(2);
  if (!(r2 > 0.0)) return out;
  out.r = std::sqrt(r2);
  out.ok = true;
  return out;
}

/// Robust Gauss–Newton on the geometric distance |p − c| − r with Tukey's biweight (points
/// farther than `tukey_m` from the circle get no weight). With fix_radius only the centre moves.
Circle geometric_fit(const std::vector<Eigen::Vector2d>& p, Circle c, bool fix_radius,
                     double tukey_m) {
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    for (const auto& q : p) {
      const Eigen::Vector2d d = q - c.c;
      const double dist = d.norm();
      if (dist < 1e-9) continue;
      const double e = dist - c.r;
      if (std::abs(e) >= tukey_m) continue;
      const double u = e / tukey_m;
      const double w = (1.0 - u * u) * (1.0 - u * u);
      const Eigen::Vector3d J(-d.x() / dist, -d.y() / dist, -1.0);
      JtJ += w * J * J.transpose();
      Jte += w * J * e;
    }
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    if (fix_radius) {
      const Eigen::Matrix2d A = JtJ.topLeftCorner<2, 2>() + 1e-9 * Eigen::Matrix2d::Identity();
      delta.head<2>() = -A.ldlt().solve(Jte.head<2>());
    } else {
      const Eigen::Matrix3d A = JtJ + 1e-9 * Eigen::Matrix3d::Identity();
      delta = -A.ldlt().solve(Jte);
    }
    if (!delta.allFinite()) {
      c.ok = false;
      return c;
    }
    c.c += delta.head<2>();
    c.r += delta(2);
    if (delta.norm() < 1e-7) break;
  }
  c.ok = std::isfinite(c.r) && c.r > 0.0 && c.c.allFinite();
  return c;
}

/// Inlier count (distance ≤ tol) and their squared error, for ranking candidate circles.
std::pair<int, double> support(const std::vector<Eigen::Vector2d>& p, const Circle& c, double tol) {
  int n = 0;
  double sse = 0.0;
  for (const auto& q : p) {
    const double e = std::abs((q - c.c).norm() - c.r);
    if (e <= tol) {
      ++n;
      sse += e * e;
    }
  }
  return {n, sse};
}

/// The circle through three points, if they are not collinear.
Circle circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  Circle out;
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-12) return out;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Eigen::Vector2d off((ac.y() * ab2 - ab.y() * ac2) / d, (ab.x() * ac2 - ac.x() * ab2) / d);
  out.c = a + off;
  out.r = off.norm();
  out.ok = true;
  return out;
}

/// The circle through a trunk's band points. Candidates: Kåsa's algebraic fit and up to 96
/// three-point circles (a fixed pseudo-random sequence, so the result is deterministic); the one
/// with the most inliers is refined by robust Gauss–Newton. A free radius below rmin fails the
/// fit; above rmax (an arc seen from one side), the radius is clamped and only the centre fitted.
Circle fit_trunk_circle(const std::vector<Eigen::Vector2d>& p, double rmin, double rmax,
                        double inlier_m) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : p) mean += q;
  mean /= static_cast<double>(p.size());
  Circle best = kasa_fit(p, mean);
  if (!best.ok || best.r > 10.0 * rmax) {
    best.c = mean;  // nearly collinear points
    best.r = rmax;
    best.ok = true;
  }
  auto score = support(p, best, inlier_m);
  const std::size_t n = p.size();
  std::uint64_t state = 0x853C49E6748FEA9BULL ^ n;
  auto next = [&state, n]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::size_t>((state >> 33) % n);
  };
  for (int it = 0; it < 96 && n >= 3; ++it) {
    const std::size_t i = next(), j = next(), k = next();
    if (i == j || j == k || i == k) continue;
    const Circle c = circumcircle(p[i], p[j], p[k]);
    if (!c.ok || c.r < rmin || c.r > rmax) continue;
    const auto s = support(p, c, inlier_m);
    if (s.first > score.first || (s.first == score.first && s.second < score.second)) {
      best = c;
      score = s;
    }
  }
  const double tukey = 2.0 * inlier_m;
  Circle g = geometric_fit(p, best, false, tukey);
  if (g.ok && g.r < rmin) {
    g.ok = false;  // thinner than any trunk: a shoot, a wire, a single scan line
    return g;
  }
  if (!g.ok || g.r > rmax) {
    // Clamp the radius; keep the centre on the side of the arc the fit chose.
    const Circle start = g.ok ? g : best;
    Eigen::Vector2d dir = start.c - mean;
    if (dir.norm() < 1e-9) dir = Eigen::Vector2d(1.0, 0.0);
    Circle k;
    k.r = std::clamp(start.r, rmin, rmax);
    k.c = mean + dir.normalized() * k.r;
    k.ok = true;
    g = geometric_fit(p, k, true, tukey);
  }
  return g;
}

}  // namespace

std::vector<Trunk> detect_trunks(const Eigen::Ref<const PointCloud>& cloud,
                                 const TrunkDetectorConfig& config, TrunkStats* stats) {
  validate(config);
  if (cloud.rows() == 0) {
    throw std::invalid_argument("cloud: is empty (no points to detect trunks in)");
  }
  const auto t0 = Clock::now();
  const GroundModel ground = estimate_ground(cloud, config.ground);
  const double ground_ms = ms_since(t0);
  std::vector<Trunk> trunks = detect_trunks(cloud, ground, config, stats);
  if (stats) stats->ground_ms = ground_ms;
  return trunks;
}

std::vector<Trunk> detect_trunks(const Eigen::Ref<const PointCloud>& cloud,
                                 const GroundModel& ground, const TrunkDetectorConfig& config,
                                 TrunkStats* stats) {
  validate(config);
  if (cloud.rows() == 0) {
    throw std::invalid_argument("cloud: is empty (no points to detect trunks in)");
  }
  if (ground.width <= 0 || ground.height <= 0 || !(ground.cell_m > 0.0) ||
      ground.z_m.size() != static_cast<std::size_t>(ground.width) * ground.height) {
    throw std::invalid_argument("ground: the GroundModel is empty or inconsistent");
  }
  TrunkStats st;
  st.input_points = static_cast<std::size_t>(cloud.rows());

  // 1. The band above the local ground (before any kd-tree).
  auto t = Clock::now();
  std::vector<BandPoint> band;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    const float x = cloud(i, 0), y = cloud(i, 1), z = cloud(i, 2);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++st.dropped_points;
      continue;
    }
    const double h = z - ground.height_at(x, y);
    if (h < config.band_min_m || h > config.band_max_m) continue;
    band.push_back({x, y, z, static_cast<float>(h), 1});
  }
  st.band_points = band.size();
  std::vector<BandPoint> vox = voxelize(std::move(band), config.voxel_m);
  st.voxels = vox.size();
  st.band_ms = ms_since(t);

  std::vector<Trunk> trunks;
  if (vox.empty()) {
    if (stats) *stats = st;
    return trunks;
  }

  // 2. PCL Euclidean clustering over a kd-tree of the voxel centroids.
  t = Clock::now();
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
  pc->points.reserve(vox.size());
  for (const auto& v : vox) pc->points.emplace_back(v.x, v.y, v.z);
  pc->width = static_cast<std::uint32_t>(pc->points.size());
  pc->height = 1;
  pc->is_dense = true;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(pc);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(config.cluster_tolerance_m);
  ec.setMinClusterSize(1);  // every cluster is counted; the filters below reject
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(pc);
  ec.extract(clusters);
  st.clusters = clusters.size();
  st.cluster_ms = ms_since(t);

  // 3. Filters and circle fits.
  t = Clock::now();
  const double band_height = config.band_max_m - config.band_min_m;
  std::vector<Eigen::Vector2d> xy;
  for (const auto& cl : clusters) {
    const auto& idx = cl.indices;
    const int n = static_cast<int>(idx.size());
    if (n < config.min_cluster_points || n > config.max_cluster_points) {
      ++st.rejected;
      continue;
    }
    float x0 = vox[idx[0]].x, x1 = x0, y0 = vox[idx[0]].y, y1 = y0, h0 = vox[idx[0]].h, h1 = h0;
    xy.clear();
    for (const int i : idx) {
      const BandPoint& v = vox[i];
      x0 = std::min(x0, v.x);
      x1 = std::max(x1, v.x);
      y0 = std::min(y0, v.y);
      y1 = std::max(y1, v.y);
      h0 = std::min(h0, v.h);
      h1 = std::max(h1, v.h);
      xy.emplace_back(v.x, v.y);
    }
    const double footprint = std::max(x1 - x0, y1 - y0);
    if (footprint > config.max_footprint_m || footprint < config.min_radius_m ||
        (h1 - h0) < config.min_vertical_fraction * band_height) {
      ++st.rejected;
      continue;
    }
    Circle c =
        fit_trunk_circle(xy, config.min_radius_m, config.max_radius_m, config.circle_inlier_m);
    if (!c.ok) {
      ++st.rejected;
      continue;
    }
    // Refit on the inliers (drops branches, suckers and stray returns from the estimate).
    std::vector<Eigen::Vector2d> in;
    for (const auto& q : xy) {
      if (std::abs((q - c.c).norm() - c.r) <= config.circle_inlier_m) in.push_back(q);
    }
    if (in.size() >= 3 && in.size() < xy.size()) {
      const Circle c2 =
          fit_trunk_circle(in, config.min_radius_m, config.max_radius_m, config.circle_inlier_m);
      if (c2.ok) c = c2;
    }
    int support = 0;
    double sse = 0.0;
    int inliers = 0;
    for (const int i : idx) {
      const double e = std::abs((Eigen::Vector2d(vox[i].x, vox[i].y) - c.c).norm() - c.r);
      if (e <= config.circle_inlier_m) {
        ++inliers;
        sse += e * e;
        support += vox[i].count;
      }
    }
    const double rmse = inliers > 0 ? std::sqrt(sse / inliers) : 1e9;
    if (inliers < config.min_cluster_points || inliers < config.min_inlier_fraction * n ||
        rmse > config.max_fit_rmse_m) {
      ++st.rejected;
      continue;
    }
    Trunk tr;
    tr.center_m = c.c;
    tr.radius_m = c.r;
    tr.points = support;
    trunks.push_back(tr);
  }
  st.fit_ms = ms_since(t);
  // A stable order: by x, then y.
  std::sort(trunks.begin(), trunks.end(), [](const Trunk& a, const Trunk& b) {
    return a.center_m.x() != b.center_m.x() ? a.center_m.x() < b.center_m.x()
                                            : a.center_m.y() < b.center_m.y();
  });
  if (stats) *stats = st;
  return trunks;
}

std::vector<Trunk> detect_trunks(const PointCloud& cloud, const TrunkDetectorConfig& config,
                                 TrunkStats* stats) {
  return detect_trunks(Eigen::Ref<const PointCloud>(cloud), config, stats);
}

std::vector<Trunk> detect_trunks(const PointCloud& cloud, const GroundModel& ground,
                                 const TrunkDetectorConfig& config, TrunkStats* stats) {
  return detect_trunks(Eigen::Ref<const PointCloud>(cloud), ground, config, stats);
}

}  // namespace agronav
