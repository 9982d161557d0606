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

#include "agronav/eval/synthetic.hpp"
#include "agronav/core/geometry.hpp"

namespace agronav {
namespace {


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
  check(s.max_missing_run >= 0, "max_missing_run must be >= 0");
  check(s.ground_points_per_m2 >= 0.0 && s.ground_points_per_m2 <= 1e4,
        "ground_points_per_m2 must be in [0, 1e4]");
  check(s.ground_hole_fraction >= 0.0 && s.ground_hole_fraction < 1.0,
        "ground_hole_fraction must be in [0, 1)");
  check(s.trunk_points_per_m >= 0.0 && s.trunk_points_per_m <= 1e5,
        "trunk_points_per_m must be in [0, 1e5]");
  check(s.canopy_offset_m >= 0.0 && std::isfinite(s.canopy_offset_m),
        "canopy_offset_m must be >= 0");
  check(s.canopy_base_spread_m >= 0.0 && s.canopy_base_spread_m < s.canopy_base_m &&
            s.canopy_base_m + s.canopy_base_spread_m < s.canopy_top_m,
        "canopy_base_spread_m must be >= 0 and keep the base within (0, canopy_top_m)");
  check(s.row_clutter_per_m2 >= 0.0 && s.row_clutter_per_m2 <= 1e4,
        "row_clutter_per_m2 must be in [0, 1e4]");
  check(s.tree_clutter_points >= 0.0 && s.tree_clutter_points <= 1e5,
        "tree_clutter_points must be in [0, 1e5]");
  check(s.row_clutter_half_width_m > 0.0 && std::isfinite(s.row_clutter_half_width_m),
        "row_clutter_half_width_m must be > 0");
  check(s.drift_m >= 0.0 && std::isfinite(s.drift_m), "drift_m must be >= 0");
  check(s.drift_wavelength_m > 0.0 && std::isfinite(s.drift_wavelength_m),
        "drift_wavelength_m must be > 0");
  check(s.far_structures_m >= 0.0 && s.far_structures_m <= 1e4,
        "far_structures_m must be in [0, 1e4]");
  check(s.voxel_leaf_m == 0.0 || (s.voxel_leaf_m >= 0.01 && std::isfinite(s.voxel_leaf_m)),
        "voxel_leaf_m must be 0 (off) or >= 0.01");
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
  double s = 0.0;          ///< along-row parameter [m]
  Eigen::Vector2d seen = Eigen::Vector2d::Zero();  ///< where the map puts it (centre + drift)
};

/// splitmix64: per-cell decisions (ground holes) that leave the main sequence alone.
double hash_uniform(std::uint64_t seed, std::int64_t ix, std::int64_t iy) {
  std::uint64_t z = seed ^ (static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL) ^
                    (static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL);
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

/// Indices of the kept positions (sorted) of one block whose missing trees come in runs of 1 to
/// max_run consecutive positions of a row, never merging into a longer run. Exactly `keep`
/// positions stay; when the runs cannot reach the count, the rest go one by one.
std::vector<std::size_t> keep_in_runs(Random& rng, int rows, int per_row, std::size_t keep,
                                      int max_run) {
  const std::size_t positions = static_cast<std::size_t>(rows) * per_row;
  std::vector<char> gone(positions, 0);
  std::size_t to_remove = positions - std::min(keep, positions);
  auto run_from = [&](std::size_t row0, int t, int step) {
    int n = 0;
    for (int k = t; k >= 0 && k < per_row && gone[row0 + k]; k += step) ++n;
    return n;
  };
  for (std::size_t attempt = 0; to_remove > 0 && attempt < 50 * positions; ++attempt) {
    const std::size_t p = rng.index(positions);
    const int want = 1 + static_cast<int>(rng.index(static_cast<std::uint64_t>(max_run)));
    if (gone[p]) continue;
    const std::size_t row0 = p - p % per_row;
    const int t = static_cast<int>(p % per_row);
    const int left = run_from(row0, t - 1, -1);
    for (int k = 0; k < want && to_remove > 0 && t + k < per_row; ++k) {
      if (gone[row0 + t + k]) break;
      if (left + k + 1 + run_from(row0, t + k + 1, 1) > max_run) break;
      gone[row0 + t + k] = 1;
      --to_remove;
    }
  }
  for (std::size_t p = 0; to_remove > 0 && p < positions; ++p) {
    if (!gone[p]) {
      gone[p] = 1;
      --to_remove;
    }
  }
  std::vector<std::size_t> kept;
  for (std::size_t p = 0; p < positions; ++p) {
    if (!gone[p]) kept.push_back(p);
  }
  return kept;
}

/// SLAM drift: every tree of a row shifts by a smooth function of its position along the row
/// (mostly along the row, a third of it across); the truth keeps the surveyed centres.
void apply_drift(Random& rng, const OrchardSpec& spec, int rows, std::vector<TreeSite>& sites,
                 std::size_t first_site) {
  std::vector<double> phase(2 * static_cast<std::size_t>(rows));
  for (double& p : phase) p = rng.uniform(0.0, 2.0 * kPi);
  const double k = 2.0 * kPi / spec.drift_wavelength_m;
  for (std::size_t i = first_site; i < sites.size(); ++i) {
    TreeSite& t = sites[i];
    const Eigen::Vector2d along(t.across.y(), -t.across.x());
    const double a = spec.drift_m * std::sin(k * t.s + phase[2 * t.row]);
    const double c = spec.drift_m / 3.0 * std::sin(0.7 * k * t.s + phase[2 * t.row + 1]);
    t.seen = t.center + a * along + c * t.across;
  }
}

/// A trunk as a SLAM map keeps it: random points on the cylinder (each tree its own rate),
/// spread by trunk_surface_noise_m, from the ground to `top` above it.
void add_blob_trunk(CloudBuilder& cloud, Random& rng, const OrchardSpec& spec, const TreeSite& t,
                    double z0, double top) {
  const double rate = spec.trunk_points_per_m * rng.uniform(0.25, 1.75);
  const std::size_t n = rng.count(rate * top);
  const double cos_side = std::cos(spec.trunk_side_half_angle_rad);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = rng.uniform(0.0, 2.0 * kPi);
    const double z = rng.uniform(0.0, top);
    const double r = t.radius + rng.normal(spec.trunk_surface_noise_m);
    const double dz = rng.normal(0.3 * spec.trunk_surface_noise_m);
    const Eigen::Vector2d nrm(std::cos(a), std::sin(a));
    if (spec.trunk_sides_only && std::abs(nrm.dot(t.across)) < cos_side) continue;
    cloud.surface(t.center.x() + r * nrm.x(), t.center.y() + r * nrm.y(), z0 + z + dz);
  }
}

/// Weeds and shoots at one side of a tree's foot: random points 0.2-1.0 m up, 0.2-0.5 m from
/// the trunk's centre, in a 120° sector around a random direction.
void add_tree_clutter(CloudBuilder& cloud, Random& rng, const OrchardSpec& spec, const TreeSite& t,
                      const Terrain& ground) {
  const double side = rng.uniform(0.0, 2.0 * kPi);
  const std::size_t n = rng.count(spec.tree_clutter_points);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = side + rng.uniform(-kPi / 3.0, kPi / 3.0);
    const double d = rng.uniform(0.2, 0.5);
    const double up = rng.uniform(0.2, 1.0);
    const double x = t.center.x() + d * std::cos(a), y = t.center.y() + d * std::sin(a);
    cloud.add(x, y, ground(x, y) + up);
  }
}

