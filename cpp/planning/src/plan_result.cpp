// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/plan_result.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace agronav {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "OK";
    case PlanStatus::kStartOutsideMap:
      return "START_OUTSIDE_MAP";
    case PlanStatus::kGoalOutsideMap:
      return "GOAL_OUTSIDE_MAP";
    case PlanStatus::kStartOccupied:
      return "START_OCCUPIED";
    case PlanStatus::kGoalOccupied:
      return "GOAL_OCCUPIED";
    case PlanStatus::kInvalidVia:
      return "INVALID_VIA";
    case PlanStatus::kNoValidPath:
      return "NO_VALID_PATH";
    case PlanStatus::kLimitExceeded:
      return "LIMIT_EXCEEDED";
  }
  return "UNKNOWN";
}

std::string format_point(const Eigen::Vector2d& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

namespace {

PlanResult failed(PlanStatus status, std::string message) {
  PlanResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

bool blocked(const CostMap& cost, const ObstacleModel& obstacles, const Eigen::Vector2d& p) {
  const auto c = cost.geometry.world_to_cell(p.x(), p.y());
  return !c || obstacles.blocks(cost.at(c->x(), c->y()));
}

}  // namespace

std::optional<PlanResult> check_query(const CostMap& cost, const ObstacleModel& obstacles,
                                      const Pose2D& start, const Pose2D& goal,
                                      const std::vector<Eigen::Vector2d>& via) {
  auto finite = [](const Pose2D& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw_rad);
  };
  if (!finite(start)) throw std::invalid_argument("start: pose is not finite");
  if (!finite(goal)) throw std::invalid_argument("goal: pose is not finite");
  for (std::size_t i = 0; i < via.size(); ++i) {
    if (!via[i].allFinite()) {
      throw std::invalid_argument("via[" + std::to_string(i) + "]: point is not finite");
    }
  }
  const GridGeometry& geo = cost.geometry;
  const Eigen::Vector2d ps(start.x, start.y), pg(goal.x, goal.y);
  if (!geo.world_to_cell(ps.x(), ps.y())) {
    return failed(PlanStatus::kStartOutsideMap,
                  "start " + format_point(ps) + " lies outside the map");
  }
  if (!geo.world_to_cell(pg.x(), pg.y())) {
    return failed(PlanStatus::kGoalOutsideMap, "goal " + format_point(pg) + " lies outside the map");
  }
  if (blocked(cost, obstacles, ps)) {
    return failed(PlanStatus::kStartOccupied,
                  "start " + format_point(ps) + " is in an obstacle or unknown cell");
  }
  if (blocked(cost, obstacles, pg)) {
    return failed(PlanStatus::kGoalOccupied,
                  "goal " + format_point(pg) + " is in an obstacle or unknown cell");
  }
  for (std::size_t i = 0; i < via.size(); ++i) {
    auto name = [&] { return "via[" + std::to_string(i) + "] " + format_point(via[i]); };
    if (!geo.world_to_cell(via[i].x(), via[i].y())) {
      return failed(PlanStatus::kInvalidVia, name() + " lies outside the map");
    }
    if (blocked(cost, obstacles, via[i])) {
      return failed(PlanStatus::kInvalidVia, name() + " is in an obstacle or unknown cell");
    }
  }
  return std::nullopt;
}

namespace {

/// find_cusps' per-step bounds, reused by each thread's queries.
struct CuspScratch {
  std::vector<double> sum;
  std::vector<char> parallel;
};

// Not inlined (see grid_search.cpp's scratch()).
[[gnu::noinline]] CuspScratch& cusp_scratch() {
  thread_local CuspScratch s;
  return s;
}

/// The length of a path: the sum of its steps in order.
double path_length(const std::vector<Pose2D>& poses) {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double dx = poses[i].x - poses[i - 1].x, dy = poses[i].y - poses[i - 1].y;
    length += std::sqrt(dx * dx + dy * dy);
  }
  return length;
}

}  // namespace

