// SPDX-License-Identifier: Apache-2.0
// One pass of the smoother evaluates the B-spline, resamples it and checks it as one stream of
// samples, on per-thread scratch buffers that are reused across queries (after the first query of
// a thread the only allocation is the returned poses). The safety check looks up a precomputed
// clearance field where one is given and walks the cost map only next to obstacles. The samples
// on clear straight chords (most of a route's, along the corridors) are recorded as straight
// runs as they are emitted: the check, the yaw and find_cusps pass over them without testing
// each pose.
#include "agronav/planning/smoothing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "agronav/planning/clearance.hpp"
#include "agronav/core/grid_search.hpp"

namespace agronav {
namespace {

/// A point of the smoothed curve and the route arc length it corresponds to [m].
struct Sample {
  Eigen::Vector2d p;
  double s;
  /// ≥ 0: the point lies on the straight spline interval of this index, whose chord was found
  /// clear of obstacles (see spline_samples); −1 otherwise.
  int chord = -1;
};

void dedupe_into(const Polyline2D& line, Polyline2D* out) {
  out->clear();
  for (const auto& p : line) {
    if (!p.allFinite()) throw std::invalid_argument("path: a route point is not finite");
    if (out->empty() || (p - out->back()).squaredNorm() > 1e-18) out->push_back(p);
  }
}

/// Drops, in place, the points of a line without repeated points that lie on the straight from
/// the point kept before them to the point after (the step after turning from the straight so far
/// by less than 1e-12 rad, ahead): the graph's corridors are chains of collinear points a few
/// decimetres apart, which Douglas–Peucker would otherwise scan once per level of its recursion.
/// Every point dropped lies within about 1e-11 of its straight's length from it.
void drop_straight_inner(Polyline2D* line_io) {
  Polyline2D& line = *line_io;
  if (line.size() < 3) return;
  // line[0 … kept] is the output so far; line[kept] is always the input point before line[i].
  std::size_t kept = 1;
  for (std::size_t i = 2; i < line.size(); ++i) {
    const Eigen::Vector2d d0 = line[kept] - line[kept - 1], d1 = line[i] - line[kept];
    const double cross = d0.x() * d1.y() - d0.y() * d1.x();
    const bool inner =
        d0.dot(d1) > 0.0 && cross * cross <= 1e-24 * d0.squaredNorm() * d1.squaredNorm();
    line[inner ? kept : ++kept] = line[i];  // inner: the straight runs on to line[i]
  }
  line.resize(kept + 1);
}

Polyline2D dedupe(const Polyline2D& line) {
  Polyline2D out;
  out.reserve(line.size());
  dedupe_into(line, &out);
  return out;
}

void arc_lengths_into(const Polyline2D& line, std::vector<double>* cum) {
  cum->assign(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i)
    (*cum)[i] = (*cum)[i - 1] + (line[i] - line[i - 1]).norm();
}

std::vector<double> arc_lengths(const Polyline2D& line) {
  std::vector<double> cum;
  arc_lengths_into(line, &cum);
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

/// Resamples a stream of curve samples every `step` of the curve's arc length, the first and the
/// last sample exact; the route arc length s is interpolated alongside. The output samples whose
/// step from the one before lies on clear chords of adjacent straight intervals (see
/// unsafe_places) go to *runs as straight runs.
class Resampler {
 public:
  Resampler(double step, std::vector<Sample>* out, std::vector<StraightRun>* runs)
      : step_(step), next_(step), out_(out), runs_(runs) {
    out_->clear();
    runs_->clear();
  }
  /// in.chord ≥ 0: the curve runs straight from in to the next sample fed, along a clear chord.
  void feed(const Sample& in) {
    if (out_->empty()) {
      out_->push_back({in.p, in.s});
      prev_ = in;
      return;
    }
    const double len = (in.p - prev_.p).norm();
    if (len > 0.0 && acc_ + len >= next_) {
      std::vector<Sample>& out = *out_;
      const std::size_t first = out.size();
      const int chord = prev_.chord;
      // (Locals: the stores into out cannot then be taken to change them.)
      const Eigen::Vector2d p0 = prev_.p, d = in.p - prev_.p;
      const double s0 = prev_.s, ds = in.s - prev_.s, acc = acc_, step = step_;
      double next = next_;
      do {
        const double t = (next - acc) / len;
        out.push_back({p0 + t * d, s0 + t * ds, chord});
        next += step;
      } while (acc + len >= next);
      next_ = next;
      note_run(first, out.size() - 1, chord);
    }
    acc_ += len;
    prev_ = in;
  }
  /// The last point exactly at the end.
  void finish() {
    std::vector<Sample>& out = *out_;
    if (out.empty()) return;
    if ((out.back().p - prev_.p).norm() > 1e-12 || out.size() == 1) {
      out.push_back({prev_.p, prev_.s});
    }
    if (out.size() == 2 && (out[0].p - out[1].p).norm() <= 1e-12) {
      out.pop_back();
      runs_->clear();
    }
  }

 private:
  /// Samples first … last were emitted on chord `chord` (−1: not a clear chord). The step into
  /// each one lies on clear chords when both it and the sample before carry chords of the same
  /// or adjacent intervals: those of the same chord do among themselves, the first one when the
  /// sample before it does.
  void note_run(std::size_t first, std::size_t last, int chord) {
    if (chord < 0) {
      last_chord_ = -1;
      return;
    }
    const std::size_t from =
        last_chord_ >= 0 && chord - last_chord_ <= 1 ? first - 1 : first;  // (first ≥ 1)
    last_chord_ = chord;
    if (from == last) return;  // one sample: no step
    if (!runs_->empty() && runs_->back().last == from) {
      runs_->back().last = last;
    } else {
      runs_->push_back({from, last});
    }
  }

  double step_, next_, acc_ = 0.0;
  Sample prev_{Eigen::Vector2d::Zero(), 0.0, -1};
  int last_chord_ = -1;  ///< the chord of the last sample emitted
  std::vector<Sample>* out_;
  std::vector<StraightRun>* runs_;
};

/// Controls closer to collinear and evenly spaced than this count as such [m].
constexpr double kLinearTol = 1e-9;

/// Whether four controls are collinear and evenly spaced (both second differences vanish).
bool linear(const Eigen::Vector2d& q0, const Eigen::Vector2d& q1, const Eigen::Vector2d& q2,
            const Eigen::Vector2d& q3) {
  return (q0 - 2.0 * q1 + q2).cwiseAbs().maxCoeff() < kLinearTol &&
         (q1 - 2.0 * q2 + q3).cwiseAbs().maxCoeff() < kLinearTol;
}

/// The basis weights of the m samples of a spline interval, kept per m: most intervals share a
/// few sample counts (the control spacing over the sample step, give or take one where the
/// division rounds up), so a thread computes each table once.
class Basis {
 public:
  using Table = std::vector<std::array<double, 4>>;
  const Table& of(int m) {
    const auto um = static_cast<std::size_t>(m);
    Table& t = um < kKept ? kept_[um] : other_;
    if (t.size() != um) {  // (a kept table, once filled, has m rows)
      t.resize(um);
      for (int k = 0; k < m; ++k) {
        const double u = static_cast<double>(k) / m;
        const double u2 = u * u, u3 = u2 * u;
        t[k] = {(1.0 - u) * (1.0 - u) * (1.0 - u) / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0,
                (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0};
      }
    }
    return t;
  }
  std::size_t bytes() const {
    std::size_t b = other_.capacity();
    for (const Table& t : kept_) b += t.capacity();
    return b * sizeof(Table::value_type);
  }

 private:
  static constexpr std::size_t kKept = 64;
  std::array<Table, kKept> kept_;
  Table other_;  // a longer interval's, recomputed when its m changes
};

/// Uniform cubic B-spline over controls with reflected phantom ends, carrying the route arc
/// length of each control point along, sampled at most sample_step apart (the first and last
/// samples exactly the end controls) into sink; with skip_straight, a straight interval gives only
/// its start point. *basis is working space.
template <typename Sink>
void spline_samples(const Polyline2D& ctrl, const std::vector<double>& ctrl_s, double sample_step,
                    bool skip_straight, const ClearanceField* field, Basis* basis_buffer,
                    Sink&& sink) {
  const std::size_t n = ctrl.size();
  if (n == 1) {
    sink({ctrl[0], ctrl_s[0]});
    return;
  }
  // Control j of the extended sequence: the phantom 2·c0 − c1, the controls, the end phantom.
  auto q = [&](std::size_t j) -> Eigen::Vector2d {
    if (j == 0) return 2.0 * ctrl[0] - ctrl[1];
    if (j == n + 1) return 2.0 * ctrl[n - 1] - ctrl[n - 2];
    return ctrl[j - 1];
  };
  auto qs = [&](std::size_t j) {
    if (j == 0) return 2.0 * ctrl_s[0] - ctrl_s[1];
    if (j == n + 1) return 2.0 * ctrl_s[n - 1] - ctrl_s[n - 2];
    return ctrl_s[j - 1];
  };
  // Exact ends (the algebra gives them too).
  if (!skip_straight) sink({ctrl.front(), ctrl_s.front()});
  Basis& bases = *basis_buffer;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d q0 = q(i), q1 = q(i + 1), q2 = q(i + 2), q3 = q(i + 3);
    const double s0 = qs(i), s1 = qs(i + 1), s2 = qs(i + 2), s3 = qs(i + 3);
    const double len = (ctrl[i + 1] - ctrl[i]).norm();
    const int m = std::max(1, static_cast<int>(std::ceil(len / sample_step)));
    // Four collinear, evenly spaced controls (a straight stretch of the route): the curve over
    // this interval is the chord between its two middle controls, run at uniform speed, so the
    // interval needs only its start point: the resampler interpolates along the chord (the same
    // points up to rounding, ~1e-13 m).
    if (skip_straight && linear(q0, q1, q2, q3) && std::abs(s0 - 2.0 * s1 + s2) < kLinearTol &&
        std::abs(s1 - 2.0 * s2 + s3) < kLinearTol) {
      // A chord clear of obstacles with a cell to spare needs no check of its poses.
      const bool clear = field && field->segment_clear(ctrl[i], ctrl[i + 1]);
      const int chord = clear ? static_cast<int>(i) : -1;
      sink({ctrl[i], ctrl_s[i], chord});
      continue;
    }
    if (skip_straight && i == 0) sink({ctrl.front(), ctrl_s.front()});
    const Basis::Table& basis = bases.of(m);
    for (int k = i == 0 ? 1 : 0; k < m; ++k) {
      const auto& b = basis[k];
      sink({b[0] * q0 + b[1] * q1 + b[2] * q2 + b[3] * q3,
            b[0] * s0 + b[1] * s1 + b[2] * s2 + b[3] * s3});
    }
  }
  sink({ctrl.back(), ctrl_s.back()});
}

/// Resamples samples every step by arc length of the curve into *out, the ends exact; with
/// keep_corners, a corner of the polyline is kept as a sample.
void resample_samples(const std::vector<Sample>& in, double step, bool keep_corners,
                      std::vector<Sample>* out_ptr) {
  std::vector<Sample>& out = *out_ptr;
  out.clear();
  if (in.empty()) return;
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
}

/// The poses of the samples, yaw from the tangent; straight: the samples' straight runs (their
/// poses strictly inside a run take the yaw of the first one inside it).
std::vector<Pose2D> to_poses(const std::vector<Sample>& pts,
                             const std::vector<StraightRun>& straight) {
  const std::size_t n = pts.size();
  if (n < 2) {
    std::vector<Pose2D> poses;
    for (const Sample& q : pts) poses.push_back({q.p.x(), q.p.y(), 0.0});
    return poses;
  }
  std::vector<Pose2D> poses(n);  // written through a pointer: no capacity check per pose
  Pose2D* out = poses.data();
  const Sample* in = pts.data();
  // Along straight stretches consecutive tangents are parallel to rounding: their yaw is reused
  // (an error below 1e-9 rad) instead of calling atan2 for every pose. (Scalar code: the same
  // arithmetic as Eigen's, in fewer instructions.)
  double lx = 0.0, ly = 0.0, l2 = 0.0;  // the last tangent atan2 was taken of, its |.|²
  double last_yaw = 0.0;
  // Pose i, its tangent from sample a to sample b (its neighbours; itself at an end).
  auto pose = [&](std::size_t i, std::size_t a, std::size_t b) {
    const double dx = in[b].p.x() - in[a].p.x(), dy = in[b].p.y() - in[a].p.y();
    const double cross = dx * ly - dy * lx;
    const double norms2 = (dx * dx + dy * dy) * l2;  // (|d|·|last_d|)²
    if (!(norms2 > 0.0 && dx * lx + dy * ly > 0.0 && cross * cross <= 1e-18 * norms2)) {
      last_yaw = std::atan2(dy, dx);
      lx = dx;
      ly = dy;
      l2 = dx * dx + dy * dy;
    }
    out[i] = {in[i].p.x(), in[i].p.y(), last_yaw};
  };
  pose(0, 0, 1);
  std::size_t i = 1;
  for (const StraightRun& run : straight) {
    // Poses run.first + 1 … run.last − 1 have both neighbours on the run's line: their tangents
    // are parallel (to rounding), and the test above would reuse the yaw of the first of them.
    for (; i + 1 < n && i <= run.first + 1; ++i) pose(i, i - 1, i + 1);
    const std::size_t end = std::min(run.last, n - 1);
    const double yaw = last_yaw;
    for (; i < end; ++i) out[i] = {in[i].p.x(), in[i].p.y(), yaw};
  }
  for (; i + 1 < n; ++i) pose(i, i - 1, i + 1);
  pose(n - 1, n - 2, n - 1);
  return poses;
}

std::vector<Pose2D> to_poses(const std::vector<Sample>& pts) { return to_poses(pts, {}); }

bool cell_blocked(const CostMap& cost, int c, int r, const ObstacleModel& obstacles) {
  return !cost.geometry.in_bounds(c, r) || obstacles.blocks(cost.at(c, r));
}

/// The segment check of the smoother: the clearance field's when it was built for this cost map
/// and obstacle model, else the supercover walk.
struct SegmentCheck {
  const CostMap& cost;
  const ObstacleModel& obstacles;
  const ClearanceField* field;

  SegmentCheck(const CostMap& c, const ObstacleModel& o, const ClearanceField* f)
      : cost(c), obstacles(o), field(f) {
    if (field && (field->empty() || !(field->obstacles() == obstacles) ||
                  !(field->geometry() == cost.geometry))) {
      field = nullptr;
    }
  }
  bool free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    if (field) return field->segment_free(cost, a, b);
    return for_each_segment_cell(
        cost.geometry, a, b, [&](int c, int r) { return !cell_blocked(cost, c, r, obstacles); });
  }
  /// The same for a short segment whose end cells are known (in: inside the grid): every cell it
  /// touches lies within max(|Δcol|, |Δrow|) + 1 of a's cell, so a's clearance decides at once
  /// unless an obstacle is that near.
  bool free(const Eigen::Vector2d& a, bool a_in, int ac, int ar, const Eigen::Vector2d& b,
            bool b_in, int bc, int br) const {
    if (field && a_in && b_in &&
        field->at(ac, ar) > std::max(std::abs(bc - ac), std::abs(br - ar)) + 1) {
      return true;
    }
    return free(a, b);
  }
};

/// Route arc lengths where the curve is unsafe, into *bad: it touches an obstacle cell, or its
/// cost exceeds the route's cost at the corresponding place by more than the margin (which needs
/// the route's cost only where the curve's own cost exceeds the margin).
void unsafe_places(const std::vector<Sample>& pts, const std::vector<StraightRun>& straight,
                   const Polyline2D& route, const std::vector<double>& cum, const CostMap& cost,
                   const SmoothingConfig& cfg, const SegmentCheck& check, bool check_margin,
                   bool* lethal, std::vector<double>* bad) {
  bad->clear();
  *lethal = false;
  const CellLocator loc(cost.geometry);
  auto cost_of = [&](bool in, int c, int r) {
    return in ? static_cast<int>(cost.data[cost.geometry.index(c, r)]) : 255;
  };
  std::size_t hint = 0;
  int pc = 0, pr = 0;
  bool p_in = false;
  bool p_cell = false;  // pc, pr and p_in hold the cell of sample i − 1
  auto run = straight.begin();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    // Both ends on clear chords of adjacent straight intervals (the steps into the samples of a
    // straight run after its first): the segment lies on them, and the curve there is the route
    // itself (the route's cost at the same place). Nothing is looked up.
    if (run != straight.end() && i == run->first + 1) {
      i = run->last;
      ++run;
      p_cell = false;
      continue;
    }
    if (i > 0 && !p_cell) p_in = loc.cell(pts[i - 1].p, &pc, &pr);
    int c = 0, r = 0;
    const bool in = loc.cell(pts[i].p, &c, &r);
    bool is_bad = false;
    if (i > 0 && !check.free(pts[i - 1].p, p_in, pc, pr, pts[i].p, in, c, r)) {
      is_bad = true;
      *lethal = true;
    }
    if (!is_bad && check_margin) {
      const int c_path = cost_of(in, c, r);
      if (c_path > cfg.cost_margin) {
        int rc = 0, rr = 0;
        const bool r_in = loc.cell(point_at(route, cum, pts[i].s, &hint), &rc, &rr);
        is_bad = c_path > cost_of(r_in, rc, rr) + cfg.cost_margin;
      }
    }
    if (is_bad) bad->push_back(pts[i].s);
    pc = c;
    pr = r;
    p_in = in;
    p_cell = true;
  }
}

/// Control points of the spline: every route corner, and in between at most the local spacing
/// (spacing_at of the arc length) apart; *ctrl_s holds each one's arc length along the route.
template <typename SpacingAt>
void place_controls(const Polyline2D& simp, const std::vector<double>& cum, SpacingAt&& spacing_at,
                    Polyline2D* ctrl, std::vector<double>* ctrl_s) {
  ctrl->assign(1, simp[0]);
  ctrl_s->assign(1, 0.0);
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

using Spans = std::vector<std::pair<double, double>>;

/// The stretches [a, b] of route arc length around the unsafe places, merged where they overlap.
template <typename SpacingAt>
void unsafe_spans(const std::vector<double>& bad, SpacingAt&& spacing_at, double step,
                  double total, Spans* spans) {
  spans->clear();
  for (const double s : bad) {
    const double pad = 2.5 * spacing_at(s) + step;
    const double a = std::max(0.0, s - pad), b = std::min(total, s + pad);
    if (!spans->empty() && a <= spans->back().second) {
      spans->back().second = std::max(spans->back().second, b);
    } else {
      spans->emplace_back(a, b);
    }
  }
}

/// The smoothed samples with the unsmoothed route spliced in over each span, into *clean
/// (*hybrid is working space).
void splice_route(const std::vector<Sample>& pts, const Polyline2D& simp,
                  const std::vector<double>& cum, const Spans& spans, std::vector<Sample>* hybrid,
                  std::vector<Sample>* clean) {
  const double total = cum.back();
  hybrid->clear();
  std::size_t k = 0, hint = 0;
  for (const auto& span : spans) {
    const double a = span.first, b = span.second;
    while (k < pts.size() && pts[k].s < a) hybrid->push_back(pts[k++]);
    hybrid->push_back({point_at(simp, cum, a, &hint), a});
    for (std::size_t v = 0; v < simp.size(); ++v) {
      if (cum[v] > a && cum[v] < b) hybrid->push_back({simp[v], cum[v]});
    }
    hybrid->push_back({point_at(simp, cum, b, &hint), b});
    while (k < pts.size() && pts[k].s <= b) ++k;
  }
  while (k < pts.size()) hybrid->push_back(pts[k++]);
  hybrid->front() = {simp.front(), 0.0};
  if (spans.back().second < total) hybrid->push_back({simp.back(), total});
  clean->clear();
  for (const auto& h : *hybrid) {
    // (The spliced samples no longer vouch for their chords: every one is checked again.)
    if (clean->empty() || (h.p - clean->back().p).norm() > 1e-9) clean->push_back({h.p, h.s});
  }
  clean->back() = {simp.back(), total};
}

/// Per-thread working buffers of smooth_path, kept across calls.
struct Scratch {
  Polyline2D route, simp, ctrl;
  std::vector<double> cum, ctrl_s, bad;
  std::vector<int> level, next_level;
  std::vector<Sample> pts, hybrid, clean;
  std::vector<StraightRun> runs;  // for callers that do not ask for them
  SimplifyBuffers simplify;
  Spans spans;
  Basis basis;

  std::size_t bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return b(route) + b(simp) + b(ctrl) + b(cum) + b(ctrl_s) + b(bad) + b(level) +
           b(next_level) + b(pts) + b(hybrid) + b(clean) + b(simplify.keep) + b(simplify.stack) +
           b(spans) + b(runs) + basis.bytes();
  }
};

// Not inlined (see grid_search.cpp's scratch()).
[[gnu::noinline]] Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void check_config(const SmoothingConfig& cfg) {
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
}

}  // namespace