/// Weeds, suckers and twigs under the trees: random points 0.2-1.0 m above the ground in a strip
/// along every row line, gaps included.
void add_row_clutter(CloudBuilder& cloud, Random& rng, const OrchardSpec& spec,
                     const std::vector<BlockGeometry>& geoms, const Terrain& ground) {
  const double w = spec.row_clutter_half_width_m;
  for (std::size_t bi = 0; bi < geoms.size(); ++bi) {
    const BlockGeometry& g = geoms[bi];
    for (int r = 0; r < spec.blocks[bi].rows; ++r) {
      const double v0 = r * spec.blocks[bi].row_spacing_m;
      const std::size_t n = rng.count(spec.row_clutter_per_m2 * (g.length() + 2 * w) * 2 * w);
      for (std::size_t i = 0; i < n; ++i) {
        const double s = rng.uniform(-w, g.length() + w);
        const double v = rng.uniform(v0 - w, v0 + w);
        const double up = rng.uniform(0.2, 1.0);
        const Eigen::Vector2d p = g.at(s, v);
        cloud.add(p.x(), p.y(), ground(p.x(), p.y()) + up);
      }
    }
  }
}

/// `points` random points (a mean count) uniform in the axis-aligned box [a, b]; a box flat along
/// one axis is a wall, flat along two a wire.
void add_box(CloudBuilder& cloud, Random& rng, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             double points) {
  const std::size_t n = rng.count(points);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = rng.uniform(a.x(), b.x());
    const double y = rng.uniform(a.y(), b.y());
    const double z = rng.uniform(a.z(), b.z());
    cloud.add(x, y, z);
  }
}

