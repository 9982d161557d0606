// SPDX-License-Identifier: Apache-2.0
// The paper's baselines behind one call: A* and Theta* on the whole cost map, and the RANSAC
// midline follower, answering the same queries as a Planner on the same map and obstacle model.
#pragma once

#include <string>
#include <vector>

#include "agronav/planning/planner.hpp"

namespace agronav {

/// Which planner answers a query.
enum class PlanMethod { kAgronav, kAStar, kThetaStar, kRansac };
const char* to_string(PlanMethod method);
/// "agronav", "astar", "thetastar" (or "theta_star"), "ransac"; anything else throws
/// std::invalid_argument.
PlanMethod plan_method_from_string(const std::string& s);

/// A path by the chosen method on the planner's map, with the planner's obstacle model and pose
/// spacing. kAgronav: planner.plan. kAStar / kThetaStar: each leg (start → via… → goal) by that
/// grid planner on the whole cost map, crossing unknown cells only where known ones give no
/// path (when the planner's fallback_allow_unknown allows it), not smoothed. kRansac:
/// ransac_midline_plan. Statuses and errors as Planner::plan.
PlanResult plan_with(const Planner& planner, PlanMethod method, const Pose2D& start,
                     const Pose2D& goal, const std::vector<Eigen::Vector2d>& via = {});

}  // namespace agronav