Polyline2D simplify_polyline_free(const Polyline2D& line, double tolerance_m, const CostMap& cost,
                                  const ObstacleModel& obstacles) {
  SimplifyBuffers buffers;
  Polyline2D out;
  simplify_polyline_into(
      line, tolerance_m,
      [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return segment_is_free(cost, a, b, obstacles);
      },
      &buffers, &out);
  return out;
}

std::vector<Pose2D> resample_polyline(const Polyline2D& line, double step_m) {
  if (!(step_m > 0.0)) throw std::invalid_argument("resample_polyline: step_m must be positive");
  const Polyline2D clean = dedupe(line);
  if (clean.empty()) return {};
  std::vector<Sample> in;
  in.reserve(clean.size());
  const std::vector<double> cum = arc_lengths(clean);
  for (std::size_t i = 0; i < clean.size(); ++i) in.push_back({clean[i], cum[i]});
  std::vector<Sample> out;
  resample_samples(in, step_m, true, &out);
  return to_poses(out);
}

Polyline2D cubic_bspline(const Polyline2D& control, double sample_step_m) {
  if (!(sample_step_m > 0.0))
    throw std::invalid_argument("cubic_bspline: sample_step_m must be positive");
  const Polyline2D clean = dedupe(control);
  if (clean.empty()) return {};
  Polyline2D out;
  Basis basis;
  spline_samples(clean, arc_lengths(clean), sample_step_m, false, nullptr, &basis,
                 [&](const Sample& s) { out.push_back(s.p); });
  return out;
}

