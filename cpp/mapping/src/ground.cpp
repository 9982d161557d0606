// SPDX-License-Identifier: Apache-2.0
// The local ground: a grid of low percentiles with outlier rejection, hole filling and smoothing.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/mapping/ground.hpp"

namespace agronav {

double GroundModel::height_at(double x_m, double y_m) const {
  if (width <= 0 || height <= 0 || z_m.size() != static_cast<std::size_t>(width) * height) {
    throw std::logic_error("GroundModel::height_at: the model is empty");
  }
  const double fx = std::clamp((x_m - origin_x_m) / cell_m - 0.5, 0.0, width - 1.0);
  const double fy = std::clamp((y_m - origin_y_m) / cell_m - 0.5, 0.0, height - 1.0);
  const int ix = std::min(static_cast<int>(fx), std::max(0, width - 2));
  const int iy = std::min(static_cast<int>(fy), std::max(0, height - 2));
  const int ix1 = std::min(ix + 1, width - 1), iy1 = std::min(iy + 1, height - 1);
  const double tx = fx - ix, ty = fy - iy;
  const auto z = [&](int cx, int cy) { return static_cast<double>(z_m[cy * width + cx]); };
  return (1 - ty) * ((1 - tx) * z(ix, iy) + tx * z(ix1, iy)) +
         ty * ((1 - tx) * z(ix, iy1) + tx * z(ix1, iy1));
}

namespace {

constexpr std::uint32_t kNoCell = std::numeric_limits<std::uint32_t>::max();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

void validate(const GroundConfig& config) {
  if (!(config.cell_m > 0.0) || !std::isfinite(config.cell_m)) {
    throw std::invalid_argument("GroundConfig.cell_m must be positive");
  }
  if (!(config.max_slope >= 0.0)) {
    throw std::invalid_argument("GroundConfig.max_slope must be >= 0");
  }
  if (!(config.percentile >= 0.0 && config.percentile <= 1.0)) {
    throw std::invalid_argument("GroundConfig.percentile must be in [0, 1]");
  }
  if (config.min_points < 1) throw std::invalid_argument("GroundConfig.min_points must be >= 1");
  if (config.window_points < 0) {
    throw std::invalid_argument("GroundConfig.window_points must be >= 0");
  }
  if (!(std::isfinite(config.window_m) && config.window_m >= 0.0)) {
    throw std::invalid_argument("GroundConfig.window_m must be >= 0");
  }
  if (!(config.outlier_margin_m >= 0.0)) {
    throw std::invalid_argument("GroundConfig.outlier_margin_m must be >= 0");
  }
  if (!(config.refine_band_m >= 0.0)) {
    throw std::invalid_argument("GroundConfig.refine_band_m must be >= 0");
  }
  if (config.smoothing_passes < 0) {
    throw std::invalid_argument("GroundConfig.smoothing_passes must be >= 0");
  }
}

/// The x and y range the grid covers [m].
struct Bounds {
  float xmin = std::numeric_limits<float>::max(), ymin = xmin;
  float xmax = std::numeric_limits<float>::lowest(), ymax = xmax;
};

/// Narrows `b` to robust quantiles of the points' x and y, widened by five cells.
void bound_by_quantiles(const Eigen::Ref<const PointCloud>& cloud, std::size_t finite,
                        double cell_m, Bounds* b) {
  std::vector<float> xs, ys;
  const std::size_t step = std::max<std::size_t>(1, finite / 1000000);
  for (Eigen::Index i = 0; i < cloud.rows(); i += static_cast<Eigen::Index>(step)) {
    if (!cloud.row(i).allFinite()) continue;
    xs.push_back(cloud(i, 0));
    ys.push_back(cloud(i, 1));
  }
  auto quantile = [](std::vector<float>& v, double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * (v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[static_cast<std::size_t>(k)];
  };
  const auto margin = static_cast<float>(5.0 * cell_m);
  b->xmin = std::max(b->xmin, quantile(xs, 0.0005) - margin);
  b->xmax = std::min(b->xmax, quantile(xs, 0.9995) + margin);
  b->ymin = std::max(b->ymin, quantile(ys, 0.0005) - margin);
  b->ymax = std::min(b->ymax, quantile(ys, 0.9995) + margin);
}

Bounds grid_bounds(const Eigen::Ref<const PointCloud>& cloud, const GroundConfig& config) {
  // Bounds of the finite points.
  Bounds b;
  std::size_t finite = 0;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    const float x = cloud(i, 0), y = cloud(i, 1), z = cloud(i, 2);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    ++finite;
    b.xmin = std::min(b.xmin, x);
    b.xmax = std::max(b.xmax, x);
    b.ymin = std::min(b.ymin, y);
    b.ymax = std::max(b.ymax, y);
  }
  if (finite == 0) throw std::invalid_argument("cloud: has no finite points");

  // A few stray returns far away must not blow up the grid: when it would be large, bound it by
  // robust quantiles (0.05 % .. 99.95 % of a sample) and leave the points beyond out of it.
  if ((double(b.xmax) - b.xmin) * (double(b.ymax) - b.ymin) / (config.cell_m * config.cell_m) >
      4.0e6) {
    bound_by_quantiles(cloud, finite, config.cell_m, &b);
  }
  return b;
}

/// A model of cell_m cells over `b`, its heights not yet set.
GroundModel empty_model(const Bounds& b, double cell_m) {
  GroundModel g;
  g.cell_m = cell_m;
  g.origin_x_m = b.xmin;
  g.origin_y_m = b.ymin;
  const double wx = std::floor((b.xmax - b.xmin) / cell_m) + 1.0;
  const double wy = std::floor((b.ymax - b.ymin) / cell_m) + 1.0;
  if (wx * wy > 2.0e8) {
    throw std::invalid_argument("cloud: spans " + std::to_string(wx * cell_m) + " x " +
                                std::to_string(wy * cell_m) +
                                " m, too large for GroundConfig.cell_m = " +
                                std::to_string(cell_m));
  }
  g.width = static_cast<int>(wx);
  g.height = static_cast<int>(wy);
  return g;
}

/// The cell of each point, kNoCell for the points outside the grid.
std::vector<std::uint32_t> cells_of_points(const Eigen::Ref<const PointCloud>& cloud,
                                           const Bounds& b, const GroundModel& g) {
  const Eigen::Index n = cloud.rows();
  const double inv = 1.0 / g.cell_m;
  std::vector<std::uint32_t> cell_of(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const float x = cloud(i, 0), y = cloud(i, 1), z = cloud(i, 2);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || x < b.xmin ||
        x > b.xmax || y < b.ymin || y > b.ymax) {
      cell_of[i] = kNoCell;  // not finite, or a stray return beyond the grid
      continue;
    }
    const int cx = std::min(g.width - 1, static_cast<int>((x - b.xmin) * inv));
    const int cy = std::min(g.height - 1, static_cast<int>((y - b.ymin) * inv));
    cell_of[i] = static_cast<std::uint32_t>(cy * g.width + cx);
  }
  return cell_of;
}

/// The lowest height of [lo, hi) (a cell's heights up to its quantile, in any order; `n` in the
/// whole cell) that window_points of them, and 0.5 % of the cell's, lie within window_m above:
/// the cell's lowest dense layer. A stray return below the ground stands alone and is passed
/// over. +inf where there is none, or with window_points 0.
float lowest_layer(std::vector<float>::iterator lo, std::vector<float>::iterator hi,
                   std::uint32_t n, const GroundConfig& config) {
  constexpr double kLowOutlierShare = 0.005;
  const auto m = static_cast<std::ptrdiff_t>(
      std::max(static_cast<double>(config.window_points), std::ceil(kLowOutlierShare * n)));
  if (config.window_points <= 0 || hi - lo < m) return std::numeric_limits<float>::infinity();
  std::sort(lo, hi);
  for (auto it = lo; it + (m - 1) < hi; ++it) {
    if (*(it + (m - 1)) - *it <= config.window_m) return *it;
  }
  return std::numeric_limits<float>::infinity();
}

/// The low percentile of the heights per cell with at least min_points points, never above the
/// cell's lowest dense layer; NaN elsewhere.
std::vector<float> low_percentiles(const Eigen::Ref<const PointCloud>& cloud,
                                   const std::vector<std::uint32_t>& cell_of, std::size_t cells,
                                   const GroundConfig& config) {
  // Counting sort of the heights by cell.
  std::vector<std::uint32_t> start(cells + 1, 0);
  for (const std::uint32_t c : cell_of) {
    if (c != kNoCell) ++start[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<float> zs(start[cells]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
      if (cell_of[i] != kNoCell) zs[fill[cell_of[i]]++] = cloud(i, 2);
    }
  }

  // The low percentile per supported cell.
  std::vector<float> z(cells, kNan);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint32_t b = start[c], e = start[c + 1];
    if (e - b < static_cast<std::uint32_t>(config.min_points)) continue;
    const auto k = static_cast<std::uint32_t>(config.percentile * (e - b - 1) + 0.5);
    std::nth_element(zs.begin() + b, zs.begin() + b + k, zs.begin() + e);
    z[c] = std::min(zs[b + k], lowest_layer(zs.begin() + b, zs.begin() + b + k + 1, e - b, config));
  }
  return z;
}

/// `z` without the cells that disagree with the median of their 5 × 5 neighbourhood, or stand
/// alone (NaN there).
std::vector<float> reject_outliers(const std::vector<float>& z, int W, int H,
                                   const GroundConfig& config) {
  std::vector<float> kept(z);
  std::vector<float> nb;
  nb.reserve(25);
  for (int cy = 0; cy < H; ++cy) {
    for (int cx = 0; cx < W; ++cx) {
      const float zc = z[cy * W + cx];
      if (std::isnan(zc)) continue;
      nb.clear();
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= W || y >= H) continue;
          const float v = z[y * W + x];
          if (!std::isnan(v)) nb.push_back(v);
        }
      }
      if (nb.size() < 3) {
        kept[cy * W + cx] = kNan;
        continue;
      }
      const auto mid = nb.begin() + static_cast<std::ptrdiff_t>(nb.size() / 2);
      std::nth_element(nb.begin(), mid, nb.end());
      const double tol = config.outlier_margin_m + config.max_slope * 2.0 * config.cell_m;
      if (std::abs(zc - *mid) > tol) kept[cy * W + cx] = kNan;
    }
  }
  return kept;
}

