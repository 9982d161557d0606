// SPDX-License-Identifier: Apache-2.0
// Trunk detection: the band above the local ground, a voxel grid, PCL Euclidean clustering,
// filters, and a robust circle fit per cluster. PCL types stay inside this file.
#include "agronav/mapping/trunks.hpp"
#include "agronav/core/geometry.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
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
  need(c.blob_radius_m > 0.0 && std::isfinite(c.blob_radius_m), "blob_radius_m must be positive");
  need(c.blob_background_m > 1.5 * c.blob_radius_m && std::isfinite(c.blob_background_m),
       "blob_background_m must exceed 1.5 * blob_radius_m");
  need(c.blob_separation_m >= c.blob_radius_m && std::isfinite(c.blob_separation_m),
       "blob_separation_m must be >= blob_radius_m");
  need(c.blob_weak_points >= 1 && c.blob_min_points >= c.blob_weak_points,
       "blob points must satisfy 1 <= blob_weak_points <= blob_min_points");
  need(c.blob_sigma >= c.blob_weak_sigma && c.blob_weak_sigma >= 0.0,
       "blob sigmas must satisfy 0 <= blob_weak_sigma <= blob_sigma");
  need(c.blob_min_levels >= 1, "blob_min_levels must be >= 1");
  need(c.blob_min_roundness >= 0.0 && c.blob_min_roundness <= 1.0,
       "blob_min_roundness must be in [0, 1]");
  need(c.max_circle_offset >= 0.0, "max_circle_offset must be >= 0");
  need(c.min_circle_inliers >= 3, "min_circle_inliers must be >= 3");
  need(c.canopy_check_m >= 0.0 && c.canopy_radius_m > 0.0,
       "canopy_check_m must be >= 0 and canopy_radius_m positive");
  need(c.min_canopy_fraction >= 0.0, "min_canopy_fraction must be >= 0");
  need(c.min_arc_sectors >= 0 && c.min_arc_sectors <= 8, "min_arc_sectors must be in [0, 8]");
  need(c.row_offset_m > 0.0, "row_offset_m must be positive");
  need(c.row_spacing_tolerance > 0.0 && c.row_spacing_tolerance < 0.5,
       "row_spacing_tolerance must be in (0, 0.5)");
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


/// How many of the 8 45° sectors around the circle's centre hold an inlier.
int arc_sectors(const std::vector<BandPoint>& vox, const std::vector<int>& idx, const Circle& c,
                double inlier_m) {
  unsigned mask = 0;
  for (const int i : idx) {
    const Eigen::Vector2d d = Eigen::Vector2d(vox[i].x, vox[i].y) - c.c;
    if (std::abs(d.norm() - c.r) > inlier_m) continue;
    const double a = std::atan2(d.y(), d.x()) + 3.14159265358979323846;
    mask |= 1u << std::clamp(static_cast<int>(a / (3.14159265358979323846 / 4.0)), 0, 7);
  }
  int n = 0;
  for (int s = 0; s < 8; ++s) n += (mask >> s) & 1u;
  return n;
}

/// Indices of 2-D points bucketed on a square grid, for radius queries.
class PointGrid {
 public:
  PointGrid(double cell) : cell_(cell) {}
  void add(const Eigen::Vector2d& p, int index) { cells_[key(p.x(), p.y())].push_back(index); }
  /// Calls f(index) for every index whose bucket lies within r of c (the caller checks the
  /// exact distance).
  template <typename F>
  void near(const Eigen::Vector2d& c, double r, F&& f) const {
    const auto x0 = cell_of(c.x() - r), x1 = cell_of(c.x() + r);
    const auto y0 = cell_of(c.y() - r), y1 = cell_of(c.y() + r);
    for (std::int64_t y = y0; y <= y1; ++y) {
      for (std::int64_t x = x0; x <= x1; ++x) {
        const auto it = cells_.find(detail::pack_cell(x, y));
        if (it == cells_.end()) continue;
        for (const int i : it->second) f(i);
      }
    }
  }

