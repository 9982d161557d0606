// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "agronav/orchard_map.hpp"
#include "agronav/types.hpp"

namespace agronav {

/// Outcome of a query, in the spirit of Nav2's ComputePathToPose error codes.
enum class PlanStatus {
  kOk,
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartOccupied,
  kGoalOccupied,
  kInvalidVia,
  kNoValidPath,
};
const char* to_string(PlanStatus status);

/// Which planner answers a query.
enum class PlanMethod { kAgronav, kAStar, kThetaStar, kRansac };
const char* to_string(PlanMethod method);
PlanMethod plan_method_from_string(const std::string& s);

/// Settings of the online stage.
struct PlannerConfig {
  double resample_step_m = 0.05;     ///< spacing of the output poses [m]
};

/// Wall time of each stage of one query [ms].
struct StageTimes {
  double snap_ms = 0.0;
  double graph_search_ms = 0.0;
  double entry_exit_ms = 0.0;
  double smoothing_ms = 0.0;
  double total_ms = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoValidPath;
  std::string message;
  std::vector<Pose2D> poses;         ///< every resample_step_m along the path
  double length_m = 0.0;
  StageTimes times;
  std::vector<int> fallback_legs;    ///< legs (0 = start → first via) planned on the grid

  bool ok() const { return status == PlanStatus::kOk; }
};

/// The row-centered planner over a built OrchardMap. Immutable after construction; plan() is
/// const and safe to call from several threads at once.
class Planner {
 public:
  explicit Planner(std::shared_ptr<const OrchardMap> map, PlannerConfig config = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  PlanResult plan(const Pose2D& start, const Pose2D& goal,
                  const std::vector<Eigen::Vector2d>& via = {},
                  PlanMethod method = PlanMethod::kAgronav) const;

  const OrchardMap& map() const;
  const PlannerConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agronav
