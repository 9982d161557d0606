// SPDX-License-Identifier: Apache-2.0
// RANSAC trunk-row midline baseline (a reproduction of Jiang & Ahamed, Sensors 2023).
#include "agronav/eval/ransac.hpp"
#include "agronav/core/geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "agronav/core/grid_search.hpp"
#include "agronav/core/util.hpp"

namespace agronav {
namespace {

using detail::Clock;
using detail::ms_since;


void check_config(const RansacConfig& c) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0)) {
      throw std::invalid_argument(std::string("RansacConfig.") + name + ": must be positive, got " +
                                  std::to_string(v));
    }
  };
  positive(c.window_ahead_m, "window_ahead_m");
  positive(c.window_lateral_m, "window_lateral_m");
  positive(c.inlier_threshold_m, "inlier_threshold_m");
  positive(c.max_angle_rad, "max_angle_rad");
  positive(c.step_m, "step_m");
  if (!(c.coast_m >= 0.0))
    throw std::invalid_argument("RansacConfig.coast_m: must not be negative");
  positive(c.guide_lookahead_m, "guide_lookahead_m");
  if (c.window_behind_m < 0.0) {
    throw std::invalid_argument("RansacConfig.window_behind_m: must not be negative");
  }
  if (c.iterations < 1) throw std::invalid_argument("RansacConfig.iterations: must be >= 1");
  if (c.min_inliers < 2) throw std::invalid_argument("RansacConfig.min_inliers: must be >= 2");
  if (c.max_steps < 1) throw std::invalid_argument("RansacConfig.max_steps: must be >= 1");
}

/// Least-squares line (principal axis) through points, oriented along `heading`.
RowLineFit refine(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& heading) {
  RowLineFit fit;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Eigen::Vector2d dir = eig.eigenvectors().col(1);
  if (dir.dot(heading) < 0.0) dir = -dir;
  fit.ok = true;
  fit.point = mean;
  fit.direction = dir.normalized();
  fit.inliers = static_cast<int>(pts.size());
  return fit;
}

}  // namespace

RowLineFit fit_row_line_ransac(const std::vector<Eigen::Vector2d>& points,
                               const Eigen::Vector2d& heading, const RansacConfig& config,
                               std::uint64_t seed) {
  check_config(config);
  if (!(heading.norm() > 0.0)) throw std::invalid_argument("heading: zero vector");
  const Eigen::Vector2d h = heading.normalized();
  const double cos_max = std::cos(config.max_angle_rad);
  RowLineFit best;
  const int n = static_cast<int>(points.size());
  if (n < config.min_inliers) return best;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int> best_inliers;
  double best_residual = 0.0;
  for (int it = 0; it < config.iterations; ++it) {
    const int i = pick(rng);
    int j = pick(rng);
    if (n > 1) {
      while (j == i) j = pick(rng);
    }
    const Eigen::Vector2d d = points[j] - points[i];
    if (d.norm() < 1e-6) continue;
    const Eigen::Vector2d u = d.normalized();
    if (std::abs(u.dot(h)) < cos_max) continue;  // not along the heading: not this row
    std::vector<int> inl;
    double residual = 0.0;
    for (int k = 0; k < n; ++k) {
      const double dist = std::abs(cross2(u, points[k] - points[i]));
      if (dist <= config.inlier_threshold_m) {
        inl.push_back(k);
        residual += dist;
      }
    }
    if (inl.size() > best_inliers.size() ||
        (inl.size() == best_inliers.size() && residual < best_residual)) {
      best_inliers = std::move(inl);
      best_residual = residual;
    }
  }
  if (static_cast<int>(best_inliers.size()) < config.min_inliers) return best;
  std::vector<Eigen::Vector2d> inlier_pts;
  for (int k : best_inliers) inlier_pts.push_back(points[k]);
  RowLineFit fit = refine(inlier_pts, h);
  if (std::abs(fit.direction.dot(h)) < cos_max) return best;
  return fit;
}