 private:
  std::int64_t cell_of(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
  std::int64_t key(double x, double y) const { return detail::pack_cell(cell_of(x), cell_of(y)); }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

/// What the band voxels around a blob centre say.
struct Blob {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  int n = 0;             ///< voxels within blob_radius_m
  int points = 0;        ///< cloud points of those voxels
  int levels = 0;        ///< occupied 0.1 m height levels of the band
  double background = 0.0;  ///< voxels expected within blob_radius_m from the ring around
  double radius = 0.0;   ///< median distance of the blob's voxels from the centre [m]
  double roundness = 1.0;  ///< smaller / larger eigenvalue of the spread out to the ring's edge
};

/// Moves a blob centre to the mean of its voxels (those of the lower band when there are
/// three, as low canopy and twigs reach the band's top), then measures it.
Blob measure_blob(const std::vector<BandPoint>& vox, const PointGrid& grid,
                  const std::vector<char>& free, Eigen::Vector2d c, const TrunkDetectorConfig& k) {
  const double r = k.blob_radius_m;
  const double low = k.band_min_m + 0.6 * (k.band_max_m - k.band_min_m);
  // The coordinate-wise median: a clump of weeds at one side does not drag it.
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    double m = v[v.size() / 2];
    if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + v.size() / 2));
    return m;
  };
  std::vector<double> xa, ya, xl, yl;
  for (int it = 0; it < 8; ++it) {
    xa.clear(), ya.clear(), xl.clear(), yl.clear();
    grid.near(c, r, [&](int i) {
      const Eigen::Vector2d p(vox[i].x, vox[i].y);
      if (!free[i] || (p - c).squaredNorm() > r * r) return;
      xa.push_back(p.x());
      ya.push_back(p.y());
      if (vox[i].h <= low) {
        xl.push_back(p.x());
        yl.push_back(p.y());
      }
    });
    if (xa.empty()) break;
    const bool use_low = xl.size() >= 3;
    const Eigen::Vector2d next(median(use_low ? xl : xa), median(use_low ? yl : ya));
    const bool done = (next - c).squaredNorm() < 1e-8;
    c = next;
    if (done) break;
  }
  Blob b;
  b.c = c;
  const double ring0 = 1.5 * r, ring1 = k.blob_background_m;
  std::vector<char> level(64, 0);
  std::vector<double> dist;
  int ring = 0, all = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum2 = Eigen::Matrix2d::Zero();
  grid.near(c, ring1, [&](int i) {
    if (!free[i]) return;
    const Eigen::Vector2d p(vox[i].x, vox[i].y);
    const double d = (p - c).norm();
    if (d <= ring1) {
      ++all;
      sum += p - c;
      sum2 += (p - c) * (p - c).transpose();
    }
    if (d <= r) {
      ++b.n;
      b.points += vox[i].count;
      dist.push_back(d);
      const int l = static_cast<int>((vox[i].h - k.band_min_m) / 0.1);
      level[static_cast<std::size_t>(std::clamp(l, 0, 63))] = 1;
    } else if (d >= ring0 && d <= ring1) {
      ++ring;
    }
  });
  b.levels = static_cast<int>(std::count(level.begin(), level.end(), 1));
  if (all >= 3) {
    const Eigen::Vector2d mean = sum / all;
    const Eigen::Matrix2d cov = sum2 / all - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    const double big = es.eigenvalues()(1);
    b.roundness = big > 0.0 ? std::max(0.0, es.eigenvalues()(0)) / big : 1.0;
  }
  b.background = ring * (r * r) / (ring1 * ring1 - ring0 * ring0);
  if (!dist.empty()) {
    std::nth_element(dist.begin(), dist.begin() + dist.size() / 2, dist.end());
    b.radius = dist[dist.size() / 2];
  }
  return b;
}

/// Whether the row structure confirms a weak blob at w: it lies on the line through two found
/// trunks of a row (within row_offset_m), a whole number of local tree spacings from both.
bool row_confirms(const Eigen::Vector2d& w, const std::vector<Trunk>& found,
                  const PointGrid& grid, const TrunkDetectorConfig& k) {
  // The local tree spacing: the median nearest-neighbour distance of the found trunks near w.
  std::vector<int> near;
  grid.near(w, 6.0, [&](int i) {
    if ((found[i].center_m - w).norm() <= 6.0) near.push_back(i);
  });
  if (near.size() < 2) return false;
  std::vector<double> nn;
  for (const int i : near) {
    double best = 1e300;
    for (const int j : near) {
      if (i != j) best = std::min(best, (found[i].center_m - found[j].center_m).norm());
    }
    nn.push_back(best);
  }
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  const double s = nn[nn.size() / 2];
  auto whole = [&](double d) {
    const double q = d / s;
    return q >= 0.5 && std::abs(q - std::round(q)) <= k.row_spacing_tolerance;
  };
  for (std::size_t a = 0; a < near.size(); ++a) {
    const Eigen::Vector2d pa = found[near[a]].center_m;
    if ((pa - w).norm() > 3.5 * s || !whole((pa - w).norm())) continue;
    for (std::size_t b = a + 1; b < near.size(); ++b) {
      const Eigen::Vector2d pb = found[near[b]].center_m;
      const double ab = (pb - pa).norm();
      if (ab < 0.5 * s || ab > 2.5 * s || (pb - w).norm() > 3.5 * s) continue;
      if (!whole((pb - w).norm())) continue;
      const Eigen::Vector2d u = (pb - pa) / ab;
      const Eigen::Vector2d d = w - pa;
      if (std::abs(d.x() * u.y() - d.y() * u.x()) <= k.row_offset_m) return true;
    }
  }
  return false;
}

