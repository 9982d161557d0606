// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "agronav/core/geometry.hpp"
#include "agronav/planning/grid_search.hpp"

namespace agronav {
namespace {

/// A point of the smoothed curve and the route arc length it corresponds to [m].
struct Sample {
  Eigen::Vector2d p;
  double s;
};

Polyline2D dedupe(const Polyline2D& line) {
  Polyline2D out;
  out.reserve(line.size());
  for (const auto& p : line) {
    if (!p.allFinite()) throw std::invalid_argument("path: a route point is not finite");
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  }
  return out;
}

std::vector<double> arc_lengths(const Polyline2D& line) {
  std::vector<double> cum(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i)
    cum[i] = cum[i - 1] + (line[i] - line[i - 1]).norm();
  return cum;
}

/// The point at arc length s of a polyline with cumulative lengths cum; hint speeds up
/// monotone queries.
Eigen::Vector2d point_at(const Polyline2D& line, const std::vector<double>& cum, double s,
                         std::size_t* hint) {
  if (line.size() == 1 || s <= 0.0) return line.front();
  if (s >= cum.back()) return line.back();
  std::size_t i = std::min(*hint, line.size() - 2);
  while (i > 0 && cum[i] > s) --i;
  while (i + 2 < line.size() && cum[i + 1] < s) ++i;
  *hint = i;
  const double len = cum[i + 1] - cum[i];
  const double t = len > 0.0 ? (s - cum[i]) / len : 0.0;
  return line[i] + t * (line[i + 1] - line[i]);
}

/// Uniform cubic B-spline over controls with reflected phantom ends, carrying the route arc
/// length of each control point along.
std::vector<Sample> spline_samples(const Polyline2D& ctrl, const std::vector<double>& ctrl_s,
                                   double sample_step) {
  const std::size_t n = ctrl.size();
  std::vector<Sample> out;
  if (n == 1) return {{ctrl[0], ctrl_s[0]}};
  Polyline2D q;
  std::vector<double> qs;
  q.reserve(n + 2);
  qs.reserve(n + 2);
  q.push_back(2.0 * ctrl[0] - ctrl[1]);
  qs.push_back(2.0 * ctrl_s[0] - ctrl_s[1]);
  q.insert(q.end(), ctrl.begin(), ctrl.end());
  qs.insert(qs.end(), ctrl_s.begin(), ctrl_s.end());
  q.push_back(2.0 * ctrl[n - 1] - ctrl[n - 2]);
  qs.push_back(2.0 * ctrl_s[n - 1] - ctrl_s[n - 2]);
  out.reserve(n * 4);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double len = (ctrl[i + 1] - ctrl[i]).norm();
    const int m = std::max(1, static_cast<int>(std::ceil(len / sample_step)));
    for (int k = 0; k < m; ++k) {
      const double u = static_cast<double>(k) / m;
      const double u2 = u * u, u3 = u2 * u;
      const double b0 = (1.0 - u) * (1.0 - u) * (1.0 - u) / 6.0;
      const double b1 = (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0;
      const double b2 = (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0;
      const double b3 = u3 / 6.0;
      out.push_back({b0 * q[i] + b1 * q[i + 1] + b2 * q[i + 2] + b3 * q[i + 3],
                     b0 * qs[i] + b1 * qs[i + 1] + b2 * qs[i + 2] + b3 * qs[i + 3]});
    }
  }
  out.front() = {ctrl.front(), ctrl_s.front()};  // exact ends (the algebra gives them too)
  out.push_back({ctrl.back(), ctrl_s.back()});
  return out;
}

/// Resamples samples every step by arc length of the curve, the ends exact.
std::vector<Sample> resample_samples(const std::vector<Sample>& in, double step,
                                     bool keep_corners = false) {
  std::vector<Sample> out;
  if (in.empty()) return out;
  out.push_back(in.front());
  double next = step, acc = 0.0;
  for (std::size_t i = 1; i < in.size(); ++i) {
    const double len = (in[i].p - in[i - 1].p).norm();
    while (len > 0.0 && acc + len >= next) {
      const double t = (next - acc) / len;
      out.push_back(
          {in[i - 1].p + t * (in[i].p - in[i - 1].p), in[i - 1].s + t * (in[i].s - in[i - 1].s)});
      next += step;
    }
    acc += len;
    // A corner of a polyline is kept as a pose (chords across it would cut it), and the spacing
    // restarts there: the interval before a corner may be shorter than step.
    if (keep_corners && i + 1 < in.size()) {
      const Eigen::Vector2d d0 = in[i].p - in[i - 1].p, d1 = in[i + 1].p - in[i].p;
      const double n0 = d0.norm(), n1 = d1.norm();
      if (n0 > 0.0 && n1 > 0.0 && d0.dot(d1) < 0.9998 * n0 * n1) {  // turns by more than ~1°
        if ((out.back().p - in[i].p).norm() > 1e-9) out.push_back(in[i]);
        next = acc + step;
      }
    }
  }
  // The last point exactly at the end.
  if ((out.back().p - in.back().p).norm() > 1e-12 || out.size() == 1) out.push_back(in.back());
  if (out.size() == 2 && (out[0].p - out[1].p).norm() <= 1e-12) out.pop_back();
  return out;
}

std::vector<Pose2D> to_poses(const std::vector<Sample>& pts) {
  std::vector<Pose2D> poses(pts.size());
  // Along straight stretches consecutive tangents are parallel to rounding: their yaw is reused
  // (an error below 1e-9 rad) instead of calling atan2 for every pose.
  Eigen::Vector2d last_d = Eigen::Vector2d::Zero();
  double last_yaw = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    poses[i].x = pts[i].p.x();
    poses[i].y = pts[i].p.y();
    if (pts.size() < 2) continue;
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == pts.size() ? i : i + 1;
    const Eigen::Vector2d d = pts[b].p - pts[a].p;
    const double cross = d.x() * last_d.y() - d.y() * last_d.x();
    const double norms = d.norm() * last_d.norm();
    if (norms > 0.0 && d.dot(last_d) > 0.0 && std::abs(cross) <= 1e-9 * norms) {
      poses[i].yaw_rad = last_yaw;
    } else {
      last_yaw = poses[i].yaw_rad = std::atan2(d.y(), d.x());
      last_d = d;
    }
  }
  return poses;
}

/// Cost of the cell holding a point for comparisons: obstacles and outside the grid are 255.
int cost_at(const CostMap& cost, const Eigen::Vector2d& p) {
  const auto c = cost.geometry.world_to_cell(p.x(), p.y());
  if (!c) return 255;
  return cost.at(c->x(), c->y());
}

bool cell_blocked(const CostMap& cost, int c, int r, const ObstacleModel& obstacles) {
  return !cost.geometry.in_bounds(c, r) || obstacles.blocks(cost.at(c, r));
}

/// Route arc lengths where the curve is unsafe: it touches an obstacle cell, or its cost exceeds
/// the route's cost at the corresponding place by more than the margin.
std::vector<double> unsafe_places(const std::vector<Sample>& pts, const Polyline2D& route,
                                  const std::vector<double>& cum, const CostMap& cost,
                                  const SmoothingConfig& cfg, const ObstacleModel& obstacles,
                                  bool check_margin, bool* lethal) {
  std::vector<double> bad;
  *lethal = false;
  std::size_t hint = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    bool is_bad = false;
    if (i > 0) {
      const bool free =
          for_each_segment_cell(cost.geometry, pts[i - 1].p, pts[i].p,
                                [&](int c, int r) { return !cell_blocked(cost, c, r, obstacles); });
      if (!free) {
        is_bad = true;
        *lethal = true;
      }
    }
    if (!is_bad && check_margin) {
      const int c_path = cost_at(cost, pts[i].p);
      const int c_route = cost_at(cost, point_at(route, cum, pts[i].s, &hint));
      is_bad = c_path > c_route + cfg.cost_margin;
    }
    if (is_bad) bad.push_back(pts[i].s);
  }
  return bad;
}

/// Control points of the spline: every route corner, and in between at most the local spacing
/// (spacing_at of the arc length) apart; *ctrl_s holds each one's arc length along the route.
template <typename SpacingAt>
void place_controls(const Polyline2D& simp, const std::vector<double>& cum, SpacingAt&& spacing_at,
                    Polyline2D* ctrl, std::vector<double>* ctrl_s) {
  *ctrl = {simp[0]};
  *ctrl_s = {0.0};
  for (std::size_t i = 0; i + 1 < simp.size(); ++i) {
    const double len = cum[i + 1] - cum[i];
    double pos = 0.0;
    while (true) {
      const double h = spacing_at(cum[i] + pos);
      if (pos + h >= len - 0.3 * h) break;
      pos += h;
      ctrl->push_back(simp[i] + (pos / len) * (simp[i + 1] - simp[i]));
      ctrl_s->push_back(cum[i] + pos);
    }
    ctrl->push_back(simp[i + 1]);
    ctrl_s->push_back(cum[i + 1]);
  }
}

/// The stretches [a, b] of route arc length around the unsafe places, merged where they overlap.
template <typename SpacingAt>
std::vector<std::pair<double, double>> unsafe_spans(const std::vector<double>& bad,
                                                    SpacingAt&& spacing_at, double step,
                                                    double total) {
  std::vector<std::pair<double, double>> spans;
  for (const double s : bad) {
    const double pad = 2.5 * spacing_at(s) + step;
    const double a = std::max(0.0, s - pad), b = std::min(total, s + pad);
    if (!spans.empty() && a <= spans.back().second) {
      spans.back().second = std::max(spans.back().second, b);
    } else {
      spans.emplace_back(a, b);
    }
  }
  return spans;
}

/// The smoothed samples with the unsmoothed route spliced in over each span.
std::vector<Sample> splice_route(const std::vector<Sample>& pts, const Polyline2D& simp,
                                 const std::vector<double>& cum,
                                 const std::vector<std::pair<double, double>>& spans) {
  const double total = cum.back();
  std::vector<Sample> hybrid;
  std::size_t k = 0, hint = 0;
  for (const auto& span : spans) {
    const double a = span.first, b = span.second;
    while (k < pts.size() && pts[k].s < a) hybrid.push_back(pts[k++]);
    hybrid.push_back({point_at(simp, cum, a, &hint), a});
    for (std::size_t v = 0; v < simp.size(); ++v) {
      if (cum[v] > a && cum[v] < b) hybrid.push_back({simp[v], cum[v]});
    }
    hybrid.push_back({point_at(simp, cum, b, &hint), b});
    while (k < pts.size() && pts[k].s <= b) ++k;
  }
  while (k < pts.size()) hybrid.push_back(pts[k++]);
  hybrid.front() = {simp.front(), 0.0};
  if (spans.back().second < total) hybrid.push_back({simp.back(), total});
  std::vector<Sample> clean;
  for (const auto& h : hybrid) {
    if (clean.empty() || (h.p - clean.back().p).norm() > 1e-9) clean.push_back(h);
  }
  clean.back() = {simp.back(), total};
  return clean;
}

}  // namespace