MidlineEstimate estimate_midline(const std::vector<Eigen::Vector2d>& trunks, const Pose2D& pose,
                                 const RansacConfig& config, std::uint64_t seed) {
  check_config(config);
  const Eigen::Vector2d p(pose.x, pose.y);
  const Eigen::Vector2d h(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
  const Eigen::Vector2d n(-h.y(), h.x());  // left normal
  std::vector<Eigen::Vector2d> left, right;
  for (const auto& t : trunks) {
    const Eigen::Vector2d d = t - p;
    const double along = d.dot(h), lateral = d.dot(n);
    if (along < -config.window_behind_m || along > config.window_ahead_m) continue;
    if (std::abs(lateral) > config.window_lateral_m) continue;
    (lateral > 0.0 ? left : right).push_back(t);
  }
  MidlineEstimate est;
  est.left = fit_row_line_ransac(left, h, config, seed);
  est.right = fit_row_line_ransac(right, h, config, seed ^ 0x9e3779b97f4a7c15ULL);
  if (!est.left.ok || !est.right.ok) return est;
  // The two lines must be roughly parallel and on their own sides of the robot.
  if (est.left.direction.dot(est.right.direction) < std::cos(config.max_angle_rad)) return est;
  Eigen::Vector2d dir = (est.left.direction + est.right.direction).normalized();
  const Eigen::Vector2d nn(-dir.y(), dir.x());
  const double off_left = (est.left.point - p).dot(nn);
  const double off_right = (est.right.point - p).dot(nn);
  if (!(off_left > 0.0 && off_right < 0.0)) return est;
  est.ok = true;
  est.direction = dir;
  est.half_width_m = 0.5 * (off_left - off_right);
  est.point = p + 0.5 * (off_left + off_right) * nn;
  return est;
}

namespace {

/// Shared state of one ransac_midline_plan query.
struct Follower {
  const OrchardMap& map;
  const RansacConfig& config;
  const ObstacleModel& obstacles;
  std::vector<Eigen::Vector2d> trunks;
  CostMap walls;            // the cost map with the known tree-row lines drawn in as lethal
  std::uint64_t draws = 0;  // RANSAC calls so far: seeds advance deterministically
  double grid_ms = 0.0;

  /// Draws the map's tree-row lines into `walls`, three cells thick, so that a headland
  /// transition leaves a row only at its end, as a row follower does.
  void draw_rows() {
    walls = map.cost;
    const auto& g = walls.geometry;
    for (const auto& row : map.rows) {
      for (std::size_t i = 1; i < row.line.size(); ++i) {
        const Eigen::Vector2d a = row.line[i - 1], b = row.line[i];
        const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * g.resolution_m))) + 1;
        for (int k = 0; k <= n; ++k) {
          const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / n);
          const auto cell = g.world_to_cell(q.x(), q.y());
          if (!cell) continue;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if (g.in_bounds(cell->x() + dx, cell->y() + dy)) {
                walls.at(cell->x() + dx, cell->y() + dy) = cost::kLethal;
              }
            }
          }
        }
      }
    }
  }

  bool free_at(const Eigen::Vector2d& p) const {
    const auto cell = map.cost.geometry.world_to_cell(p.x(), p.y());
    if (!cell) return false;
    return !obstacles.blocks(walls.at(cell->x(), cell->y()));
  }

  /// Every cell along the segment (sampled at half a cell) is free of obstacles and row lines.
  bool segment_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const double res = walls.geometry.resolution_m;
    const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * res))) + 1;
    for (int k = 0; k <= n; ++k) {
      if (!free_at(a + (b - a) * (static_cast<double>(k) / n))) return false;
    }
    return true;
  }

  /// Theta* on the cost map from a to b, as points from exactly a to exactly b.
  std::optional<Polyline2D> grid_route(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const auto& g = map.cost.geometry;
    const auto ca = g.world_to_cell(a.x(), a.y());
    const auto cb = g.world_to_cell(b.x(), b.y());
    if (!ca || !cb) return std::nullopt;
    const auto t0 = Clock::now();
    const auto cells = theta_star(walls, *ca, *cb, ThetaStarConfig{}, obstacles);
    grid_ms += ms_since(t0);
    if (!cells) return std::nullopt;
    Polyline2D out{a};
    for (std::size_t i = 1; i + 1 < cells->size(); ++i) {
      out.push_back(g.cell_center((*cells)[i].x(), (*cells)[i].y()));
    }
    out.push_back(b);
    return out;
  }

  MidlineEstimate midline(const Eigen::Vector2d& p, const Eigen::Vector2d& heading) {
    const Pose2D pose{p.x(), p.y(), std::atan2(heading.y(), heading.x())};
    return estimate_midline(trunks, pose, config, config.seed + 7919 * (draws++));
  }
};