/// Whether the row's lattice confirms a weak blob at w, where the two trunks beside it that
/// row_confirms needs are missing (runs of missing trees): the found trunks within 10 m that lie
/// on one line through w (within row_offset_m; the line through w and a found trunk that most
/// others lie on) are the row; its tree spacing s is the median of their consecutive steps up to
/// 1.5 times the shortest; w is confirmed when the row's trunks within 4.5 s lie at whole
/// multiples of s from it (within 0.2 s; at least two, on both sides of w, and at least 60 % of
/// them), and none nearer than 0.7 s. A blob between two trunks one spacing apart, or off the
/// row's rhythm, is not.
bool lattice_confirms(const Eigen::Vector2d& w, const std::vector<Trunk>& found,
                      const PointGrid& grid, const TrunkDetectorConfig& k) {
  std::vector<Eigen::Vector2d> near;
  grid.near(w, 10.0, [&](int i) {
    const double d = (found[i].center_m - w).norm();
    if (d <= 10.0 && d > 0.3) near.push_back(found[i].center_m);
  });
  if (near.size() < 2) return false;
  auto across = [&](const Eigen::Vector2d& u, const Eigen::Vector2d& q) {
    return std::abs(cross2(u, q - w));
  };
  Eigen::Vector2d best_u = Eigen::Vector2d::Zero();
  int best_count = 0;
  for (const auto& q : near) {
    const Eigen::Vector2d u = (q - w).normalized();
    int count = 0;
    for (const auto& r : near) count += across(u, r) <= k.row_offset_m;
    if (count > best_count) best_count = count, best_u = u;
  }
  if (best_count < 2) return false;
  std::vector<double> t;
  for (const auto& r : near) {
    if (across(best_u, r) <= k.row_offset_m) t.push_back((r - w).dot(best_u));
  }
  std::sort(t.begin(), t.end());
  std::vector<double> steps;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] - t[i - 1] > 0.5) steps.push_back(t[i] - t[i - 1]);
  }
  if (steps.empty()) return false;
  const double shortest = *std::min_element(steps.begin(), steps.end());
  steps.erase(std::remove_if(steps.begin(), steps.end(),
                             [&](double d) { return d > 1.5 * shortest; }),
              steps.end());
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double s = steps[steps.size() / 2];
  int within = 0, on = 0;
  bool before = false, after = false;
  for (const double ti : t) {
    if (std::abs(ti) > 4.5 * s) continue;
    if (std::abs(ti) < 0.7 * s) return false;
    ++within;
    const double q = ti / s;
    if (std::abs(q - std::round(q)) <= 0.2) {
      ++on;
      (ti < 0.0 ? before : after) = true;
    }
  }
  return on >= 2 && before && after && 10 * on >= 6 * within;
}

Trunk blob_trunk(const Blob& b, const TrunkDetectorConfig& k) {
  Trunk t;
  t.center_m = b.c;
  t.radius_m = std::clamp(b.radius, k.min_radius_m, k.max_radius_m);
  t.points = b.points;
  return t;
}

/// Points of the canopy layer within canopy_radius_m of each position.
std::vector<int> canopy_counts(const std::vector<Eigen::Vector2d>& canopy, const PointGrid& grid,
                               const std::vector<Eigen::Vector2d>& at, double radius) {
  std::vector<int> out;
  for (const auto& c : at) {
    int n = 0;
    grid.near(c, radius, [&](int i) {
      if ((canopy[i] - c).squaredNorm() <= radius * radius) ++n;
    });
    out.push_back(n);
  }
  return out;
}