/// The one height of a cloud too sparse for any cell to qualify: the lowest cell estimate, or
/// without any, the low percentile of all its heights.
float fallback_height(const Eigen::Ref<const PointCloud>& cloud, const std::vector<float>& z,
                      double percentile) {
  float lowest = std::numeric_limits<float>::max();
  for (const float v : z) {
    if (!std::isnan(v)) lowest = std::min(lowest, v);
  }
  if (lowest == std::numeric_limits<float>::max()) {
    std::vector<float> all;
    for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
      if (cloud.row(i).allFinite()) all.push_back(cloud(i, 2));
    }
    const auto k = static_cast<std::size_t>(percentile * (all.size() - 1) + 0.5);
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
    lowest = all[k];
  }
  return lowest;
}

/// Fills the NaN cells of `z` outwards from the others, wave by wave: each cell of a wave takes
/// the mean of its neighbours filled before it. Needs at least one cell that is not NaN.
void fill_holes(int W, int H, std::vector<float>* z_io) {
  std::vector<float>& kept = *z_io;
  std::vector<std::uint32_t> frontier, next;
  for (std::size_t c = 0; c < kept.size(); ++c) {
    if (!std::isnan(kept[c])) frontier.push_back(static_cast<std::uint32_t>(c));
  }
  std::vector<std::uint8_t> done(kept.size(), 0);
  for (const auto c : frontier) done[c] = 1;
  while (!frontier.empty()) {
    next.clear();
    for (const auto c : frontier) {
      const int cx = static_cast<int>(c % W), cy = static_cast<int>(c / W);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= W || y >= H) continue;
          const auto k = static_cast<std::uint32_t>(y * W + x);
          if (done[k]) continue;
          done[k] = 2;  // queued for this wave
          next.push_back(k);
        }
      }
    }
    for (const auto k : next) {
      const int cx = static_cast<int>(k % W), cy = static_cast<int>(k / W);
      double sum = 0.0;
      int cnt = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= W || y >= H) continue;
          const auto j = static_cast<std::size_t>(y * W + x);
          if (done[j] == 1) {
            sum += kept[j];
            ++cnt;
          }
        }
      }
      kept[k] = static_cast<float>(sum / cnt);
    }
    for (const auto k : next) done[k] = 1;
    frontier.swap(next);
  }
}