/// Point at arc length s along a polyline (clamped), and the index of its segment.
Eigen::Vector2d point_at(const Polyline2D& line, const std::vector<double>& cum, double s) {
  if (s <= 0.0) return line.front();
  if (s >= cum.back()) return line.back();
  const auto it = std::upper_bound(cum.begin(), cum.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - cum.begin());  // cum[i-1] <= s < cum[i]
  const double len = cum[i] - cum[i - 1];
  const double t = len > 0.0 ? (s - cum[i - 1]) / len : 0.0;
  return line[i - 1] + t * (line[i] - line[i - 1]);
}

std::vector<double> cumulative(const Polyline2D& line) {
  std::vector<double> cum{0.0};
  for (std::size_t i = 1; i < line.size(); ++i)
    cum.push_back(cum.back() + (line[i] - line[i - 1]).norm());
  return cum;
}

/// Arc length of the point of `line` nearest to p.
double project(const Polyline2D& line, const std::vector<double>& cum, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d ab = line[i] - line[i - 1];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - line[i - 1]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (line[i - 1] + t * ab - p).norm();
    if (d < best) {
      best = d;
      best_s = cum[i - 1] + t * std::sqrt(len2);
    }
  }
  return best_s;
}

enum class LegOutcome { kReached, kNoRoute, kStuck };

/// Drives one leg from the last point of `path` to `target`, appending to `path`.
LegOutcome follow_leg(Follower& f, const Eigen::Vector2d& target, Polyline2D& path,
                      bool* followed_row) {
  const RansacConfig& c = f.config;
  int steps = 0;
  double cooldown_m = 0.0;  // grid-route distance to drive before looking for a row again
  while (steps < c.max_steps) {
    // Grid mode: walk the Theta* route until the window shows a row on both sides.
    const auto guide = f.grid_route(path.back(), target);
    if (!guide) return LegOutcome::kNoRoute;
    const auto cum = cumulative(*guide);
    bool entered = false;
    const double skip_m = cooldown_m;
    cooldown_m = 0.0;
    Eigen::Vector2d heading = Eigen::Vector2d::UnitX();
    for (double s = c.step_m; ++steps < c.max_steps; s += c.step_m) {
      const Eigen::Vector2d p = point_at(*guide, cum, std::min(s, cum.back()));
      path.push_back(p);
      if (s >= cum.back()) return LegOutcome::kReached;
      const Eigen::Vector2d ahead = point_at(*guide, cum, s + c.guide_lookahead_m);
      if ((ahead - p).norm() < 1e-6) continue;
      heading = (ahead - p).normalized();
      if (s <= skip_m) continue;
      const MidlineEstimate est = f.midline(p, heading);
      // Enter a row only where the way onto its midline is free (not from beside its end).
      if (est.ok && f.segment_free(p, est.point + c.step_m * est.direction)) {
        entered = true;
        break;
      }
    }
    if (!entered) return LegOutcome::kStuck;
    // Row mode: step along the RANSAC midline in the direction the grid route travels.
    *followed_row = true;
    double coasted = 0.0, half_width = 0.0;
    while (++steps < c.max_steps) {
      const Eigen::Vector2d p = path.back();
      const MidlineEstimate est = f.midline(p, heading);
      Eigen::Vector2d base = p, dir = heading;
      if (est.ok) {
        coasted = 0.0;
        base = est.point;
        dir = est.direction;
        half_width = est.half_width_m;
        const double gs = project(*guide, cum, p);
        const Eigen::Vector2d g_ahead = point_at(*guide, cum, gs + c.guide_lookahead_m);
        const Eigen::Vector2d g_here = point_at(*guide, cum, gs);
        if ((g_ahead - g_here).norm() > 1e-6 && dir.dot(g_ahead - g_here) < 0.0) dir = -dir;
      } else {
        // No row pair in the window: coast on along the last midline, then the row has ended
        // and a headland transition by the grid planner follows.
        coasted += c.step_m;
        if (coasted > c.coast_m) break;
      }
      heading = dir;
      const Eigen::Vector2d n(-dir.y(), dir.x());
      const double along_target = (target - base).dot(dir);
      const double lateral_target = (target - base).dot(n);
      if (along_target <= c.step_m && std::abs(lateral_target) < half_width) {
        path.push_back(target);  // the leg's target lies in this row, abeam: reached
        return LegOutcome::kReached;
      }
      const Eigen::Vector2d next = base + c.step_m * dir;
      if (!f.segment_free(p, next)) {
        // A bad fit into an obstacle: the grid planner takes over for a window's length.
        cooldown_m = c.window_ahead_m;
        break;
      }
      path.push_back(next);
    }
  }
  return LegOutcome::kStuck;
}