/// Which voxels lie farther than `sep` from every trunk in `found_grid`.
std::vector<char> free_voxels(const std::vector<BandPoint>& vox, const std::vector<Trunk>& trunks,
                              const PointGrid& found_grid, double sep) {
  std::vector<char> free(vox.size(), 1);
  for (std::size_t i = 0; i < vox.size(); ++i) {
    const Eigen::Vector2d p(vox[i].x, vox[i].y);
    found_grid.near(p, sep, [&](int t) {
      if ((trunks[t].center_m - p).norm() <= sep) free[i] = 0;
    });
  }
  return free;
}

/// The free voxels with at least blob_weak_points free voxels within blob_radius_m, as
/// (−count, index).
std::vector<std::pair<int, int>> peaks_first(const std::vector<BandPoint>& vox,
                                             const PointGrid& grid, const std::vector<char>& free,
                                             const TrunkDetectorConfig& k) {
  const double r = k.blob_radius_m;
  // Voxels by how many free voxels lie within r of them: the peaks first.
  std::vector<std::pair<int, int>> order;
  for (std::size_t i = 0; i < vox.size(); ++i) {
    if (!free[i]) continue;
    const Eigen::Vector2d p(vox[i].x, vox[i].y);
    int n = 0;
    grid.near(p, r, [&](int j) {
      if (free[j] && (Eigen::Vector2d(vox[j].x, vox[j].y) - p).squaredNorm() <= r * r) ++n;
    });
    if (n >= k.blob_weak_points) order.emplace_back(-n, static_cast<int>(i));
  }
  std::sort(order.begin(), order.end());
  return order;
}

/// Measures a blob at each peak not yet claimed by one before it: appends the strong ones to
/// `trunks` (and `found_grid`) and returns the weak ones.
std::vector<Blob> take_strong_blobs(const std::vector<BandPoint>& vox, const PointGrid& grid,
                                    const std::vector<char>& free, PointGrid& found_grid,
                                    std::vector<Trunk>& trunks, const TrunkDetectorConfig& k,
                                    TrunkStats& st) {
  const double sep = k.blob_separation_m, r = k.blob_radius_m;
  std::vector<char> seen(vox.size(), 0);
  std::vector<Blob> weak;
  auto claim = [&](const Eigen::Vector2d& c, double radius) {
    grid.near(c, radius, [&](int j) {
      if ((Eigen::Vector2d(vox[j].x, vox[j].y) - c).norm() <= radius) seen[j] = 1;
    });
  };
  for (const auto& [neg_n, i] : peaks_first(vox, grid, free, k)) {
    if (seen[i]) continue;
    const Blob b = measure_blob(vox, grid, free, {vox[i].x, vox[i].y}, k);
    ++st.blob_candidates;
    const double sd = std::sqrt(b.background + 1.0);
    const bool strong = b.n >= k.blob_min_points && b.n >= b.background + k.blob_sigma * sd &&
                        b.levels >= k.blob_min_levels;
    const bool maybe = b.n >= k.blob_weak_points && b.n >= b.background + k.blob_weak_sigma * sd &&
                       b.levels >= k.blob_min_levels - 1;
    const bool round = b.roundness >= k.blob_min_roundness;
    bool clash = !round;  // along a line, or a trunk found already lies too close
    found_grid.near(b.c, sep, [&](int t) {
      if ((trunks[t].center_m - b.c).norm() < sep) clash = true;
    });
    if (clash || !(strong || maybe)) {
      ++st.blob_rejected;
      claim(b.c, r);
      claim({vox[i].x, vox[i].y}, 0.5 * r);
      continue;
    }
    claim(b.c, sep);
    if (strong) {
      found_grid.add(b.c, static_cast<int>(trunks.size()));
      trunks.push_back(blob_trunk(b, k));
    } else {
      weak.push_back(b);
    }
  }
  return weak;
}