std::vector<Eigen::Vector2d> find_cusps(const std::vector<Pose2D>& poses) {
  double length = 0.0;
  return find_cusps(poses, &length);
}

std::vector<Eigen::Vector2d> find_cusps(const std::vector<Pose2D>& poses, double* length_m) {
  return find_cusps(poses, {}, length_m);
}

std::vector<Eigen::Vector2d> find_cusps(const std::vector<Pose2D>& poses,
                                        const std::vector<StraightRun>& straight,
                                        double* length_m) {
  constexpr double kWindow_m = 0.5;
  const double kReverse = 0.75 * M_PI, kKink = 0.5 * M_PI;
  const std::size_t n = poses.size();
  std::vector<Eigen::Vector2d> out;
  if (n < 3) {
    *length_m = path_length(poses);
    return out;
  }
  auto at = [&](std::size_t i) { return Eigen::Vector2d(poses[i].x, poses[i].y); };
  auto step_dir = [&](std::size_t k) {
    return std::atan2(poses[k + 1].y - poses[k].y, poses[k + 1].x - poses[k].x);
  };
  // The turn from step k to step m, in [0, π].
  auto turn_of = [&](std::size_t k, std::size_t m) {
    const double turn = std::abs(step_dir(m) - step_dir(k));
    return turn > M_PI ? 2.0 * M_PI - turn : turn;
  };
  // Most steps cannot start a reversal, and that is shown without an angle: the unit step
  // directions u_k lie on the unit circle, the turn θ between two of them has the chord
  // |u_m − u_k| = 2 sin(θ/2), and a chord is at most the sum of the chords of the steps between
  // (the triangle inequality). sum[j] bounds the sum of the chords from step 0 to step j (a step
  // parallel to the one before, as along a straight, adds 1e-8: its turn is below 1e-9 rad). A
  // turn beyond kReverse needs a chord beyond 2 sin(3π/8), one beyond kKink a chord beyond √2;
  // below those (with a margin far above the rounding) the exact test is skipped, otherwise it
  // is the same.
  constexpr double kMargin = 1e-7;
  const double reverse_chord = 2.0 * std::sin(0.375 * M_PI) - kMargin;
  const double kink_chord = std::sqrt(2.0) - kMargin;
  const std::size_t steps = n - 1;
  CuspScratch& scratch = cusp_scratch();
  scratch.sum.resize(steps);  // every element is written below
  scratch.parallel.resize(steps);
  double* sum = scratch.sum.data();
  char* parallel = scratch.parallel.data();  // step j runs on along step j − 1
  const Pose2D* q = poses.data();
  double px = q[1].x - q[0].x, py = q[1].y - q[0].y, p2 = px * px + py * py;  // step j − 1
  // The path's length in the same pass: the steps' lengths summed in order, as path_length does.
  double length = std::sqrt(p2);
  sum[0] = 0.0;
  parallel[0] = 0;
  auto run = straight.begin();
  for (std::size_t j = 1; j < steps; ++j) {
    if (run != straight.end() && j == run->first + 1) {
      // Steps first + 1 … last − 1 of a straight run and the step before each lie on its line:
      // parallel, as the test below would find (to rounding); only their lengths are summed.
      const std::size_t end = std::min(run->last, steps);  // (steps up to pose last)
      ++run;
      if (j < end) {
        double sj = sum[j - 1];
        std::memset(parallel + j, 1, end - j);
        // Two steps at a time, their two square roots in one packet (the same sums of squares,
        // the same correctly rounded roots, added in order: the same length).
        for (; j + 1 < end; j += 2) {
          const Eigen::Array2d a0(q[j].x, q[j].y), a1(q[j + 1].x, q[j + 1].y),
              a2(q[j + 2].x, q[j + 2].y);
          const Eigen::Array2d d0 = (a1 - a0).square(), d1 = (a2 - a1).square();
          const Eigen::Array2d l = Eigen::Array2d(d0.x() + d0.y(), d1.x() + d1.y()).sqrt();
          length += l.x();
          length += l.y();
          sj += 1e-8;
          sum[j] = sj;
          sj += 1e-8;
          sum[j + 1] = sj;
        }
        for (; j < end; ++j) {
          const double dx = q[j + 1].x - q[j].x, dy = q[j + 1].y - q[j].y;
          length += std::sqrt(dx * dx + dy * dy);
          sj += 1e-8;
          sum[j] = sj;
        }
        --j;  // the last step of the run becomes the step before
        px = q[j + 1].x - q[j].x, py = q[j + 1].y - q[j].y, p2 = px * px + py * py;
        continue;
      }
    }
    const double dx = q[j + 1].x - q[j].x, dy = q[j + 1].y - q[j].y, d2 = dx * dx + dy * dy;
    length += std::sqrt(d2);
    const double dot = dx * px + dy * py, cross = dx * py - dy * px;
    const double norms2 = d2 * p2;  // (|d|·|prev|)²
    double chord = 4.0;             // a zero step: no bound
    char par = 0;
    if (norms2 > 0.0 && dot > 0.0 && cross * cross <= 1e-18 * norms2) {
      chord = 1e-8;
      par = 1;
    } else if (norms2 > 0.0) {
      // 2 − 2 cos θ; + 2e-8 for the rounding of a cosine near 1 (the bound must not fall short)
      chord = std::sqrt(std::max(0.0, 2.0 - 2.0 * dot / std::sqrt(norms2))) + 2e-8;
    }
    parallel[j] = par;
    sum[j] = sum[j - 1] + chord;
    px = dx, py = dy, p2 = d2;
  }
  *length_m = length;
  std::size_t far = 0;  // the first step m ≥ k + 2 whose chord sum from k reaches reverse_chord
  std::size_t out_of_window = 0;  // a pose beyond k + 1 farther than kWindow_m from pose k + 1
  auto outside = [&](std::size_t m, std::size_t k) {
    const double dx = q[m].x - q[k + 1].x, dy = q[m].y - q[k + 1].y;
    return dx * dx + dy * dy > kWindow_m * kWindow_m;
  };
  // Along a straight (steps k … run_end each parallel to the one before) the poses advance
  // along a line: when the run goes on beyond the window of step k, nothing in it turns.
  std::size_t run_end = 0;
  std::size_t k = 0;
  while (k + 2 < n) {
    if (run_end < k) {
      // The next step not parallel to the one before (memchr: parallel holds 0 or 1).
      const void* stop = k + 1 < steps ? std::memchr(parallel + k + 1, 0, steps - k - 1) : nullptr;
      run_end = stop ? static_cast<std::size_t>(static_cast<const char*>(stop) - parallel) - 1
                     : steps - 1;
    }
    if (run_end > k && outside(run_end + 1, k)) {
      // Along the run the distance from pose k + 1 to pose run_end + 1 only shrinks as k grows:
      // the k whose window closes before run_end + 1 are a prefix, skipped at once (found from
      // the run's end: a window is about ten poses, the run often thousands).
      std::size_t last = run_end - 1;
      while (last > k && !outside(run_end + 1, last)) --last;
      k = last + 1;
      continue;
    }
    // Steps k and m (m after k, within the window): a turn beyond kReverse, or beyond kKink
    // from one step to the next, is a reversal at the start of step m.
    std::size_t hit = 0;
    const double chord1 = sum[k + 1] - sum[k];
    if (!(chord1 < kink_chord)) {
      if (turn_of(k, k + 1) > kKink) hit = k + 1;  // kReverse > kKink
    }
    if (hit == 0) {
      far = std::max(far, k + 2);
      // The first far on whose step the chord sum from k reaches reverse_chord: sum never
      // decreases, so the test holds up to it and fails from it on; found by doubling strides
      // and halving them (a straight adds 1e-8 a step: a scan would walk all of it).
      auto below = [&](std::size_t m) { return sum[m] - sum[k] < reverse_chord; };
      if (far + 1 < n && below(far)) {
        std::size_t lo = far, stride = 1;  // below(lo)
        while (lo + stride + 1 < n && below(lo + stride)) lo += stride, stride *= 2;
        for (; stride > 1; stride /= 2) {
          if (lo + stride / 2 + 1 < n && below(lo + stride / 2)) lo += stride / 2;
        }
        far = lo + 1;  // (below(lo), and lo + 1 fails the test or is n − 1)
      }
      // No step before `far` turns beyond kReverse from step k, so when a pose between k + 1
      // and far lies outside the window (the window closes before it), k starts no reversal.
      bool reachable = far + 1 < n;
      if (reachable) {
        // Any such pose will do: the last one found, or the next ones after it.
        out_of_window = std::max(out_of_window, k + 2);
        while (out_of_window < far && !outside(out_of_window, k)) ++out_of_window;
        reachable = !(out_of_window < far && outside(out_of_window, k));
      }
      for (std::size_t m = k + 2; reachable && m + 1 < n; ++m) {
        if (outside(m, k)) break;
        if (m < far) continue;
        if (turn_of(k, m) > kReverse) {
          hit = m;
          break;
        }
      }
    }
    if (hit == 0) {
      ++k;
      continue;
    }
    out.push_back(at(hit));
    k = hit;  // one reversal: go on once the path has left its window
    while (k + 2 < n && (at(k) - out.back()).norm() <= kWindow_m) ++k;
  }
  return out;
}

