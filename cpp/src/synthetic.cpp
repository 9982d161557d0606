// SPDX-License-Identifier: Apache-2.0
// Synthetic orchards: SLAM-like clouds with ground truth, deterministic for a seed.
//
// Every random draw comes from one std::mt19937_64 through the distributions below (not the
// std:: ones, whose output differs between standard libraries), in a fixed order, so a spec gives
// the same cloud everywhere.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/synthetic.hpp"

namespace agronav {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Portable random numbers on top of std::mt19937_64 (whose sequence the standard fixes).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n).
  std::uint64_t index(std::uint64_t n) {
    // Rejection sampling avoids the modulo bias.
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t v;
    do {
      v = engine_();
    } while (v >= limit);
    return v % n;
  }
  /// Standard normal (Box–Muller; both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1;
    do {
      u1 = uniform();
    } while (u1 <= 1e-300);
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }
  double normal(double sigma) { return sigma * normal(); }
  bool chance(double p) { return uniform() < p; }
  /// A count with the given mean: floor(mean) plus one with the fractional part's probability.
  std::size_t count(double mean) {
    const double f = std::floor(mean);
    return static_cast<std::size_t>(f) + (chance(mean - f) ? 1 : 0);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Terrain: a plane of the given slope plus two crossing sinusoids with seed-derived phases.
struct Terrain {
  double slope = 0.0;
  Eigen::Vector2d slope_dir{1.0, 0.0};
  double amplitude = 0.0;
  double wavelength = 12.0;
  double phase1 = 0.0, phase2 = 0.0;

  explicit Terrain(const OrchardSpec& s)
      : slope(s.ground_slope),
        slope_dir(std::cos(s.slope_heading_rad), std::sin(s.slope_heading_rad)),
        amplitude(s.undulation_m),
        wavelength(s.undulation_wavelength_m) {
    Random r(s.seed ^ 0x9E3779B97F4A7C15ULL);
    phase1 = r.uniform(0.0, 2.0 * kPi);
    phase2 = r.uniform(0.0, 2.0 * kPi);
  }
  double operator()(double x, double y) const {
    double z = slope * (slope_dir.x() * x + slope_dir.y() * y);
    if (amplitude != 0.0) {
      const double k = 2.0 * kPi / wavelength;
      const double a1 = std::cos(0.3) * x + std::sin(0.3) * y;
      const double a2 = std::cos(1.9) * x + std::sin(1.9) * y;
      z += amplitude * 0.5 * (std::sin(k * a1 + phase1) + std::sin(0.8 * k * a2 + phase2));
    }
    return z;
  }
};

/// The geometry of one block: positions of row r at along-row parameter s (metres along row 0).
class BlockGeometry {
 public:
  explicit BlockGeometry(const OrchardBlockSpec& b) : b_(b) {
    u_ = {std::cos(b.heading_rad), std::sin(b.heading_rad)};
    n_ = {-u_.y(), u_.x()};
    curved_ = b.curve_radius_m > 0.0;
    length_ = (b.trees_per_row - 1) * b.tree_spacing_m;
    width_ = (b.rows - 1) * b.row_spacing_m;
    if (curved_) center_ = b.origin_m - b.curve_radius_m * n_;
  }
  bool curved() const { return curved_; }
  double length() const { return length_; }
  double width() const { return width_; }

  /// Point at along-row parameter s [m along row 0] and lateral offset v [m, + to the left].
  Eigen::Vector2d at(double s, double v) const {
    if (!curved_) return b_.origin_m + s * u_ + v * n_;
    const double theta = s / b_.curve_radius_m;
    const double rho = b_.curve_radius_m + v;
    const double a = b_.heading_rad + kPi / 2 - theta;
    return center_ + rho * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  /// Unit direction across the rows (towards higher row indices) at parameter s.
  Eigen::Vector2d across(double s) const {
    if (!curved_) return n_;
    const double a = b_.heading_rad + kPi / 2 - s / b_.curve_radius_m;
    return {std::cos(a), std::sin(a)};
  }
  /// (s, v) coordinates of a point (inverse of at).
  Eigen::Vector2d local(const Eigen::Vector2d& p) const {
    if (!curved_) {
      const Eigen::Vector2d d = p - b_.origin_m;
      return {d.dot(u_), d.dot(n_)};
    }
    const Eigen::Vector2d d = p - center_;
    double a = b_.heading_rad + kPi / 2 - std::atan2(d.y(), d.x());
    a = std::remainder(a, 2.0 * kPi);
    return {a * b_.curve_radius_m, d.norm() - b_.curve_radius_m};
  }
  /// True when p lies within `margin` of the block's rows (its footprint grown by the headland).
  bool inside(const Eigen::Vector2d& p, double margin) const {
    const Eigen::Vector2d l = local(p);
    return l.x() >= -margin && l.x() <= length_ + margin && l.y() >= -margin &&
           l.y() <= width_ + margin;
  }
  /// The line at lateral offset v from s = 0 to s = length: 2 points straight, ≤ 0.5 m steps
  /// curved.
  Polyline2D line(double v) const {
    if (!curved_) return {at(0.0, v), at(length_, v)};
    const int steps = std::max(2, static_cast<int>(std::ceil(length_ / 0.5)));
    Polyline2D out;
    for (int i = 0; i <= steps; ++i) out.push_back(at(length_ * i / steps, v));
    return out;
  }

 private:
  OrchardBlockSpec b_;
  Eigen::Vector2d u_, n_, center_ = Eigen::Vector2d::Zero();
  bool curved_ = false;
  double length_ = 0.0, width_ = 0.0;
};

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("OrchardSpec: " + what);
}

void validate(const OrchardSpec& s) {
  check(!s.blocks.empty(), "blocks is empty");
  for (std::size_t i = 0; i < s.blocks.size(); ++i) {
    const auto& b = s.blocks[i];
    const std::string p = "blocks[" + std::to_string(i) + "].";
    check(b.rows >= 1, p + "rows must be >= 1");
    check(b.trees_per_row >= 2, p + "trees_per_row must be >= 2");
    check(b.row_spacing_m > 0.0 && std::isfinite(b.row_spacing_m), p + "row_spacing_m must be > 0");
    check(b.tree_spacing_m > 0.0 && std::isfinite(b.tree_spacing_m),
          p + "tree_spacing_m must be > 0");
    check(std::isfinite(b.heading_rad) && b.origin_m.allFinite(),
          p + "heading_rad and origin_m must be finite");
    check(b.curve_radius_m >= 0.0, p + "curve_radius_m must be >= 0");
    if (b.curve_radius_m > 0.0) {
      check(b.curve_radius_m >= 2.0 * b.row_spacing_m,
            p + "curve_radius_m must be >= 2 row spacings");
      check((b.trees_per_row - 1) * b.tree_spacing_m < 1.5 * kPi * b.curve_radius_m,
            p + "curved rows must span less than 270 degrees");
    }
    check(static_cast<double>(b.rows) * b.trees_per_row <= 1e6, p + "more than 1e6 tree positions");
  }
  check(s.density >= 0.0 && s.density <= 1.0, "density must be in [0, 1]");
  check(s.trunk_radius_min_m > 0.0 && s.trunk_radius_max_m >= s.trunk_radius_min_m,
        "trunk radii must satisfy 0 < trunk_radius_min_m <= trunk_radius_max_m");
  check(s.canopy_radius_min_m > 0.0 && s.canopy_radius_max_m >= s.canopy_radius_min_m,
        "canopy radii must satisfy 0 < canopy_radius_min_m <= canopy_radius_max_m");
  check(s.canopy_base_m > 0.0 && s.canopy_top_m > s.canopy_base_m,
        "canopy heights must satisfy 0 < canopy_base_m < canopy_top_m");
  check(std::isfinite(s.ground_slope) && std::abs(s.ground_slope) <= 1.0,
        "ground_slope must be in [-1, 1]");
  check(s.undulation_m >= 0.0 && s.undulation_wavelength_m > 0.0,
        "undulation_m must be >= 0 and undulation_wavelength_m > 0");
  check(s.ground_noise_m >= 0.0, "ground_noise_m must be >= 0");
  check(s.trunk_position_noise_m >= 0.0, "trunk_position_noise_m must be >= 0");
  check(s.trunk_surface_noise_m >= 0.0, "trunk_surface_noise_m must be >= 0");
  check(s.grass_tufts_per_100m2 >= 0.0, "grass_tufts_per_100m2 must be >= 0");
  check(s.low_branch_probability >= 0.0 && s.low_branch_probability <= 1.0,
        "low_branch_probability must be in [0, 1]");
  check(s.sucker_probability >= 0.0 && s.sucker_probability <= 1.0,
        "sucker_probability must be in [0, 1]");
  check(s.outlier_fraction >= 0.0 && s.outlier_fraction <= 1.0,
        "outlier_fraction must be in [0, 1]");
  check(s.trunk_side_half_angle_rad > 0.0 && s.trunk_side_half_angle_rad <= kPi / 2,
        "trunk_side_half_angle_rad must be in (0, pi/2]");
  check(s.surface_keep_fraction > 0.0 && s.surface_keep_fraction <= 1.0,
        "surface_keep_fraction must be in (0, 1]");
  check(s.point_spacing_m >= 0.005 && std::isfinite(s.point_spacing_m),
        "point_spacing_m must be >= 0.005");
  check(s.headland_m >= 0.0 && std::isfinite(s.headland_m), "headland_m must be >= 0");
}

/// Accumulates points, thinning surface samples by surface_keep_fraction.
class CloudBuilder {
 public:
  CloudBuilder(Random& rng, double keep) : rng_(rng), keep_(keep) {}
  void surface(double x, double y, double z) {
    if (keep_ < 1.0 && !rng_.chance(keep_)) return;
    add(x, y, z);
  }
  void add(double x, double y, double z) {
    pts_.push_back(static_cast<float>(x));
    pts_.push_back(static_cast<float>(y));
    pts_.push_back(static_cast<float>(z));
  }
  std::size_t size() const { return pts_.size() / 3; }
  PointCloud take() {
    PointCloud cloud(static_cast<Eigen::Index>(size()), 3);
    std::copy(pts_.begin(), pts_.end(), cloud.data());
    pts_.clear();
    pts_.shrink_to_fit();
    return cloud;
  }

 private:
  Random& rng_;
  double keep_;
  std::vector<float> pts_;
};

struct TreeSite {
  Eigen::Vector2d center;
  Eigen::Vector2d across;  ///< row normal at the tree
  double radius;
  int block, row;
};

}  // namespace