/// `passes` 3 × 3 mean filters over the grid.
void smooth(int W, int H, int passes, std::vector<float>* z_io) {
  std::vector<float>& kept = *z_io;
  std::vector<float> tmp(kept.size());
  for (int pass = 0; pass < passes; ++pass) {
    for (int cy = 0; cy < H; ++cy) {
      for (int cx = 0; cx < W; ++cx) {
        double sum = 0.0;
        int cnt = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = cx + dx, y = cy + dy;
            if (x < 0 || y < 0 || x >= W || y >= H) continue;
            sum += kept[y * W + x];
            ++cnt;
          }
        }
        tmp[cy * W + cx] = static_cast<float>(sum / cnt);
      }
    }
    kept.swap(tmp);
  }
}

/// Refinement: the low percentile sits below the mean ground (noise, slope within a cell); each
/// cell moves by the mean residual of the points near the first estimate.
void refine(const Eigen::Ref<const PointCloud>& cloud, const std::vector<std::uint32_t>& cell_of,
            const GroundConfig& config, GroundModel* g) {
  const std::size_t cells = g->z_m.size();
  std::vector<double> sum(cells, 0.0);
  std::vector<std::uint32_t> cnt(cells, 0);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    if (cell_of[i] == kNoCell) continue;
    const double r = cloud(i, 2) - g->height_at(cloud(i, 0), cloud(i, 1));
    if (std::abs(r) > config.refine_band_m) continue;
    sum[cell_of[i]] += r;
    ++cnt[cell_of[i]];
  }
  for (std::size_t c = 0; c < cells; ++c) {
    if (cnt[c] >= static_cast<std::uint32_t>(config.min_points)) {
      g->z_m[c] += static_cast<float>(sum[c] / cnt[c]);
    }
  }
}

}  // namespace

