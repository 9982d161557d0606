// SPDX-License-Identifier: Apache-2.0
#include "agronav/eval/metrics.hpp"
#include "agronav/core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace agronav {
namespace {


void require_finite(const Polyline2D& line, const char* name) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (!line[i].allFinite()) {
      throw std::invalid_argument(std::string(name) + ": point " + std::to_string(i) +
                                  " is not finite");
    }
  }
}

void require_path(const Polyline2D& path) {
  if (path.empty()) throw std::invalid_argument("path: empty (need at least one point)");
  require_finite(path, "path");
}

double nearest_trunk(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& trunks,
                     std::size_t* which = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < trunks.size(); ++i) {
    const double d = (trunks[i] - p).norm();
    if (d < best) {
      best = d;
      if (which) *which = i;
    }
  }
  return best;
}

}  // namespace

Summary summarize(const std::vector<double>& values) {
  Summary s;
  if (values.empty()) return s;
  s.count = static_cast<int>(values.size());
  double sum = 0.0;
  s.min = values.front();
  s.max = values.front();
  for (double v : values) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / s.count;
  double var = 0.0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / s.count);
  return s;
}

Polyline2D path_points(const std::vector<Pose2D>& poses) {
  Polyline2D out;
  out.reserve(poses.size());
  for (const Pose2D& p : poses) out.emplace_back(p.x, p.y);
  return out;
}

std::vector<Eigen::Vector2d> reference_points(const Polyline2D& centerline, int count) {
  if (centerline.empty()) throw std::invalid_argument("centerline: empty");
  if (count < 1) {
    throw std::invalid_argument("points_per_corridor: must be at least 1, got " +
                                std::to_string(count));
  }
  require_finite(centerline, "centerline");
  const double total = polyline_length(centerline);
  std::vector<Eigen::Vector2d> out;
  out.reserve(count);
  std::size_t seg = 1;
  double seg_start = 0.0;  // arc length at centerline[seg - 1]
  for (int k = 0; k < count; ++k) {
    const double s = count == 1 ? 0.5 * total : total * k / (count - 1);
    if (centerline.size() == 1) {
      out.push_back(centerline.front());
      continue;
    }
    // Advance to the segment that holds arc length s.
    while (seg + 1 < centerline.size() &&
           seg_start + (centerline[seg] - centerline[seg - 1]).norm() < s) {
      seg_start += (centerline[seg] - centerline[seg - 1]).norm();
      ++seg;
    }
    const Eigen::Vector2d a = centerline[seg - 1], b = centerline[seg];
    const double len = (b - a).norm();
    const double t = len > 0.0 ? std::clamp((s - seg_start) / len, 0.0, 1.0) : 0.0;
    out.push_back(a + t * (b - a));
  }
  return out;
}

double corridor_coverage(const Polyline2D& path, const Polyline2D& centerline, double radius_m,
                         double step_m) {
  require_path(path);
  if (!(step_m > 0.0)) {
    throw std::invalid_argument("coverage_step_m: must be positive, got " + std::to_string(step_m));
  }
  const double len = polyline_length(centerline);
  const int n = std::max(2, static_cast<int>(std::ceil(len / step_m)) + 1);
  const auto samples = reference_points(centerline, n);
  int covered = 0;
  for (const auto& s : samples) {
    if (distance_to_polyline(s, path) <= radius_m) ++covered;
  }
  return static_cast<double>(covered) / n;
}

std::vector<int> traversed_corridors(const Polyline2D& path,
                                     const std::vector<OrchardTruth::Corridor>& corridors,
                                     const PathMetricsConfig& config) {
  if (config.min_coverage < 0.0 || config.min_coverage > 1.0) {
    throw std::invalid_argument("min_coverage: must lie in [0, 1], got " +
                                std::to_string(config.min_coverage));
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < corridors.size(); ++i) {
    const auto& c = corridors[i];
    const double cov =
        corridor_coverage(path, c.centerline, 0.5 * c.spacing_m, config.coverage_step_m);
    if (cov >= config.min_coverage && cov > 0.0) out.push_back(static_cast<int>(i));
  }
  return out;
}

int count_crossings(const Polyline2D& path, const std::vector<Polyline2D>& lines) {
  require_path(path);
  int crossings = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d p = path[i - 1];
    const Eigen::Vector2d r = path[i] - p;
    for (const Polyline2D& line : lines) {
      for (std::size_t j = 1; j < line.size(); ++j) {
        const Eigen::Vector2d q = line[j - 1];
        const Eigen::Vector2d s = line[j] - q;
        const double denom = cross2(r, s);
        if (std::abs(denom) < 1e-12) continue;  // parallel: no proper crossing
        const double t = cross2(q - p, s) / denom;
        const double u = cross2(q - p, r) / denom;
        // Half-open on the path segment so that a vertex on a line counts once.
        if (t >= 0.0 && t < 1.0 && u >= 0.0 && u <= 1.0) ++crossings;
      }
    }
  }
  return crossings;
}