double orchard_ground_height(const OrchardSpec& spec, double x_m, double y_m) {
  return Terrain(spec)(x_m, y_m);
}

SyntheticOrchard simulate_orchard(const OrchardSpec& spec) {
  validate(spec);
  Random rng(spec.seed);
  const Terrain ground(spec);
  const double h = spec.point_spacing_m;
  SyntheticOrchard out;
  OrchardTruth& truth = out.truth;

  // --- layout, truth lines, kept trees --------------------------------------------------------
  std::vector<BlockGeometry> geoms;
  std::vector<TreeSite> sites;
  for (std::size_t bi = 0; bi < spec.blocks.size(); ++bi) {
    const OrchardBlockSpec& b = spec.blocks[bi];
    const BlockGeometry g(b);
    geoms.push_back(g);
    const int block = static_cast<int>(bi);
    const int first_row = static_cast<int>(truth.rows.size());
    for (int r = 0; r < b.rows; ++r) {
      truth.rows.push_back({block, g.line(r * b.row_spacing_m)});
    }
    for (int r = 0; r + 1 < b.rows; ++r) {
      truth.corridors.push_back({block, first_row + r, first_row + r + 1,
                                 g.line((r + 0.5) * b.row_spacing_m), b.row_spacing_m});
    }
    // Exactly round(density · positions) trees, chosen by a partial Fisher–Yates shuffle.
    const std::size_t positions = static_cast<std::size_t>(b.rows) * b.trees_per_row;
    std::vector<std::size_t> order(positions);
    for (std::size_t i = 0; i < positions; ++i) order[i] = i;
    const auto keep = static_cast<std::size_t>(std::llround(spec.density * positions));
    for (std::size_t i = 0; i < keep; ++i) {
      std::swap(order[i], order[i + rng.index(positions - i)]);
    }
    std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep));
    for (std::size_t k = 0; k < keep; ++k) {
      const int r = static_cast<int>(order[k] / b.trees_per_row);
      const int t = static_cast<int>(order[k] % b.trees_per_row);
      const double s = t * b.tree_spacing_m;
      TreeSite site;
      site.center = g.at(s, r * b.row_spacing_m);
      site.center.x() += rng.normal(spec.trunk_position_noise_m);
      site.center.y() += rng.normal(spec.trunk_position_noise_m);
      site.across = g.across(s);
      site.radius = rng.uniform(spec.trunk_radius_min_m, spec.trunk_radius_max_m);
      site.block = block;
      site.row = r;
      sites.push_back(site);
      truth.trees.push_back({site.center, site.radius, block, r});
    }
  }

  CloudBuilder cloud(rng, spec.surface_keep_fraction);
  const double cos_side = std::cos(spec.trunk_side_half_angle_rad);

  // --- trees: trunk, canopy, low branches, suckers --------------------------------------------
  for (const TreeSite& t : sites) {
    const double z0 = ground(t.center.x(), t.center.y());
    const double canopy_mid = 0.5 * (spec.canopy_base_m + spec.canopy_top_m);
    // Trunk: a cylinder surface from the ground into the canopy, on a jittered (angle, z) grid.
    const int around = std::max(6, static_cast<int>(std::ceil(2.0 * kPi * t.radius / h)));
    const int up = std::max(2, static_cast<int>(std::ceil(canopy_mid / h)));
    for (int k = 0; k < up; ++k) {
      for (int j = 0; j < around; ++j) {
        const double a = 2.0 * kPi * (j + rng.uniform()) / around;
        const double z = canopy_mid * (k + rng.uniform()) / up;
        const Eigen::Vector2d nrm(std::cos(a), std::sin(a));
        if (spec.trunk_sides_only && std::abs(nrm.dot(t.across)) < cos_side) continue;
        const double r = t.radius + rng.normal(spec.trunk_surface_noise_m);
        cloud.surface(t.center.x() + r * nrm.x(), t.center.y() + r * nrm.y(), z0 + z);
      }
    }
    // Canopy: an ellipsoid shell with some depth (foliage), bottom at canopy_base.
    const double ca = rng.uniform(spec.canopy_radius_min_m, spec.canopy_radius_max_m);
    const double cc = 0.5 * (spec.canopy_top_m - spec.canopy_base_m);
    const double cshift_y = rng.normal(0.08);
    const double cshift_x = rng.normal(0.08);
    const Eigen::Vector2d cshift(cshift_x, cshift_y);
    const double p = 1.6;  // Knud Thomsen's approximation of the ellipsoid's area
    const double area = 4.0 * kPi *
                        std::pow((2.0 * std::pow(ca * ca, p) + 2.0 * std::pow(ca * cc, p)) / 3.0,
                                 1.0 / p);
    const std::size_t n_canopy = rng.count(area / (h * h));
    for (std::size_t i = 0; i < n_canopy; ++i) {
      const double zz = rng.uniform(-1.0, 1.0);  // uniform on the sphere (Archimedes)
      const double az = rng.uniform(0.0, 2.0 * kPi);
      const double rr = std::sqrt(std::max(0.0, 1.0 - zz * zz));
      const double depth = 1.0 - 0.25 * rng.uniform();
      cloud.surface(t.center.x() + cshift.x() + depth * ca * rr * std::cos(az),
                    t.center.y() + cshift.y() + depth * ca * rr * std::sin(az),
                    z0 + canopy_mid + depth * cc * zz);
    }
    // A low branch: leaves the trunk 0.5-0.9 m up and rises outwards through the band's top.
    if (rng.chance(spec.low_branch_probability)) {
      const double az = rng.uniform(0.0, 2.0 * kPi);
      const double elev = rng.uniform(0.35, 0.8);
      const double len = rng.uniform(0.5, 1.0);
      const double zb = rng.uniform(0.5, std::min(0.9, spec.canopy_base_m));
      const Eigen::Vector2d d(std::cos(az), std::sin(az));
      const int n = std::max(2, static_cast<int>(std::ceil(len / h)));
      for (int i = 0; i <= n; ++i) {
        const double l = len * i / n;
        const double x = t.center.x() + d.x() * (t.radius + l * std::cos(elev));
        const double y = t.center.y() + d.y() * (t.radius + l * std::cos(elev));
        const double nz = rng.normal(0.01), ny = rng.normal(0.01), nx = rng.normal(0.01);
        cloud.surface(x + nx, y + ny, z0 + zb + l * std::sin(elev) + nz);
      }
    }
    // A sucker: a thin shoot from the ground beside the trunk.
    if (rng.chance(spec.sucker_probability)) {
      const double az = rng.uniform(0.0, 2.0 * kPi);
      const double dist = t.radius + rng.uniform(0.15, 0.35);
      const double top = rng.uniform(0.4, 0.9);
      const double x = t.center.x() + dist * std::cos(az);
      const double y = t.center.y() + dist * std::sin(az);
      const int n = std::max(2, static_cast<int>(std::ceil(top / h)));
      for (int i = 0; i <= n; ++i) {
        const double nz = rng.normal(0.005), ny = rng.normal(0.01), nx = rng.normal(0.01);
        cloud.surface(x + nx, y + ny, ground(x, y) + top * i / n + nz);
      }
    }
  }

  // --- ground: a jittered grid over the blocks grown by the headland --------------------------
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  const double margin = spec.headland_m;
  for (const BlockGeometry& g : geoms) {
    const int steps = 64;
    for (int i = 0; i <= steps; ++i) {
      for (const double v : {-margin, g.width() + margin}) {
        const double s = -margin + (g.length() + 2 * margin) * i / steps;
        const Eigen::Vector2d p = g.at(s, v);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    for (const double s : {-margin, g.length() + margin}) {
      for (int i = 0; i <= steps; ++i) {
        const Eigen::Vector2d p = g.at(s, -margin + (g.width() + 2 * margin) * i / steps);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  }
  auto on_ground = [&](const Eigen::Vector2d& p) {
    for (const BlockGeometry& g : geoms) {
      if (g.inside(p, margin)) return true;
    }
    return false;
  };
  const auto nx = static_cast<long>(std::ceil((hi.x() - lo.x()) / h));
  const auto ny = static_cast<long>(std::ceil((hi.y() - lo.y()) / h));
  double ground_area = 0.0;
  double zmin = 1e300, zmax = -1e300;
  for (long iy = 0; iy < ny; ++iy) {
    for (long ix = 0; ix < nx; ++ix) {
      const double uy = rng.uniform(), ux = rng.uniform();
      const Eigen::Vector2d p(lo.x() + (ix + ux) * h, lo.y() + (iy + uy) * h);
      if (!on_ground(p)) continue;
      ground_area += h * h;
      const double z = ground(p.x(), p.y());
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
      cloud.surface(p.x(), p.y(), z + rng.normal(spec.ground_noise_m));
    }
  }

  // --- grass tufts: small blobs of points anywhere on the ground ------------------------------
  const std::size_t tufts = rng.count(ground_area / 100.0 * spec.grass_tufts_per_100m2);
  for (std::size_t i = 0; i < tufts; ++i) {
    Eigen::Vector2d c;
    do {
      const double cx = rng.uniform(lo.x(), hi.x());
      c = {cx, rng.uniform(lo.y(), hi.y())};
    } while (!on_ground(c));
    const double rad = rng.uniform(0.1, 0.3);
    const double tall = rng.uniform(0.1, 0.5);
    const std::size_t n = rng.count(2.5 * kPi * rad * rad / (h * h) + 4.0);
    for (std::size_t k = 0; k < n; ++k) {
      const double a = rng.uniform(0.0, 2.0 * kPi);
      const double d = rad * std::sqrt(rng.uniform());
      const double x = c.x() + d * std::cos(a), y = c.y() + d * std::sin(a);
      // Blades are taller at the tuft's middle.
      const double zt = tall * (1.0 - 0.6 * d / rad) * rng.uniform();
      cloud.surface(x, y, ground(x, y) + zt);
    }
  }

  // --- outliers: uniform in the cloud's bounding box ------------------------------------------
  const std::size_t outliers = rng.count(spec.outlier_fraction * static_cast<double>(cloud.size()));
  if (zmin > zmax) zmin = zmax = 0.0;
  for (std::size_t i = 0; i < outliers; ++i) {
    const double z = rng.uniform(zmin - 1.0, zmax + spec.canopy_top_m + 2.0);
    const double y = rng.uniform(lo.y(), hi.y()), x = rng.uniform(lo.x(), hi.x());
    cloud.add(x, y, z);
  }

  out.cloud = cloud.take();
  return out;
}

OrchardSpec orchard_preset(const std::string& name) {
  OrchardSpec s;
  auto realistic = [](OrchardSpec& o) {
    o.ground_slope = 0.03;
    o.slope_heading_rad = 0.4;
    o.undulation_m = 0.15;
    o.grass_tufts_per_100m2 = 3.0;
    o.low_branch_probability = 0.3;
    o.sucker_probability = 0.2;
    o.outlier_fraction = 0.002;
  };
  if (name == "default") {
    realistic(s);
  } else if (name == "sparse") {
    realistic(s);
    s.density = 0.7;
  } else if (name == "rotated") {
    realistic(s);
    OrchardBlockSpec b;
    b.rows = 10;
    b.trees_per_row = 40;
    b.row_spacing_m = 3.5;
    b.tree_spacing_m = 1.8;
    b.heading_rad = 35.0 * kPi / 180.0;
    b.origin_m = {5.0, -3.0};
    s.blocks = {b};
    s.trunk_position_noise_m = 0.05;
  } else if (name == "curved") {
    realistic(s);
    OrchardBlockSpec b;
    b.rows = 6;
    b.curve_radius_m = 150.0;
    s.blocks = {b};
  } else if (name == "two_blocks") {
    realistic(s);
    OrchardBlockSpec a;
    a.rows = 6;
    a.trees_per_row = 30;
    OrchardBlockSpec b = a;
    b.heading_rad = 60.0 * kPi / 180.0;
    b.origin_m = {95.0, 0.0};
    s.blocks = {a, b};
  } else if (name == "lio_sam") {
    realistic(s);
    s.trunk_sides_only = true;
    s.surface_keep_fraction = 0.5;
    s.point_spacing_m = 0.06;
  } else if (name == "flat") {
    // the plain OrchardSpec defaults
  } else if (name == "small") {
    realistic(s);
    s.blocks[0].rows = 4;
    s.blocks[0].trees_per_row = 10;
    s.headland_m = 3.0;
  } else if (name == "large") {
    realistic(s);
    s.point_spacing_m = 0.0285;
  } else {
    std::string known;
    for (const auto& n : orchard_preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("orchard preset '" + name + "' is unknown (known: " + known + ")");
  }
  return s;
}

std::vector<std::string> orchard_preset_names() {
  return {"default", "sparse", "rotated", "curved", "two_blocks",
          "lio_sam", "flat",   "small",   "large"};
}

std::string truth_to_json(const OrchardTruth& truth) {
  using nlohmann::json;
  auto line = [](const Polyline2D& l) {
    json a = json::array();
    for (const auto& p : l) a.push_back({p.x(), p.y()});
    return a;
  };
  json j;
  j["frame"] = "map";
  j["units"] = "m";
  json trees = json::array();
  for (const auto& t : truth.trees) {
    trees.push_back({{"x", t.center_m.x()},
                     {"y", t.center_m.y()},
                     {"radius", t.radius_m},
                     {"block", t.block},
                     {"row", t.row}});
  }
  j["trunks"] = trees;
  json rows = json::array();
  for (const auto& r : truth.rows) rows.push_back({{"block", r.block}, {"line", line(r.line)}});
  j["rows"] = rows;
  json corridors = json::array();
  for (const auto& c : truth.corridors) {
    corridors.push_back({{"block", c.block},
                         {"row_a", c.row_a},
                         {"row_b", c.row_b},
                         {"spacing", c.spacing_m},
                         {"centerline", line(c.centerline)}});
  }
  j["corridors"] = corridors;
  return j.dump(1);
}

}  // namespace agronav
