// SPDX-License-Identifier: Apache-2.0
// Occupancy from the obstacle band of a cloud, and the linear cost map by OpenCV's exact
// Euclidean distance transform.
#include "agronav/mapping/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace agronav {
namespace {

// Cells above this count make a grid too large for memory (the cost map and the distance
// transform need about 6 bytes per cell).
constexpr double kMaxCells = 4.0e8;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void check_config(const GridConfig& c) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("grid config: " + what); };
  if (!(std::isfinite(c.resolution_m) && c.resolution_m > 0.0)) {
    bad("resolution_m must be a positive number of metres, got " + num(c.resolution_m));
  }
  if (!(std::isfinite(c.obstacle_min_m) && std::isfinite(c.obstacle_max_m) &&
        c.obstacle_min_m < c.obstacle_max_m)) {
    bad("obstacle_min_m (" + num(c.obstacle_min_m) + ") must be below obstacle_max_m (" +
        num(c.obstacle_max_m) + ")");
  }
  if (!(std::isfinite(c.max_ground_depth_m) && c.max_ground_depth_m >= 0.0)) {
    bad("max_ground_depth_m must be >= 0, got " + num(c.max_ground_depth_m));
  }
  if (!(std::isfinite(c.margin_m) && c.margin_m >= 0.0)) {
    bad("margin_m must be >= 0, got " + num(c.margin_m));
  }
  if (!(std::isfinite(c.d_max_m) && c.d_max_m > 0.0)) {
    bad("d_max_m must be positive, got " + num(c.d_max_m));
  }
  if (c.min_blob_points < 1) {
    bad("min_blob_points must be >= 1, got " + std::to_string(c.min_blob_points));
  }
  if (c.min_obstacle_points < 1 || c.min_obstacle_points > 255) {
    bad("min_obstacle_points must be in [1, 255], got " + std::to_string(c.min_obstacle_points));
  }
  if (!(std::isfinite(c.seen_dilation_m) && c.seen_dilation_m >= 0.0)) {
    bad("seen_dilation_m must be >= 0, got " + num(c.seen_dilation_m));
  }
  if (!(std::isfinite(c.seen_spacing_factor) && c.seen_spacing_factor >= 0.0)) {
    bad("seen_spacing_factor must be >= 0, got " + num(c.seen_spacing_factor));
  }
  if (!(std::isfinite(c.max_seen_radius_m) && c.max_seen_radius_m >= 0.0)) {
    bad("max_seen_radius_m must be >= 0, got " + num(c.max_seen_radius_m));
  }
  if (!(std::isfinite(c.seen_closing_m) && c.seen_closing_m >= 0.0)) {
    bad("seen_closing_m must be >= 0, got " + num(c.seen_closing_m));
  }
  if (!(std::isfinite(c.max_hole_m2) && c.max_hole_m2 >= 0.0)) {
    bad("max_hole_m2 must be >= 0, got " + num(c.max_hole_m2));
  }
  if (!(std::isfinite(c.crop_margin_m) && c.crop_margin_m >= 0.0)) {
    bad("crop_margin_m must be >= 0, got " + num(c.crop_margin_m));
  }
  if (!(std::isfinite(c.trunk_radius_m) && c.trunk_radius_m > 0.0)) {
    bad("trunk_radius_m must be positive, got " + num(c.trunk_radius_m));
  }
  if (!(std::isfinite(c.line_half_width_m) && c.line_half_width_m > 0.0)) {
    bad("line_half_width_m must be positive, got " + num(c.line_half_width_m));
  }
}

// A grid over [lo, hi] grown by the margin, its origin on a multiple of the resolution.
GridGeometry make_geometry(double lo_x, double lo_y, double hi_x, double hi_y,
                           const GridConfig& c) {
  const double res = c.resolution_m;
  GridGeometry g;
  g.resolution_m = res;
  g.origin_x_m = std::floor((lo_x - c.margin_m) / res) * res;
  g.origin_y_m = std::floor((lo_y - c.margin_m) / res) * res;
  const double w = std::floor((hi_x + c.margin_m - g.origin_x_m) / res) + 1.0;
  const double h = std::floor((hi_y + c.margin_m - g.origin_y_m) / res) + 1.0;
  if (!(w * h <= kMaxCells)) {
    throw std::invalid_argument("grid config: an extent of " + num(hi_x - lo_x) + " x " +
                                num(hi_y - lo_y) + " m at resolution_m " + num(res) + " needs " +
                                num(w * h) + " cells (limit " + num(kMaxCells) +
                                "); use a coarser resolution");
  }
  g.width = static_cast<int>(w);
  g.height = static_cast<int>(h);
  return g;
}