Polyline2D simplify_polyline(const Polyline2D& line, double tolerance_m) {
  return select_points(line, simplify_polyline_indices(line, tolerance_m));
}

Polyline2D simplify_polyline_free(const Polyline2D& line, double tolerance_m, const CostMap& cost,
                                  const ObstacleModel& obstacles) {
  return select_points(line, simplify_polyline_indices_if(
                                 line, tolerance_m,
                                 [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
                                   return segment_is_free(cost, a, b, obstacles);
                                 }));
}

std::vector<Pose2D> resample_polyline(const Polyline2D& line, double step_m) {
  if (!(step_m > 0.0)) throw std::invalid_argument("resample_polyline: step_m must be positive");
  const Polyline2D clean = dedupe(line);
  if (clean.empty()) return {};
  std::vector<Sample> in;
  in.reserve(clean.size());
  const std::vector<double> cum = arc_lengths(clean);
  for (std::size_t i = 0; i < clean.size(); ++i) in.push_back({clean[i], cum[i]});
  return to_poses(resample_samples(in, step_m, true));
}

Polyline2D cubic_bspline(const Polyline2D& control, double sample_step_m) {
  if (!(sample_step_m > 0.0))
    throw std::invalid_argument("cubic_bspline: sample_step_m must be positive");
  const Polyline2D clean = dedupe(control);
  if (clean.empty()) return {};
  const std::vector<Sample> samples = spline_samples(clean, arc_lengths(clean), sample_step_m);
  Polyline2D out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(s.p);
  return out;
}

