// SPDX-License-Identifier: Apache-2.0
#include "agronav/eval/baselines.hpp"

#include <stdexcept>

#include "agronav/core/util.hpp"
#include "agronav/eval/ransac.hpp"
#include "agronav/planning/grid_leg.hpp"

namespace agronav {

const char* to_string(PlanMethod method) {
  switch (method) {
    case PlanMethod::kAgronav:
      return "agronav";
    case PlanMethod::kAStar:
      return "astar";
    case PlanMethod::kThetaStar:
      return "thetastar";
    case PlanMethod::kRansac:
      return "ransac";
  }
  return "unknown";
}

PlanMethod plan_method_from_string(const std::string& s) {
  if (s == "agronav") return PlanMethod::kAgronav;
  if (s == "astar") return PlanMethod::kAStar;
  if (s == "thetastar" || s == "theta_star") return PlanMethod::kThetaStar;
  if (s == "ransac") return PlanMethod::kRansac;
  throw std::invalid_argument("method '" + s + "' is not one of agronav, astar, thetastar, ransac");
}

namespace {

using detail::Clock;
using detail::ms_since;

/// Every leg by A* or Theta* on the whole cost map, resampled without smoothing.
PlanResult grid_baseline(const Planner& planner, bool use_astar, const Pose2D& start,
                         const Pose2D& goal, const std::vector<Eigen::Vector2d>& via) {
  const PlannerConfig& config = planner.config();
  const CostMap& cost = planner.map().cost;
  const auto t_total = Clock::now();
  const char* name = use_astar ? "astar" : "thetastar";
  if (auto refused = check_query(cost, config.obstacles, start, goal, via)) {
    refused->times.total_ms = ms_since(t_total);
    return *refused;
  }
  const GridLegPlanner grid(cost, config.obstacles, config.theta_star,
                            config.fallback_allow_unknown);
  std::vector<Eigen::Vector2d> points{{start.x, start.y}};
  points.insert(points.end(), via.begin(), via.end());
  points.push_back({goal.x, goal.y});
  PlanResult r;
  Polyline2D route;
  const auto t0 = Clock::now();
  for (std::size_t leg = 0; leg + 1 < points.size(); ++leg) {
    const auto piece = grid.plan(points[leg], points[leg + 1], 1e9, use_astar, true);
    if (!piece) {
      r.times.grid_search_ms = ms_since(t0);
      r.status = PlanStatus::kNoValidPath;
      r.message = std::string(name) + ": no path for leg " + std::to_string(leg);
      r.times.total_ms = ms_since(t_total);
      return r;
    }
    if (piece->used_unknown) r.unknown_legs.push_back(static_cast<int>(leg));
    for (const auto& p : piece->line) {
      if (route.empty() || (p - route.back()).norm() > 1e-9) route.push_back(p);
    }
  }
  r.times.grid_search_ms = ms_since(t0);
  const auto t1 = Clock::now();
  r.poses = resample_polyline(route, config.smoothing.resample_step_m);
  r.times.smoothing_ms = ms_since(t1);
  r.route = std::move(route);
  finish_ok(name, &r);
  r.times.total_ms = ms_since(t_total);
  return r;
}

}  // namespace

PlanResult plan_with(const Planner& planner, PlanMethod method, const Pose2D& start,
                     const Pose2D& goal, const std::vector<Eigen::Vector2d>& via) {
  switch (method) {
    case PlanMethod::kAgronav:
      return planner.plan(start, goal, via);
    case PlanMethod::kAStar:
    case PlanMethod::kThetaStar:
      return grid_baseline(planner, method == PlanMethod::kAStar, start, goal, via);
    case PlanMethod::kRansac: {
      const auto t0 = Clock::now();
      PlanResult r = ransac_midline_plan(planner.map(), start, goal, via, RansacConfig{},
                                         planner.config().obstacles,
                                         planner.config().smoothing.resample_step_m);
      r.times.total_ms = ms_since(t0);
      return r;
    }
  }
  throw std::invalid_argument("plan_with: unknown method");
}

}  // namespace agronav