// A cv::Mat header over a grid's bytes (row 0 = lowest y; transforms here are symmetric).
template <typename T>
cv::Mat as_mat(std::vector<T>& data, const GridGeometry& g) {
  return cv::Mat(g.height, g.width, CV_8UC1, static_cast<void*>(data.data()));
}

// XY extent of the finite points of a cloud; throws when there is none.
Extent2D finite_extent(const Eigen::Ref<const PointCloud>& cloud) {
  float lo_x = std::numeric_limits<float>::max(), lo_y = lo_x;
  float hi_x = std::numeric_limits<float>::lowest(), hi_y = hi_x;
  const Eigen::Index n = cloud.rows();
  const Eigen::Index stride = cloud.outerStride();  // 3 for a PointCloud; more for a view
  const float* p = cloud.data();
  Eigen::Index finite = 0;
  for (Eigen::Index i = 0; i < n; ++i, p += stride) {
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
    ++finite;
    lo_x = std::min(lo_x, p[0]);
    hi_x = std::max(hi_x, p[0]);
    lo_y = std::min(lo_y, p[1]);
    hi_y = std::max(hi_y, p[1]);
  }
  if (finite == 0) throw std::invalid_argument("occupancy: the cloud has no finite point");
  return {Eigen::Vector2d(lo_x, lo_y), Eigen::Vector2d(hi_x, hi_y)};
}

// What the one pass over the points gathers.
struct Accumulated {
  std::vector<std::uint8_t> band;  // band points per cell, saturating at 255
  std::vector<std::uint8_t> seen;  // 255 where ground or band points fall
  std::size_t outside = 0;         // finite points off the grid
  double ground_spacing_m = 0.0;   // 1 / sqrt(median ground density of the 1 m cells with ground)
};

constexpr double kDensityCell = 1.0;  // cell of the ground-density estimate [m]

Accumulated accumulate(const Eigen::Ref<const PointCloud>& cloud, const GroundModel& ground,
                       const GridGeometry& g, const GridConfig& config) {
  Accumulated acc;
  const std::size_t cells = g.size();
  acc.band.assign(cells, 0);
  acc.seen.assign(cells, 0);
  const double inv_res = 1.0 / g.resolution_m;
  const int dw = std::max(1, static_cast<int>(std::ceil(g.width * g.resolution_m / kDensityCell)));
  const int dh = std::max(1, static_cast<int>(std::ceil(g.height * g.resolution_m / kDensityCell)));
  std::vector<std::uint32_t> ground_count(static_cast<std::size_t>(dw) * dh, 0);
  const double zmin = config.obstacle_min_m, zmax = config.obstacle_max_m;
  const double zdeep = -config.max_ground_depth_m;
  const Eigen::Index n = cloud.rows();
  const Eigen::Index stride = cloud.outerStride();
  const float* p = cloud.data();
  for (Eigen::Index i = 0; i < n; ++i, p += stride) {
    const float x = p[0], y = p[1], z = p[2];
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) continue;
    const double fx = (x - g.origin_x_m) * inv_res, fy = (y - g.origin_y_m) * inv_res;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height)) {
      ++acc.outside;
      continue;
    }
    const int col = static_cast<int>(fx), row = static_cast<int>(fy);
    const double h = z - ground.height_at(x, y);
    const std::size_t k = g.index(col, row);
    if (h < zmin) {
      if (h >= zdeep) {
        acc.seen[k] = 255;
        const int dc = std::min(dw - 1, static_cast<int>(col * g.resolution_m / kDensityCell));
        const int dr = std::min(dh - 1, static_cast<int>(row * g.resolution_m / kDensityCell));
        ++ground_count[static_cast<std::size_t>(dr) * dw + dc];
      }
    } else if (h <= zmax) {
      acc.seen[k] = 255;
      if (acc.band[k] < 255) ++acc.band[k];
    }
    // Points above the band (canopy) say nothing about the cell's floor.
  }
  std::vector<std::uint32_t> held;
  for (const auto c : ground_count) {
    if (c > 0) held.push_back(c);
  }
  if (!held.empty()) {
    const auto mid = held.begin() + static_cast<std::ptrdiff_t>(held.size() / 2);
    std::nth_element(held.begin(), mid, held.end());
    acc.ground_spacing_m = kDensityCell / std::sqrt(static_cast<double>(*mid));
  }
  return acc;
}

