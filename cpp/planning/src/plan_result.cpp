// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/plan_result.hpp"

#include <cmath>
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
    const std::string name = "via[" + std::to_string(i) + "] " + format_point(via[i]);
    if (!geo.world_to_cell(via[i].x(), via[i].y())) {
      return failed(PlanStatus::kInvalidVia, name + " lies outside the map");
    }
    if (blocked(cost, obstacles, via[i])) {
      return failed(PlanStatus::kInvalidVia, name + " is in an obstacle or unknown cell");
    }
  }
  return std::nullopt;
}

std::vector<Eigen::Vector2d> find_cusps(const std::vector<Pose2D>& poses) {
  constexpr double kWindow_m = 0.5;
  const double kReverse = 0.75 * M_PI, kKink = 0.5 * M_PI;
  auto at = [&](std::size_t i) { return Eigen::Vector2d(poses[i].x, poses[i].y); };
  std::vector<double> dirs(poses.size() > 1 ? poses.size() - 1 : 0);
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    dirs[k] = std::atan2(poses[k + 1].y - poses[k].y, poses[k + 1].x - poses[k].x);
  }
  auto step_dir = [&](std::size_t k) { return dirs[k]; };
  std::vector<Eigen::Vector2d> out;
  std::size_t k = 0;
  while (k + 2 < poses.size()) {
    // Steps k and m (m after k, within the window): a turn beyond kReverse, or beyond kKink
    // from one step to the next, is a reversal at the start of step m.
    std::size_t hit = 0;
    for (std::size_t m = k + 1; m + 1 < poses.size(); ++m) {
      if ((at(m) - at(k + 1)).squaredNorm() > kWindow_m * kWindow_m) break;
      double turn = std::abs(step_dir(m) - step_dir(k));
      if (turn > M_PI) turn = 2.0 * M_PI - turn;
      if (turn > kReverse || (m == k + 1 && turn > kKink)) {
        hit = m;
        break;
      }
    }
    if (hit == 0) {
      ++k;
      continue;
    }
    out.push_back(at(hit));
    k = hit;  // one reversal: go on once the path has left its window
    while (k + 2 < poses.size() && (at(k) - out.back()).norm() <= kWindow_m) ++k;
  }
  return out;
}

void finish_ok(const std::string& planner, PlanResult* r) {
  r->length_m = 0.0;
  for (std::size_t i = 1; i < r->poses.size(); ++i) {
    const double dx = r->poses[i].x - r->poses[i - 1].x, dy = r->poses[i].y - r->poses[i - 1].y;
    r->length_m += std::sqrt(dx * dx + dy * dy);
  }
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

}  // namespace agronav