/// Weak blobs: only where the row structure (the trunks found above) confirms them and, where
/// the found trees carry a canopy, with a canopy above them (a row's gap has none).
void confirm_weak_blobs(const std::vector<Blob>& weak, const std::vector<Eigen::Vector2d>& canopy,
                        const PointGrid& found_grid, std::vector<Trunk>& trunks,
                        const TrunkDetectorConfig& k, TrunkStats& st) {
  PointGrid canopy_grid(k.canopy_radius_m);
  for (std::size_t i = 0; i < canopy.size(); ++i) canopy_grid.add(canopy[i], static_cast<int>(i));
  std::vector<Eigen::Vector2d> at;
  for (const Trunk& t : trunks) at.push_back(t.center_m);
  std::vector<int> typical = canopy_counts(canopy, canopy_grid, at, k.canopy_radius_m);
  double need = 0.0;
  if (!typical.empty()) {
    std::nth_element(typical.begin(), typical.begin() + typical.size() / 2, typical.end());
    need = k.min_canopy_fraction * typical[typical.size() / 2];
  }
  at.clear();
  for (const Blob& b : weak) at.push_back(b.c);
  const std::vector<int> above = canopy_counts(canopy, canopy_grid, at, k.canopy_radius_m);
  const std::size_t confirmed_from = trunks.size();
  for (std::size_t w = 0; w < weak.size(); ++w) {
    const Blob& b = weak[w];
    if (above[w] >= need && (row_confirms(b.c, trunks, found_grid, k) ||
                             lattice_confirms(b.c, trunks, found_grid, k))) {
      trunks.push_back(blob_trunk(b, k));
    } else {
      ++st.blob_rejected;
    }
  }
  st.row_trunks = trunks.size() - confirmed_from;
}

/// Blobs among the band voxels farther than blob_separation_m from every trunk found so far;
/// appends the strong ones and the weak ones the row structure confirms.
void find_blobs(const std::vector<BandPoint>& vox, const std::vector<Eigen::Vector2d>& canopy,
                std::vector<Trunk>& trunks, const TrunkDetectorConfig& k, TrunkStats& st) {
  PointGrid found_grid(k.blob_separation_m);
  for (std::size_t i = 0; i < trunks.size(); ++i) {
    found_grid.add(trunks[i].center_m, static_cast<int>(i));
  }
  const std::vector<char> free = free_voxels(vox, trunks, found_grid, k.blob_separation_m);
  PointGrid grid(k.blob_radius_m);
  for (std::size_t i = 0; i < vox.size(); ++i) {
    if (free[i]) grid.add({vox[i].x, vox[i].y}, static_cast<int>(i));
  }
  const std::size_t first_blob = trunks.size();
  const std::vector<Blob> weak = take_strong_blobs(vox, grid, free, found_grid, trunks, k, st);
  st.blob_trunks = trunks.size() - first_blob;
  confirm_weak_blobs(weak, canopy, found_grid, trunks, k, st);
}

/// The band above the local ground as voxels, and the canopy points in the canopy_check_m above
/// the band.
struct Band {
  std::vector<BandPoint> vox;
  std::vector<Eigen::Vector2d> canopy;
};

Band band_above_ground(const Eigen::Ref<const PointCloud>& cloud, const GroundModel& ground,
                       const TrunkDetectorConfig& config, TrunkStats& st) {
  std::vector<BandPoint> band;
  Band out;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    const float x = cloud(i, 0), y = cloud(i, 1), z = cloud(i, 2);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++st.dropped_points;
      continue;
    }
    const double h = z - ground.height_at(x, y);
    if (h > config.band_max_m && h <= config.band_max_m + config.canopy_check_m) {
      out.canopy.emplace_back(x, y);
    }
    if (h < config.band_min_m || h > config.band_max_m) continue;
    band.push_back({x, y, z, static_cast<float>(h), 1});
  }
  st.band_points = band.size();
  out.vox = voxelize(std::move(band), config.voxel_m);
  st.voxels = out.vox.size();
  return out;
}

/// PCL Euclidean clustering over a kd-tree of the voxel centroids.
std::vector<pcl::PointIndices> euclidean_clusters(const std::vector<BandPoint>& vox,
                                                  double tolerance_m) {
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
  ec.setClusterTolerance(tolerance_m);
  ec.setMinClusterSize(1);  // every cluster is counted; the filters below reject
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(pc);
  ec.extract(clusters);
  return clusters;
}

/// The footprint of a cluster: its larger horizontal extent, its extent in height above the
/// ground [m], and its voxels in 2-D.
struct ClusterShape {
  double footprint_m = 0.0;
  double height_m = 0.0;
  std::vector<Eigen::Vector2d> xy;
};

ClusterShape shape_of(const std::vector<BandPoint>& vox, const std::vector<int>& idx) {
  ClusterShape s;
  float x0 = vox[idx[0]].x, x1 = x0, y0 = vox[idx[0]].y, y1 = y0, h0 = vox[idx[0]].h, h1 = h0;
  for (const int i : idx) {
    const BandPoint& v = vox[i];
    x0 = std::min(x0, v.x);
    x1 = std::max(x1, v.x);
    y0 = std::min(y0, v.y);
    y1 = std::max(y1, v.y);
    h0 = std::min(h0, v.h);
    h1 = std::max(h1, v.h);
    s.xy.emplace_back(v.x, v.y);
  }
  s.footprint_m = std::max(x1 - x0, y1 - y0);
  s.height_m = h1 - h0;
  return s;
}