void finish_ok(const std::string& planner, PlanResult* r) {
  finish_ok(planner, path_length(r->poses), r);
}

void finish_ok(const std::string& planner, double length_m, PlanResult* r) {
  r->length_m = length_m;
  r->status = PlanStatus::kOk;
  std::ostringstream msg;
  msg << planner << ": " << r->poses.size() << " poses, " << r->length_m << " m";
  if (!r->fallback_legs.empty()) {
    msg << "; legs planned on the cost map (not served by the graph):";
    for (const int l : r->fallback_legs) msg << " " << l;
  }
  if (!r->unknown_legs.empty()) {
    msg << "; legs crossing unknown (unmapped) cells:";
    for (const int l : r->unknown_legs) msg << " " << l;
  }
  if (r->local_fallbacks > 0) {
    msg << "; smoothing kept the unsmoothed route on " << r->local_fallbacks
        << " stretch(es) near obstacles";
  } else if (r->repair_iterations > 0) {
    msg << "; smoothing refined " << r->repair_iterations << " time(s) near obstacles";
  }
  for (const std::string& w : r->warnings) msg << "; warning: " << w;
  r->message = msg.str();
}

std::pair<double, Eigen::Vector2d> tightest_turn(const std::vector<Pose2D>& poses) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d where = Eigen::Vector2d::Zero();
  std::size_t j = 0;
  double s = 0.0;  // arc length from pose i to pose j
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    if (j < i) j = i, s = 0.0;
    while (j + 1 < poses.size() && s < 0.3) {
      s += std::hypot(poses[j + 1].x - poses[j].x, poses[j + 1].y - poses[j].y);
      ++j;
    }
    if (s < 0.3) break;
    const double turn = std::abs(std::remainder(poses[j].yaw_rad - poses[i].yaw_rad, 2 * M_PI));
    if (turn > 1e-9 && s / turn < best) {
      best = s / turn;
      where = {poses[i].x, poses[i].y};
    }
    s -= std::hypot(poses[i + 1].x - poses[i].x, poses[i + 1].y - poses[i].y);
  }
  return {best, where};
}

}  // namespace agronav