GroundModel estimate_ground(const Eigen::Ref<const PointCloud>& cloud, const GroundConfig& config) {
  validate(config);
  if (cloud.rows() == 0) {
    throw std::invalid_argument("cloud: is empty (no points to estimate the ground from)");
  }
  const Bounds bounds = grid_bounds(cloud, config);
  GroundModel g = empty_model(bounds, config.cell_m);
  const std::size_t cells = static_cast<std::size_t>(g.width) * g.height;
  const std::vector<std::uint32_t> cell_of = cells_of_points(cloud, bounds, g);
  const std::vector<float> z = low_percentiles(cloud, cell_of, cells, config);
  std::vector<float> kept = reject_outliers(z, g.width, g.height, config);
  if (std::all_of(kept.begin(), kept.end(), [](float v) { return std::isnan(v); })) {
    // Too sparse for any cell to qualify: fall back to one plane at the cloud's low percentile.
    g.z_m.assign(cells, fallback_height(cloud, z, config.percentile));
    return g;
  }
  fill_holes(g.width, g.height, &kept);
  smooth(g.width, g.height, config.smoothing_passes, &kept);
  g.z_m = std::move(kept);
  if (config.refine_band_m > 0.0) refine(cloud, cell_of, config, &g);
  return g;
}

GroundModel estimate_ground(const PointCloud& cloud, const GroundConfig& config) {
  return estimate_ground(Eigen::Ref<const PointCloud>(cloud), config);
}

}  // namespace agronav