/// The trunk circle through a cluster's voxels, refitted on its inliers.
Circle cluster_circle(const std::vector<Eigen::Vector2d>& xy, const TrunkDetectorConfig& config) {
  Circle c =
      fit_trunk_circle(xy, config.min_radius_m, config.max_radius_m, config.circle_inlier_m);
  if (!c.ok) return c;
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
  return c;
}

/// The trunk of circle `c`, if the cluster's voxels support it well enough.
std::optional<Trunk> supported_trunk(const std::vector<BandPoint>& vox,
                                     const std::vector<int>& idx, const Circle& c,
                                     const TrunkDetectorConfig& config) {
  const int n = static_cast<int>(idx.size());
  int support = 0;
  double sse = 0.0;
  int inliers = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const int i : idx) {
    const Eigen::Vector2d q(vox[i].x, vox[i].y);
    const double e = std::abs((q - c.c).norm() - c.r);
    if (e <= config.circle_inlier_m) {
      ++inliers;
      sse += e * e;
      support += vox[i].count;
      centroid += q;
    }
  }
  const double rmse = inliers > 0 ? std::sqrt(sse / inliers) : 1e9;
  const double offset = inliers > 0 ? (centroid / inliers - c.c).norm() : 1e9;
  // A densely sampled arc places the centre even when seen from one side; a sparse one must
  // go round the trunk.
  const bool dense_arc = inliers >= 3 * config.min_circle_inliers;
  const bool round_arc =
      offset <= config.max_circle_offset * c.r + config.circle_inlier_m &&
      arc_sectors(vox, idx, c, config.circle_inlier_m) >= config.min_arc_sectors;
  if (inliers < std::max(config.min_cluster_points, config.min_circle_inliers) ||
      inliers < config.min_inlier_fraction * n || rmse > config.max_fit_rmse_m ||
      !(dense_arc || round_arc)) {
    return std::nullopt;
  }
  Trunk tr;
  tr.center_m = c.c;
  tr.radius_m = c.r;
  tr.points = support;
  return tr;
}

/// The trunk a cluster is, or none (counted among the rejections in `st`).
std::optional<Trunk> cluster_trunk(const std::vector<BandPoint>& vox, const std::vector<int>& idx,
                                   const TrunkDetectorConfig& config, TrunkStats& st) {
  const int n = static_cast<int>(idx.size());
  if (n < config.min_cluster_points || n > config.max_cluster_points) {
    ++st.rejected_size;
    return std::nullopt;
  }
  const ClusterShape shape = shape_of(vox, idx);
  const double band_height = config.band_max_m - config.band_min_m;
  if (shape.footprint_m > config.max_footprint_m || shape.footprint_m < config.min_radius_m ||
      shape.height_m < config.min_vertical_fraction * band_height) {
    ++st.rejected_shape;
    return std::nullopt;
  }
  const Circle c = cluster_circle(shape.xy, config);
  std::optional<Trunk> trunk;
  if (c.ok) trunk = supported_trunk(vox, idx, c, config);
  if (!trunk) ++st.rejected_fit;
  return trunk;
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
  const Band band = band_above_ground(cloud, ground, config, st);
  st.band_ms = ms_since(t);

  std::vector<Trunk> trunks;
  if (band.vox.empty()) {
    if (stats) *stats = st;
    return trunks;
  }

  // 2. PCL Euclidean clustering over a kd-tree of the voxel centroids.
  t = Clock::now();
  const std::vector<pcl::PointIndices> clusters =
      euclidean_clusters(band.vox, config.cluster_tolerance_m);
  st.clusters = clusters.size();
  st.cluster_ms = ms_since(t);

  // 3. Filters and circle fits.
  t = Clock::now();
  for (const auto& cl : clusters) {
    if (auto trunk = cluster_trunk(band.vox, cl.indices, config, st)) trunks.push_back(*trunk);
  }
  st.rejected = st.rejected_size + st.rejected_shape + st.rejected_fit;
  st.circle_trunks = trunks.size();
  find_blobs(band.vox, band.canopy, trunks, config, st);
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