std::vector<Pose2D> resample(const Polyline2D& pts, double step) {
  Polyline2D clean{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if ((pts[i] - clean.back()).norm() > 1e-9) clean.push_back(pts[i]);
  }
  std::vector<Pose2D> out;
  if (clean.size() == 1) {
    out.push_back({clean[0].x(), clean[0].y(), 0.0});
    return out;
  }
  const auto cum = cumulative(clean);
  const double total = cum.back();
  const int n = std::max(1, static_cast<int>(std::ceil(total / step - 1e-9)));
  for (int k = 0; k <= n; ++k) {
    const double s = std::min(total, k * step);
    const Eigen::Vector2d p = point_at(clean, cum, s);
    out.push_back({p.x(), p.y(), 0.0});
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < out.size() ? k + 1 : k;
    out[k].yaw_rad = std::atan2(out[b].y - out[a].y, out[b].x - out[a].x);
  }
  return out;
}

}  // namespace

PlanResult ransac_midline_plan(const OrchardMap& map, const Pose2D& start, const Pose2D& goal,
                               const std::vector<Eigen::Vector2d>& via,
                               const RansacConfig& config, const ObstacleModel& obstacles,
                               double resample_step_m) {
  check_config(config);
  if (!(resample_step_m > 0.0) || !std::isfinite(resample_step_m)) {
    throw std::invalid_argument("ransac_midline_plan: resample_step_m must be positive");
  }
  const auto t0 = Clock::now();
  if (map.cost.geometry.size() == 0 || map.cost.data.size() != map.cost.geometry.size()) {
    throw std::invalid_argument("map: the cost map is empty or inconsistent with its geometry");
  }
  if (auto refused = check_query(map.cost, obstacles, start, goal, via)) {
    refused->times.total_ms = ms_since(t0);
    return *refused;
  }
  PlanResult r;
  std::vector<Eigen::Vector2d> waypoints{{start.x, start.y}};
  for (const auto& v : via) waypoints.push_back(v);
  waypoints.emplace_back(goal.x, goal.y);
  Follower f{map, config, obstacles, {}, {}};
  f.draw_rows();
  f.trunks.reserve(map.trunks.size());
  for (const auto& t : map.trunks) f.trunks.push_back(t.center_m);

  Polyline2D path{waypoints.front()};
  for (std::size_t leg = 0; leg + 1 < waypoints.size(); ++leg) {
    bool followed_row = false;
    const LegOutcome out = follow_leg(f, waypoints[leg + 1], path, &followed_row);
    if (out != LegOutcome::kReached) {
      r.status = PlanStatus::kNoValidPath;
      r.message = "ransac: leg " + std::to_string(leg) +
                  (out == LegOutcome::kNoRoute ? ": the grid planner found no route"
                                               : ": the follower did not reach its target");
      r.times.graph_search_ms = f.grid_ms;
      r.times.total_ms = ms_since(t0);
      return r;
    }
    if (!followed_row) r.fallback_legs.push_back(static_cast<int>(leg));
  }
  const auto t_smooth = Clock::now();
  r.poses = resample(path, resample_step_m);
  r.poses.front().x = start.x;
  r.poses.front().y = start.y;
  r.poses.back().x = goal.x;
  r.poses.back().y = goal.y;
  r.times.smoothing_ms = ms_since(t_smooth);
  for (std::size_t i = 1; i < r.poses.size(); ++i) {
    r.length_m += std::hypot(r.poses[i].x - r.poses[i - 1].x, r.poses[i].y - r.poses[i - 1].y);
  }
  r.status = PlanStatus::kOk;
  r.message = "ok";
  r.times.graph_search_ms = f.grid_ms;
  r.times.total_ms = ms_since(t0);
  return r;
}

}  // namespace agronav
