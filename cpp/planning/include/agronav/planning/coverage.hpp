// SPDX-License-Identifier: Apache-2.0
// Coverage routes: every selected corridor driven once, end to end, joined by headland turns the
// robot can drive (Dubins forward only, Reeds–Shepp with reversing), in an order chosen for the
// robot's turning circle.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agronav/core/types.hpp"
#include "agronav/mapping/graph.hpp"
#include "agronav/planning/plan_result.hpp"

namespace agronav {

/// The order in which a coverage route drives its corridors.
enum class CoverageOrder {
  kSnake,     ///< the next corridor over, block by block
  kSkip,      ///< every (skip + 1)-th corridor first, then the ones left (alternate-row work)
  kShortest,  ///< least headland travel: exact up to exact_max_corridors, a heuristic above
  kGiven,     ///< the order of CoverageRequest::corridors
};
const char* to_string(CoverageOrder order);
/// "snake", "skip:N", "shortest" or "given" (skip's N into *skip); throws std::invalid_argument
/// naming the text otherwise.
CoverageOrder parse_coverage_order(const std::string& text, int* skip);

/// What a pose of a coverage route is part of.
enum class SegmentKind : std::uint8_t {
  kRow = 0,      ///< driving a corridor end to end
  kTurn = 1,     ///< a headland turn from one corridor into the next
  kTransit = 2,  ///< from the start, to the goal, or between corridors that no turn joins
};
const char* to_string(SegmentKind kind);

/// Which corridors to cover and how.
struct CoverageRequest {
  std::vector<int> corridors;  ///< corridor ids to visit (kGiven: in this order); empty: all
  std::vector<int> blocks;     ///< or every corridor of these blocks (corridor_blocks)
  Polyline2D region;           ///< or every corridor whose centerline midpoint lies inside [m]
  CoverageOrder order = CoverageOrder::kSnake;
  int skip = 1;                   ///< kSkip: corridors skipped between two driven one after another
  std::optional<Pose2D> goal;     ///< where the route ends after the last corridor
  double min_turning_radius_m = -1.0;  ///< < 0: the planner's min_turning_radius_m [m]
  bool allow_reverse = false;     ///< turns may reverse (Reeds–Shepp: three-point turns)
  int exact_max_corridors = 10;   ///< kShortest is solved exactly up to this many corridors
};

/// The route's figures.
struct CoverageMetrics {
  double row_length_m = 0.0;       ///< driven inside the corridors [m]
  double turn_length_m = 0.0;      ///< in headland turns [m]
  double transit_length_m = 0.0;   ///< to the first corridor, from the last, between blocks [m]
  double row_share = 0.0;          ///< row_length_m over the whole length
  int turns = 0;                   ///< headland turns
  int transits = 0;                ///< joins that are not a single turn (a route over the graph)
  double min_turn_radius_m = 0.0;  ///< tightest turn of the route (tightest_turn) [m]
  double order_cost_m = 0.0;       ///< the order's estimated headland travel, what kShortest minimises [m]
};

/// A coverage route: the poses of a PlanResult, and for each pose its corridor (−1 outside
/// one) and segment kind.
struct CoverageResult : PlanResult {
  std::vector<int> pose_corridor;
  std::vector<SegmentKind> pose_kind;
  std::vector<int> order;       ///< the corridors in the order driven
  std::vector<int> directions;  ///< +1: along the corridor's node order, −1 against it
  CoverageMetrics metrics;
};

/// The graph's corridors as blocks: runs of corridors side by side (each shares a row with the
/// next), in order across the rows. Every corridor is in exactly one block.
std::vector<std::vector<int>> corridor_blocks(const TopoGraph& graph);

}  // namespace agronav