Polyline2D row_extent(const Polyline2D& line, const std::vector<Eigen::Vector2d>& trees) {
  if (trees.empty() || line.empty()) return {};
  if (line.size() == 1) return line;
  std::vector<double> cum{0.0};
  for (std::size_t i = 1; i < line.size(); ++i)
    cum.push_back(cum.back() + (line[i] - line[i - 1]).norm());
  auto arc_of = [&](const Eigen::Vector2d& p) {
    double best = std::numeric_limits<double>::infinity(), s_best = 0.0;
    for (std::size_t i = 1; i < line.size(); ++i) {
      Eigen::Vector2d c;
      const double d = distance_to_segment(p, line[i - 1], line[i], &c);
      if (d < best) {
        best = d;
        s_best = cum[i - 1] + (c - line[i - 1]).norm();
      }
    }
    return s_best;
  };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& t : trees) {
    const double s = arc_of(t);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  auto at = [&](double s) {
    std::size_t i = 1;
    while (i + 1 < line.size() && cum[i] < s) ++i;
    const double len = cum[i] - cum[i - 1];
    const double t = len > 0.0 ? std::clamp((s - cum[i - 1]) / len, 0.0, 1.0) : 0.0;
    return Eigen::Vector2d(line[i - 1] + t * (line[i] - line[i - 1]));
  };
  Polyline2D out{at(lo)};
  for (std::size_t i = 1; i + 1 < line.size(); ++i) {
    if (cum[i] > lo && cum[i] < hi) out.push_back(line[i]);
  }
  out.push_back(at(hi));
  return out;
}

std::vector<double> clearance_profile(const Polyline2D& path,
                                      const std::vector<Eigen::Vector2d>& trunks) {
  require_path(path);
  if (trunks.empty()) throw std::invalid_argument("trunks: empty (need at least one trunk)");
  std::vector<double> out;
  out.reserve(path.size());
  for (const auto& p : path) out.push_back(nearest_trunk(p, trunks));
  return out;
}

PathMetrics evaluate_path(const Polyline2D& path, const std::vector<Polyline2D>& centerlines,
                          const std::vector<Eigen::Vector2d>& trunks,
                          const std::vector<double>& trunk_radii,
                          const std::vector<Polyline2D>& row_lines, const PathMetricsConfig& config,
                          const std::vector<int>& corridor_ids) {
  require_path(path);
  if (trunks.empty()) throw std::invalid_argument("trunks: empty (need at least one trunk)");
  if (!trunk_radii.empty() && trunk_radii.size() != trunks.size()) {
    throw std::invalid_argument("trunk_radii: " + std::to_string(trunk_radii.size()) +
                                " radii for " + std::to_string(trunks.size()) + " trunks");
  }
  if (!corridor_ids.empty() && corridor_ids.size() != centerlines.size()) {
    throw std::invalid_argument("corridor_ids: " + std::to_string(corridor_ids.size()) +
                                " ids for " + std::to_string(centerlines.size()) + " centerlines");
  }
  PathMetrics m;
  m.corridors = corridor_ids;
  for (const Polyline2D& c : centerlines) {
    for (const auto& r : reference_points(c, config.points_per_corridor)) {
      Eigen::Vector2d nearest;
      m.reference_points.push_back(r);
      m.errors_m.push_back(distance_to_polyline(r, path, &nearest));
      m.clearances_m.push_back(nearest_trunk(nearest, trunks));
    }
  }
  m.error = summarize(m.errors_m);
  m.clearance = summarize(m.clearances_m);
  m.length_m = polyline_length(path);
  m.min_trunk_distance_m = std::numeric_limits<double>::infinity();
  m.min_trunk_surface_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < trunks.size(); ++i) {
    const double d = distance_to_polyline(trunks[i], path);
    m.min_trunk_distance_m = std::min(m.min_trunk_distance_m, d);
    const double r = trunk_radii.empty() ? 0.0 : trunk_radii[i];
    m.min_trunk_surface_m = std::min(m.min_trunk_surface_m, d - r);
  }
  m.row_crossings = count_crossings(path, row_lines);
  return m;
}

PathMetrics evaluate_path(const Polyline2D& path, const OrchardTruth& truth,
                          const std::optional<std::vector<int>>& corridors,
                          const PathMetricsConfig& config) {
  require_path(path);
  const std::vector<int> ids =
      corridors ? *corridors : traversed_corridors(path, truth.corridors, config);
  std::vector<Polyline2D> centerlines;
  for (int id : ids) {
    if (id < 0 || id >= static_cast<int>(truth.corridors.size())) {
      throw std::invalid_argument("corridors: index " + std::to_string(id) + " outside [0, " +
                                  std::to_string(truth.corridors.size()) + ")");
    }
    centerlines.push_back(truth.corridors[id].centerline);
  }
  std::vector<Eigen::Vector2d> trunks;
  std::vector<double> radii;
  for (const auto& t : truth.trees) {
    trunks.push_back(t.center_m);
    radii.push_back(t.radius_m);
  }
  // Rows from their first to their last standing tree; trees name their row within the block.
  std::vector<Polyline2D> rows;
  std::vector<int> index_in_block(truth.rows.size(), 0);
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (truth.rows[j].block == truth.rows[i].block) ++index_in_block[i];
    }
  }
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    std::vector<Eigen::Vector2d> standing;
    for (const auto& t : truth.trees) {
      if (t.block == truth.rows[i].block && t.row == index_in_block[i])
        standing.push_back(t.center_m);
    }
    rows.push_back(row_extent(truth.rows[i].line, standing));
  }
  return evaluate_path(path, centerlines, trunks, radii, rows, config, ids);
}

}  // namespace agronav