/// What a SLAM map holds beyond the block: a building, a fence, a block of bushes (hedges too
/// wide for trunks) and stray returns, up to `far` beyond the headland box [lo, hi].
void add_far_structures(CloudBuilder& cloud, Random& rng, const Terrain& ground,
                        const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double far) {
  const Eigen::Vector2d flo = lo - Eigen::Vector2d(far, far), fhi = hi + Eigen::Vector2d(far, far);
  // A building 15 × 10 m, 5 m tall, beyond the far end of the rows: four walls, 20 points/m².
  const Eigen::Vector2d b0(hi.x() + 0.5 * far, 0.5 * (lo.y() + hi.y()) - 5.0);
  const double zb = ground(b0.x(), b0.y());
  const Eigen::Vector2d b1 = b0 + Eigen::Vector2d(15.0, 10.0);
  add_box(cloud, rng, {b0.x(), b0.y(), zb}, {b1.x(), b0.y(), zb + 5.0}, 20.0 * 15.0 * 5.0);
  add_box(cloud, rng, {b0.x(), b1.y(), zb}, {b1.x(), b1.y(), zb + 5.0}, 20.0 * 15.0 * 5.0);
  add_box(cloud, rng, {b0.x(), b0.y(), zb}, {b0.x(), b1.y(), zb + 5.0}, 20.0 * 10.0 * 5.0);
  add_box(cloud, rng, {b1.x(), b0.y(), zb}, {b1.x(), b1.y(), zb + 5.0}, 20.0 * 10.0 * 5.0);
  // A fence along the far side: wire netting 1.5 m high on a post every 3 m.
  const double yf = hi.y() + 0.5 * far;
  for (double x = lo.x() - 0.5 * far; x <= hi.x() + 0.5 * far; x += 3.0) {
    const double z = ground(x, yf);
    add_box(cloud, rng, {x - 0.05, yf - 0.05, z}, {x + 0.05, yf + 0.05, z + 1.5}, 12.0);
    add_box(cloud, rng, {x, yf, z}, {x + 3.0, yf, z + 1.5}, 8.0 * 3.0 * 1.5);
  }
  // A block of bushes before the first trees: three hedges 1.2 m wide, 0.2-1.8 m tall.
  for (int r = 0; r < 3; ++r) {
    const double x0 = lo.x() - 0.8 * far, x1 = lo.x() - 0.3 * far;
    const double y = lo.y() + r * 3.0;
    const double z = ground(x0, y);
    add_box(cloud, rng, {x0, y - 0.6, z + 0.2}, {x1, y + 0.6, z + 1.8}, 30.0 * (x1 - x0));
  }
  // Stray returns anywhere in the far box (birds, dust, multipath), ground to 8 m up.
  const std::size_t strays = 3000;
  for (std::size_t i = 0; i < strays; ++i) {
    const double x = rng.uniform(flo.x(), fhi.x());
    const double y = rng.uniform(flo.y(), fhi.y());
    const double up = rng.uniform(-0.5, 8.0);
    cloud.add(x, y, ground(x, y) + up);
  }
}