// Grows the seen mask by a radius [m]: a small elliptic kernel for the few-cell radii of dense
// clouds, the exact distance transform for the wide ones of sparse clouds.
void grow_seen(std::vector<std::uint8_t>* seen, const GridGeometry& g, double radius_m) {
  const double rc = radius_m / g.resolution_m;
  const int k = static_cast<int>(std::lround(rc));
  if (k < 1) return;
  cv::Mat m = as_mat(*seen, g);
  if (k <= 3) {
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * k + 1, 2 * k + 1));
    cv::dilate(m, m, kernel);
    return;
  }
  cv::Mat unseen;
  cv::compare(m, 0, unseen, cv::CMP_EQ);  // 255 where unseen: distances to the nearest seen cell
  cv::Mat dist;
  cv::distanceTransform(unseen, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const auto limit = static_cast<float>(rc);
  for (int r = 0; r < g.height; ++r) {
    const float* d = dist.ptr<float>(r);
    std::uint8_t* o = m.ptr<std::uint8_t>(r);
    for (int c = 0; c < g.width; ++c) {
      if (d[c] <= limit) o[c] = 255;
    }
  }
}

// Closes a 0/255 mask by `limit` cells: dilation, then erosion, each by the exact distance
// transform. An unset cell stays unset only where a disc of that radius fits into the unset land
// around it. The mask's border counts as unset land beyond it, so the erosion does not stop there.
void close_mask(cv::Mat* m, float limit) {
  cv::Mat mask, dist;
  cv::compare(*m, 0, mask, cv::CMP_EQ);  // 255 where unset: distance to the nearest set cell
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat grown;
  cv::compare(dist, limit, grown, cv::CMP_LE);  // 255 in the dilated mask
  cv::copyMakeBorder(grown, mask, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (int r = 0; r < m->rows; ++r) {
    const float* d = dist.ptr<float>(r + 1) + 1;
    std::uint8_t* o = m->ptr<std::uint8_t>(r);
    for (int c = 0; c < m->cols; ++c) {
      if (d[c] > limit) o[c] = 255;
    }
  }
}

// Closes the seen mask by a radius [m], so that the gaps between seen cells (a sparse map's 1 m
// cells without ground, at the survey's edge too) are filled, while the unsurveyed land outside
// does not grow in. The closing runs on blocks of about a fifth of the radius (a block is seen
// where any of its cells is): a metre-scale closing needs no finer cells, and a 0.05 m grid's
// blocks hold 16 cells. A block the closing fills is seen in all its cells.
void close_seen(std::vector<std::uint8_t>* seen, const GridGeometry& g, double radius_m) {
  const int f = std::max(1, static_cast<int>(radius_m / (5.0 * g.resolution_m)));
  const auto limit = static_cast<float>(radius_m / (f * g.resolution_m));
  if (!(limit >= 1.0F)) return;
  const int cw = (g.width + f - 1) / f, ch = (g.height + f - 1) / f;
  cv::Mat coarse(ch, cw, CV_8U, cv::Scalar(0));
  const cv::Mat fine = as_mat(*seen, g);
  for (int r = 0; r < g.height; ++r) {
    const std::uint8_t* in = fine.ptr<std::uint8_t>(r);
    std::uint8_t* out = coarse.ptr<std::uint8_t>(r / f);
    for (int c = 0; c < g.width; ++c) {
      if (in[c]) out[c / f] = 255;
    }
  }
  const cv::Mat before = coarse.clone();
  close_mask(&coarse, limit);
  // A block partly seen keeps its unseen cells unless the closed mask holds all its neighbours
  // too: beside a filled gap they are seen, at the survey's edge they stay unknown.
  cv::Mat inner;
  cv::erode(coarse, inner, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  for (int r = 0; r < g.height; ++r) {
    const std::uint8_t* was = before.ptr<std::uint8_t>(r / f);
    const std::uint8_t* now = coarse.ptr<std::uint8_t>(r / f);
    const std::uint8_t* in = inner.ptr<std::uint8_t>(r / f);
    std::uint8_t* o = (*seen).data() + static_cast<std::size_t>(r) * g.width;
    for (int c = 0; c < g.width; ++c) {
      const int b = c / f;
      if ((now[b] && !was[b]) || in[b]) o[c] = 255;
    }
  }
}

// Marks seen the unseen 4-connected patches of at most max_m2 that do not touch the grid's
// border (so seen or occupied cells enclose them). Returns how many were filled.
std::size_t fill_enclosed_holes(std::vector<std::uint8_t>* seen,
                                const std::vector<std::uint8_t>& occ, const GridGeometry& g,
                                double max_m2) {
  const double max_cells = max_m2 / (g.resolution_m * g.resolution_m);
  if (!(max_cells >= 1.0)) return 0;
  const std::size_t cells = g.size();
  std::vector<std::uint8_t> unknown(cells, 0);
  for (std::size_t i = 0; i < cells; ++i) unknown[i] = ((*seen)[i] || occ[i]) ? 0 : 255;
  cv::Mat labels, box, centroids;
  const int n = cv::connectedComponentsWithStats(as_mat(unknown, g), labels, box, centroids, 4,
                                                 CV_32S, cv::CCL_DEFAULT);
  std::vector<char> fill(static_cast<std::size_t>(n), 0);
  std::size_t filled = 0;
  for (int l = 1; l < n; ++l) {
    const int x = box.at<int>(l, cv::CC_STAT_LEFT), y = box.at<int>(l, cv::CC_STAT_TOP);
    const int w = box.at<int>(l, cv::CC_STAT_WIDTH), h = box.at<int>(l, cv::CC_STAT_HEIGHT);
    const bool border = x == 0 || y == 0 || x + w == g.width || y + h == g.height;
    if (border || box.at<int>(l, cv::CC_STAT_AREA) > max_cells) continue;
    fill[static_cast<std::size_t>(l)] = 1;
    ++filled;
  }
  if (filled == 0) return 0;
  const int* lab = labels.ptr<int>(0);
  for (std::size_t i = 0; i < cells; ++i) {
    if (fill[static_cast<std::size_t>(lab[i])]) (*seen)[i] = 255;
  }
  return filled;
}

// Clears occupied blobs of too few band points: stray returns, not obstacles. Their cells were
// seen.
void clear_small_blobs(OccupancyGrid* grid, std::vector<std::uint8_t>& occ,
                       const std::vector<std::uint8_t>& band, int min_blob_points) {
  const GridGeometry& g = grid->geometry;
  const std::size_t cells = g.size();
  cv::Mat labels;
  const int n_labels = cv::connectedComponents(as_mat(occ, g), labels, 8, CV_32S, cv::CCL_DEFAULT);
  std::vector<std::size_t> points(static_cast<std::size_t>(n_labels), 0);
  const int* lab = labels.ptr<int>(0);
  for (std::size_t i = 0; i < cells; ++i) {
    if (lab[i] > 0) points[static_cast<std::size_t>(lab[i])] += band[i];
  }
  const auto min_blob = static_cast<std::size_t>(min_blob_points);
  for (std::size_t i = 0; i < cells; ++i) {
    if (lab[i] > 0 && points[static_cast<std::size_t>(lab[i])] < min_blob) {
      grid->data[i] = occupancy::kFree;
    }
  }
}

}  // namespace

std::uint8_t linear_cost(double d_m, double d_max_m) {
  if (!(d_m > 0.0)) return cost::kLethal;
  if (d_m >= d_max_m) return cost::kFree;
  const long v = std::lround(static_cast<double>(cost::kLethal) * (1.0 - d_m / d_max_m));
  return static_cast<std::uint8_t>(std::clamp<long>(v, 0, cost::kMaxNonObstacle));
}

OccupancyGrid build_occupancy(const Eigen::Ref<const PointCloud>& cloud, const GroundModel& ground,
                              const GridConfig& config, const Extent2D* extent,
                              OccupancyBuildStats* stats) {
  check_config(config);
  if (cloud.rows() == 0) throw std::invalid_argument("occupancy: the cloud is empty");
  OccupancyBuildStats st;
  st.cloud_extent = finite_extent(cloud);
  Extent2D box = st.cloud_extent;
  if (extent) {
    if (!(extent->lo.allFinite() && extent->hi.allFinite() &&
          (extent->lo.array() <= extent->hi.array()).all())) {
      throw std::invalid_argument("occupancy: the extent to cover is empty or not finite");
    }
    box.lo = extent->lo;
    box.hi = extent->hi;
  }
  const GridGeometry g = make_geometry(box.lo.x(), box.lo.y(), box.hi.x(), box.hi.y(), config);
  Accumulated acc = accumulate(cloud, ground, g, config);
  st.cropped_points = acc.outside;
  st.ground_spacing_m = acc.ground_spacing_m;
  st.seen_radius_m = std::min(config.max_seen_radius_m,
                              std::max(config.seen_dilation_m,
                                       config.seen_spacing_factor * acc.ground_spacing_m));
  grow_seen(&acc.seen, g, st.seen_radius_m);
  close_seen(&acc.seen, g, config.seen_closing_m);

  const std::size_t cells = g.size();
  const auto min_pts = static_cast<std::uint8_t>(config.min_obstacle_points);
  std::vector<std::uint8_t> occ(cells, 0);
  for (std::size_t i = 0; i < cells; ++i) occ[i] = acc.band[i] >= min_pts ? 255 : 0;
  st.holes_filled = fill_enclosed_holes(&acc.seen, occ, g, config.max_hole_m2);

  OccupancyGrid grid(g, occupancy::kUnknown);
  for (std::size_t i = 0; i < cells; ++i) {
    if (occ[i]) {
      grid.data[i] = occupancy::kOccupied;
    } else if (acc.seen[i]) {
      grid.data[i] = occupancy::kFree;
    }
  }
  if (config.min_blob_points > 1) clear_small_blobs(&grid, occ, acc.band, config.min_blob_points);
  if (stats) *stats = st;
  return grid;
}

double unknown_fraction_inside(const OccupancyGrid& grid,
                               const std::vector<Eigen::Vector2d>& points) {
  const GridGeometry& g = grid.geometry;
  if (points.size() < 3 || g.size() == 0 || grid.data.size() != g.size()) return 0.0;
  std::vector<cv::Point2f> px;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    px.emplace_back(static_cast<float>((p.x() - g.origin_x_m) / g.resolution_m),
                    static_cast<float>((p.y() - g.origin_y_m) / g.resolution_m));
  }
  if (px.size() < 3) return 0.0;
  std::vector<cv::Point2f> hull_f;
  cv::convexHull(px, hull_f);
  std::vector<cv::Point> hull;
  for (const auto& q : hull_f) hull.emplace_back(cvRound(q.x), cvRound(q.y));
  cv::Mat mask = cv::Mat::zeros(g.height, g.width, CV_8UC1);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  std::size_t inside = 0, unknown = 0;
  for (int r = 0; r < g.height; ++r) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    const std::int8_t* d = grid.data.data() + static_cast<std::size_t>(r) * g.width;
    for (int c = 0; c < g.width; ++c) {
      if (!m[c]) continue;
      ++inside;
      unknown += d[c] < 0;
    }
  }
  return inside ? static_cast<double>(unknown) / static_cast<double>(inside) : 0.0;
}