std::vector<Pose2D> smooth_path(const Polyline2D& route_in, const CostMap& cost,
                                const SmoothingConfig& cfg, const ObstacleModel& obstacles,
                                SmoothingReport* report) {
  return smooth_path(route_in, cost, cfg, obstacles, report, nullptr);
}

std::vector<Pose2D> smooth_path(const Polyline2D& route_in, const CostMap& cost,
                                const SmoothingConfig& cfg, const ObstacleModel& obstacles,
                                SmoothingReport* report, const ClearanceField* clearance) {
  return smooth_path(route_in, cost, cfg, obstacles, report, clearance, &scratch().runs);
}

std::vector<Pose2D> smooth_path(const Polyline2D& route_in, const CostMap& cost,
                                const SmoothingConfig& cfg, const ObstacleModel& obstacles,
                                SmoothingReport* report, const ClearanceField* clearance,
                                std::vector<StraightRun>* straight) {
  check_config(cfg);
  straight->clear();
  SmoothingReport local_report;
  SmoothingReport& rep = report ? *report : local_report;
  rep = SmoothingReport{};
  Scratch& w = scratch();
  dedupe_into(route_in, &w.route);
  drop_straight_inner(&w.route);
  const Polyline2D& route = w.route;
  if (route.empty()) throw std::invalid_argument("smoothing: the route is empty");
  if (route.size() == 1) return {Pose2D{route[0].x(), route[0].y(), 0.0}};

  const SegmentCheck check(cost, obstacles, clearance);
  // Douglas–Peucker that never shortcuts over an obstacle cell: the unsmoothed fallback is safe.
  simplify_polyline_into(
      route, cfg.simplify_tolerance_m,
      [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return check.field ? check.field->segment_free(cost, a, b)
                           : segment_is_free(cost, a, b, obstacles);
      },
      &w.simplify, &w.simp);
  const Polyline2D& simp = w.simp;
  arc_lengths_into(simp, &w.cum);
  const std::vector<double>& cum = w.cum;
  const double total = cum.back();
  const double step = cfg.resample_step_m;
  const double sample_step = std::min(step, cfg.control_spacing_m * 0.25);

  // Refinement level along the route, in bins of a quarter metre: spacing = base / 2^level.
  constexpr double kBin = 0.25;
  std::vector<int>& level = w.level;
  level.assign(static_cast<std::size_t>(total / kBin) + 2, 0);
  auto bin_of = [&](double s) {
    return std::min(level.size() - 1, static_cast<std::size_t>(std::max(0.0, s) / kBin));
  };
  auto spacing_at = [&](double s) { return cfg.control_spacing_m / (1 << level[bin_of(s)]); };

  bool lethal = false;
  for (int iter = 0;; ++iter) {
    place_controls(simp, cum, spacing_at, &w.ctrl, &w.ctrl_s);
    Resampler resampler(step, &w.pts, straight);
    spline_samples(w.ctrl, w.ctrl_s, sample_step, true, check.field, &w.basis,
                   [&](const Sample& s) { resampler.feed(s); });
    resampler.finish();
    unsafe_places(w.pts, *straight, simp, cum, cost, cfg, check, true, &lethal, &w.bad);
    if (w.bad.empty() || iter >= cfg.max_repair_iterations) break;
    ++rep.repair_iterations;
    w.next_level = level;
    for (const double s : w.bad) {
      const double reach = 2.5 * spacing_at(s);
      for (std::size_t b = bin_of(s - reach); b <= bin_of(s + reach); ++b) {
        w.next_level[b] =
            std::max(w.next_level[b], std::min(level[bin_of(s)] + 1, cfg.max_repair_iterations));
      }
    }
    level.swap(w.next_level);
  }

  if (!w.bad.empty()) {
    // Local fallback: the unsmoothed route over each unsafe stretch.
    unsafe_spans(w.bad, spacing_at, step, total, &w.spans);
    rep.local_fallbacks = static_cast<int>(w.spans.size());
    splice_route(w.pts, simp, cum, w.spans, &w.hybrid, &w.clean);
    resample_samples(w.clean, step, true, &w.pts);
    straight->clear();  // (the resampled samples carry no chords)
    unsafe_places(w.pts, *straight, simp, cum, cost, cfg, check, false, &lethal, &w.bad);
  }
  rep.safe = !lethal;
  return to_poses(w.pts, *straight);
}

std::size_t smoothing_scratch_bytes() { return scratch().bytes(); }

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