std::vector<Pose2D> smooth_path(const Polyline2D& route_in, const CostMap& cost,
                                const SmoothingConfig& cfg, const ObstacleModel& obstacles,
                                SmoothingReport* report) {
  if (!(cfg.control_spacing_m > 0.0)) {
    throw std::invalid_argument("smoothing: control_spacing_m must be positive");
  }
  if (!(cfg.resample_step_m > 0.0)) {
    throw std::invalid_argument("smoothing: resample_step_m must be positive");
  }
  // Each round halves the local control spacing (spacing / 2^level): past 10 halvings the
  // controls would be sub-millimetre and the shift would eventually overflow an int.
  if (cfg.max_repair_iterations < 0 || cfg.max_repair_iterations > 10) {
    throw std::invalid_argument("smoothing: max_repair_iterations must be in [0, 10]");
  }
  SmoothingReport local_report;
  SmoothingReport& rep = report ? *report : local_report;
  rep = SmoothingReport{};
  const Polyline2D route = dedupe(route_in);
  if (route.empty()) throw std::invalid_argument("smoothing: the route is empty");
  if (route.size() == 1) return {Pose2D{route[0].x(), route[0].y(), 0.0}};

  // Douglas–Peucker that never shortcuts over an obstacle cell: the unsmoothed fallback is safe.
  const Polyline2D simp = simplify_polyline_free(route, cfg.simplify_tolerance_m, cost, obstacles);
  const std::vector<double> cum = arc_lengths(simp);
  const double total = cum.back();
  const double step = cfg.resample_step_m;
  const double sample_step = std::min(step, cfg.control_spacing_m * 0.25);

  // Refinement level along the route, in bins of a quarter metre: spacing = base / 2^level.
  constexpr double kBin = 0.25;
  std::vector<int> level(static_cast<std::size_t>(total / kBin) + 2, 0);
  auto bin_of = [&](double s) {
    return std::min(level.size() - 1, static_cast<std::size_t>(std::max(0.0, s) / kBin));
  };
  auto spacing_at = [&](double s) { return cfg.control_spacing_m / (1 << level[bin_of(s)]); };

  std::vector<Sample> pts;
  std::vector<double> bad;
  bool lethal = false;
  for (int iter = 0;; ++iter) {
    Polyline2D ctrl;
    std::vector<double> ctrl_s;
    place_controls(simp, cum, spacing_at, &ctrl, &ctrl_s);
    pts = resample_samples(spline_samples(ctrl, ctrl_s, sample_step), step);
    bad = unsafe_places(pts, simp, cum, cost, cfg, obstacles, true, &lethal);
    if (bad.empty() || iter >= cfg.max_repair_iterations) break;
    ++rep.repair_iterations;
    std::vector<int> next = level;
    for (const double s : bad) {
      const double reach = 2.5 * spacing_at(s);
      for (std::size_t b = bin_of(s - reach); b <= bin_of(s + reach); ++b) {
        next[b] = std::max(next[b], std::min(level[bin_of(s)] + 1, cfg.max_repair_iterations));
      }
    }
    level.swap(next);
  }

  if (!bad.empty()) {
    // Local fallback: the unsmoothed route over each unsafe stretch.
    const auto spans = unsafe_spans(bad, spacing_at, step, total);
    rep.local_fallbacks = static_cast<int>(spans.size());
    pts = resample_samples(splice_route(pts, simp, cum, spans), step, true);
    unsafe_places(pts, simp, cum, cost, cfg, obstacles, false, &lethal);
  }
  rep.safe = !lethal;
  return to_poses(pts);
}

bool poses_are_free(const std::vector<Pose2D>& poses, const CostMap& cost,
                    const ObstacleModel& obstacles) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector2d a(poses[i == 0 ? 0 : i - 1].x, poses[i == 0 ? 0 : i - 1].y);
    const Eigen::Vector2d b(poses[i].x, poses[i].y);
    if (!segment_is_free(cost, a, b, obstacles)) return false;
  }
  return true;
}

}  // namespace agronav