CostMap build_costmap(const OccupancyGrid& occupancy, double d_max_m) {
  if (!(std::isfinite(d_max_m) && d_max_m > 0.0)) {
    throw std::invalid_argument("cost map: d_max_m must be positive, got " + num(d_max_m));
  }
  const GridGeometry& g = occupancy.geometry;
  if (g.size() == 0 || occupancy.data.size() != g.size()) {
    throw std::invalid_argument("cost map: the occupancy grid is empty or its data (" +
                                std::to_string(occupancy.data.size()) +
                                " cells) does not match its size " + std::to_string(g.width) + "x" +
                                std::to_string(g.height));
  }
  if (!(g.resolution_m > 0.0)) {
    throw std::invalid_argument("cost map: the occupancy grid's resolution must be positive");
  }
  const std::size_t cells = g.size();
  CostMap out(g, cost::kFree);

  // distanceTransform measures the distance to the nearest zero pixel: occupied cells are 0.
  std::vector<std::uint8_t> src(cells, 255);
  bool any_occupied = false;
  for (std::size_t i = 0; i < cells; ++i) {
    if (occupancy.data[i] >= kOccupiedMin) {
      src[i] = 0;
      any_occupied = true;
    }
  }
  if (any_occupied) {
    cv::Mat dist;
    cv::distanceTransform(as_mat(src, g), dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    const double res = g.resolution_m;
    for (int r = 0; r < g.height; ++r) {
      const float* d = dist.ptr<float>(r);
      std::uint8_t* o = out.data.data() + static_cast<std::size_t>(r) * g.width;
      for (int c = 0; c < g.width; ++c) o[c] = linear_cost(d[c] * res, d_max_m);
    }
  }
  for (std::size_t i = 0; i < cells; ++i) {
    if (occupancy.data[i] < 0) out.data[i] = cost::kUnknown;
  }
  return out;
}

void mark_trunks(OccupancyGrid* grid, const std::vector<Trunk>& trunks, double default_radius_m) {
  const GridGeometry& g = grid->geometry;
  const double res = g.resolution_m;
  for (const Trunk& t : trunks) {
    if (!t.center_m.allFinite()) continue;
    const double rad = t.radius_m > 0.0 ? t.radius_m : default_radius_m;
    const auto centre = g.world_to_cell(t.center_m.x(), t.center_m.y());
    if (centre) grid->at(centre->x(), centre->y()) = occupancy::kOccupied;
    auto cell_of = [&](double v, double origin) {
      return static_cast<int>(std::floor((v - origin) / res));
    };
    const int c0 = std::max(0, cell_of(t.center_m.x() - rad, g.origin_x_m));
    const int c1 = std::min(g.width - 1, cell_of(t.center_m.x() + rad, g.origin_x_m));
    const int r0 = std::max(0, cell_of(t.center_m.y() - rad, g.origin_y_m));
    const int r1 = std::min(g.height - 1, cell_of(t.center_m.y() + rad, g.origin_y_m));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if ((g.cell_center(c, r) - t.center_m).squaredNorm() <= rad * rad) {
          grid->at(c, r) = occupancy::kOccupied;
        }
      }
    }
  }
}