/// One centroid per occupied voxel of `leaf` (in voxel order), as SLAM systems save maps.
PointCloud voxel_downsample(const PointCloud& in, double leaf) {
  struct Key {
    std::int64_t x, y, z;
    Eigen::Index i;
    bool operator<(const Key& o) const {
      return x != o.x ? x < o.x : y != o.y ? y < o.y : z != o.z ? z < o.z : i < o.i;
    }
  };
  std::vector<Key> keys(static_cast<std::size_t>(in.rows()));
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    keys[static_cast<std::size_t>(i)] = {static_cast<std::int64_t>(std::floor(in(i, 0) / leaf)),
                                         static_cast<std::int64_t>(std::floor(in(i, 1) / leaf)),
                                         static_cast<std::int64_t>(std::floor(in(i, 2) / leaf)), i};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<float> pts;
  for (std::size_t b = 0; b < keys.size();) {
    std::size_t e = b;
    double sum[3] = {0.0, 0.0, 0.0};
    while (e < keys.size() && keys[e].x == keys[b].x && keys[e].y == keys[b].y &&
           keys[e].z == keys[b].z) {
      for (int c = 0; c < 3; ++c) sum[c] += in(keys[e].i, c);
      ++e;
    }
    for (const double v : sum) pts.push_back(static_cast<float>(v / static_cast<double>(e - b)));
    b = e;
  }
  PointCloud out(static_cast<Eigen::Index>(pts.size() / 3), 3);
  std::copy(pts.begin(), pts.end(), out.data());
  return out;
}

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
    if (spec.max_missing_run > 0) {
      order = keep_in_runs(rng, b.rows, b.trees_per_row, keep, spec.max_missing_run);
    } else {
      for (std::size_t i = 0; i < keep; ++i) {
        std::swap(order[i], order[i + rng.index(positions - i)]);
      }
      std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep));
    }
    const std::size_t first_site = sites.size();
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
      site.s = s;
      site.seen = site.center;
      sites.push_back(site);
      truth.trees.push_back({site.center, site.radius, block, r});
    }
    if (spec.drift_m > 0.0) apply_drift(rng, spec, b.rows, sites, first_site);
  }

  CloudBuilder cloud(rng, spec.surface_keep_fraction);
  const double cos_side = std::cos(spec.trunk_side_half_angle_rad);

  // --- trees: trunk, canopy, low branches, suckers --------------------------------------------
  for (const TreeSite& site : sites) {
    // The map's view of the tree (drifted); the truth keeps site.center.
    TreeSite t = site;
    t.center = site.seen;
    const double z0 = ground(t.center.x(), t.center.y());
    double canopy_base = spec.canopy_base_m;
    if (spec.canopy_base_spread_m > 0.0) {
      canopy_base += rng.uniform(-spec.canopy_base_spread_m, spec.canopy_base_spread_m);
    }
    const double canopy_mid = 0.5 * (canopy_base + spec.canopy_top_m);
    // Trunk: a cylinder surface from the ground into the canopy, on a jittered (angle, z) grid,
    // or a sparse blob of random surface points.
    if (spec.trunk_points_per_m > 0.0) add_blob_trunk(cloud, rng, spec, t, z0, canopy_mid);
    const int around = std::max(6, static_cast<int>(std::ceil(2.0 * kPi * t.radius / h)));
    const int up = spec.trunk_points_per_m > 0.0
                       ? 0
                       : std::max(2, static_cast<int>(std::ceil(canopy_mid / h)));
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
    const double cc = 0.5 * (spec.canopy_top_m - canopy_base);
    // One draw per statement (argument order is unspecified); y is drawn first, as the clouds
    // of earlier releases built with gcc had it.
    const double cshift_y = rng.normal(spec.canopy_offset_m);
    const double cshift_x = rng.normal(spec.canopy_offset_m);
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
      const double zb = rng.uniform(0.5, std::min(0.9, canopy_base));
      const Eigen::Vector2d d(std::cos(az), std::sin(az));
      const int n = std::max(2, static_cast<int>(std::ceil(len / h)));
      for (int i = 0; i <= n; ++i) {
        const double l = len * i / n;
        const double x = t.center.x() + d.x() * (t.radius + l * std::cos(elev));
        const double y = t.center.y() + d.y() * (t.radius + l * std::cos(elev));
        const double nz = rng.normal(0.01);
        const double ny = rng.normal(0.01);
        const double nx = rng.normal(0.01);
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
        const double nz = rng.normal(0.005);
        const double ny = rng.normal(0.01);
        const double nx = rng.normal(0.01);
        cloud.surface(x + nx, y + ny, ground(x, y) + top * i / n + nz);
      }
    }
    if (spec.tree_clutter_points > 0.0) add_tree_clutter(cloud, rng, spec, t, ground);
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
  if (spec.ground_points_per_m2 > 0.0) {
    // Random ground points over the bounding box, kept on the ground outside the hole cells.
    const double box_area = (hi.x() - lo.x()) * (hi.y() - lo.y());
    const std::size_t n = rng.count(spec.ground_points_per_m2 * box_area);
    std::size_t on = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = rng.uniform(lo.x(), hi.x());
      const double y = rng.uniform(lo.y(), hi.y());
      const double dz = rng.normal(spec.ground_noise_m);
      const Eigen::Vector2d p(x, y);
      if (!on_ground(p)) continue;
      ++on;
      const auto cx = static_cast<std::int64_t>(std::floor(x));
      const auto cy = static_cast<std::int64_t>(std::floor(y));
      if (hash_uniform(spec.seed, cx, cy) < spec.ground_hole_fraction) continue;
      const double z = ground(x, y);
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
      cloud.surface(x, y, z + dz);
    }
    ground_area = n > 0 ? box_area * static_cast<double>(on) / static_cast<double>(n) : 0.0;
  }
  for (long iy = 0; iy < (spec.ground_points_per_m2 > 0.0 ? 0 : ny); ++iy) {
    for (long ix = 0; ix < nx; ++ix) {
      const double jy = rng.uniform();
      const double jx = rng.uniform();
      const Eigen::Vector2d p(lo.x() + (ix + jx) * h, lo.y() + (iy + jy) * h);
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
    const double y = rng.uniform(lo.y(), hi.y());
    const double x = rng.uniform(lo.x(), hi.x());
    cloud.add(x, y, z);
  }

  if (spec.row_clutter_per_m2 > 0.0) add_row_clutter(cloud, rng, spec, geoms, ground);
  if (spec.far_structures_m > 0.0) {
    add_far_structures(cloud, rng, ground, lo, hi, spec.far_structures_m);
  }
  out.cloud = spec.voxel_leaf_m > 0.0 ? voxel_downsample(cloud.take(), spec.voxel_leaf_m)
                                      : cloud.take();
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
  // A LIO-SAM map of an apple block as saved (cloud_stats.hpp lists the real map's figures).
  auto slam = [&realistic](OrchardSpec& o) {
    realistic(o);
    OrchardBlockSpec b;
    b.rows = 4;
    b.trees_per_row = 45;
    b.row_spacing_m = 3.75;
    b.tree_spacing_m = 1.4;
    o.blocks = {b};
    o.point_spacing_m = 0.17;
    o.max_missing_run = 4;
    o.ground_points_per_m2 = 20.0;
    o.ground_hole_fraction = 0.45;
    o.ground_noise_m = 0.02;
    o.trunk_points_per_m = 40.0;
    o.trunk_surface_noise_m = 0.04;
    o.trunk_radius_min_m = 0.05;
    o.trunk_radius_max_m = 0.1;
    o.canopy_base_spread_m = 0.3;
    o.canopy_radius_min_m = 0.6;
    o.canopy_radius_max_m = 1.0;
    o.sucker_probability = 0.8;
    o.low_branch_probability = 0.4;
    o.row_clutter_per_m2 = 20.0;
    o.tree_clutter_points = 6.0;
    o.drift_m = 0.04;
    o.canopy_offset_m = 0.2;
    o.far_structures_m = 50.0;
    o.voxel_leaf_m = 0.1;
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
  } else if (name == "slam" || name == "slam_sparse" || name == "slam_half") {
    slam(s);
    s.density = name == "slam" ? 1.0 : name == "slam_sparse" ? 0.7 : 0.5;
  } else {
    std::string known;
    for (const auto& n : orchard_preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("orchard preset '" + name + "' is unknown (known: " + known + ")");
  }
  return s;
}

std::vector<std::string> orchard_preset_names() {
  return {"default", "sparse", "rotated", "curved", "two_blocks", "lio_sam",
          "flat",    "small",  "large",   "slam",   "slam_sparse", "slam_half"};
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

std::vector<Eigen::Vector2d> truth_trunks_from_json(const std::string& text,
                                                    const std::string& what) {
  using nlohmann::json;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(what + ": is not valid JSON");
  if (!j.is_object() || !j.contains("trunks") || !j["trunks"].is_array()) {
    throw std::invalid_argument(what + ": has no \"trunks\" array");
  }
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < j["trunks"].size(); ++i) {
    const json& t = j["trunks"][i];
    if (!t.is_object() || !t.contains("x") || !t.contains("y") || !t["x"].is_number() ||
        !t["y"].is_number()) {
      throw std::invalid_argument(what + ": trunks[" + std::to_string(i) +
                                  "] needs numeric x and y");
    }
    out.emplace_back(t["x"].get<double>(), t["y"].get<double>());
  }
  return out;
}

}  // namespace agronav