OccupancyGrid rasterize_occupancy(const std::vector<Trunk>& trunks,
                                  const std::vector<Polyline2D>& lines,
                                  const Eigen::Vector2d& extent_min,
                                  const Eigen::Vector2d& extent_max, const GridConfig& config) {
  check_config(config);
  if (!(extent_min.allFinite() && extent_max.allFinite() &&
        (extent_min.array() <= extent_max.array()).all())) {
    throw std::invalid_argument("occupancy: the extent to rasterise is empty or not finite");
  }
  const GridGeometry g =
      make_geometry(extent_min.x(), extent_min.y(), extent_max.x(), extent_max.y(), config);
  OccupancyGrid grid(g, occupancy::kFree);
  const double res = g.resolution_m;

  // Tree lines: 1-pixel polylines, then every cell within the half width of them.
  if (!lines.empty()) {
    std::vector<std::uint8_t> mask(g.size(), 255);
    cv::Mat m = as_mat(mask, g);
    constexpr int kShift = 4;  // sub-pixel bits of cv::line
    auto to_px = [&](const Eigen::Vector2d& q) {
      const double fx = ((q.x() - g.origin_x_m) / res - 0.5) * (1 << kShift);
      const double fy = ((q.y() - g.origin_y_m) / res - 0.5) * (1 << kShift);
      return cv::Point(static_cast<int>(std::lround(fx)), static_cast<int>(std::lround(fy)));
    };
    for (const Polyline2D& line : lines) {
      for (std::size_t i = 0; i < line.size(); ++i) {
        const std::size_t j = line.size() == 1 ? i : i + 1;
        if (j >= line.size()) break;
        cv::line(m, to_px(line[i]), to_px(line[j]), cv::Scalar(0), 1, cv::LINE_8, kShift);
      }
    }
    cv::Mat dist;
    cv::distanceTransform(m, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    const double limit = config.line_half_width_m / res;
    for (int r = 0; r < g.height; ++r) {
      const float* d = dist.ptr<float>(r);
      for (int c = 0; c < g.width; ++c) {
        if (d[c] <= limit) grid.at(c, r) = occupancy::kOccupied;
      }
    }
  }

  mark_trunks(&grid, trunks, config.trunk_radius_m);
  return grid;
}

}  // namespace agronav
