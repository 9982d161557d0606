// SPDX-License-Identifier: Apache-2.0
// Grid planners on a Nav2 cost map: the A* and Theta* baselines of agronav, also used by the
// Planner for the off-graph entry and exit segments and for legs the graph cannot serve.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "agronav/core/grid.hpp"

namespace agronav {

/// 8-connected grid A* with the cost model of Nav2's default planner, NavFn
/// (nav2_navfn_planner). NavFn maps a costmap value c ∈ [0, 252] to the cell cost
/// int(50 + 0.8·c) (COST_NEUTRAL 50, COST_FACTOR 0.8) and treats 253/254 as impassable; 255 is
/// impassable unless allow_unknown, when it costs 253. agronav uses that cell cost normalised by
/// COST_NEUTRAL, so a step of length L (1 or √2 cells) into a cell of value c costs
/// L · int(50 + 0.8·c) / 50, and free space costs exactly its length. NavFn is chosen over Smac 2D
/// because it is Nav2's default GlobalPlanner. NavFn propagates 4-connected and so never cuts a
/// corner; in the 8-connected form a diagonal step is allowed only when both orthogonal
/// neighbours are passable. Heuristic: the octile distance (admissible and consistent, since every
/// step costs at least its length), so the returned path has minimal cost under this model.
/// A* takes only the ObstacleModel: cells of cost ≥ min(lethal_from, 253) are blocked, unknown
/// cells are passable at NavFn's cost 253 when allow_unknown.

/// Theta* with nav2_theta_star_planner's semantics (the rolling version with PR #5865's raw
/// costs): Lazy Theta* on 8-connected cells; a step into cell c costs
/// w_euc_cost·L + w_traversal_cost·(c/252)² (charged per step, lengths in cells); on expansion a
/// node is re-parented to its grandparent when the line of sight between them is free and
/// cheaper; the line-of-sight cost is w_euc_cost·(chord length) plus the traversal term of every
/// cell the line enters. The line of sight is a Bresenham walk that fails on an obstacle and, at
/// each diagonal step, also checks both orthogonal cells (PR #5908), so it covers every cell the
/// chord passes through; a diagonal neighbour step is likewise refused unless both orthogonal
/// neighbours are free (the fix for Nav2 issue #5863, where Theta* clipped lethal cells).
/// Heuristic: min(w_euc_cost, 1)·Euclidean distance, as Nav2.
/// Which cells are blocked comes from the ObstacleModel (unknown cells, when passable, are
/// charged as 253).
struct ThetaStarConfig {
  double w_euc_cost = 1.0;        ///< weight of the Euclidean step length [per cell]
  double w_traversal_cost = 2.0;  ///< weight of (cost / 252)² per step
};

template <>
struct ConfigFields<ThetaStarConfig> {
  static constexpr const char* name = "ThetaStarConfig";
  static constexpr auto fields = std::make_tuple(
      field("w_euc_cost", &ThetaStarConfig::w_euc_cost,
            "weight of the Euclidean step length [per cell]"),
      field("w_traversal_cost", &ThetaStarConfig::w_traversal_cost,
            "weight of (cost / 252)^2 per step"));
};

/// A path of cells (col, row) from start to goal, or nothing when none exists. A* returns every
/// cell; Theta* returns the any-angle vertices (consecutive vertices see each other).
using CellPath = std::vector<Eigen::Vector2i>;

/// An inclusive rectangle of cells a search is restricted to.
struct CellWindow {
  int col_min = 0;
  int row_min = 0;
  int col_max = -1;  ///< inclusive
  int row_max = -1;  ///< inclusive
};

/// A limit on the cells a search may expand, shared by every search it is passed to (a query's
/// grid legs, say). A search that would expand more stops and returns nothing, with `exceeded`
/// set, so a caller can tell a spent budget from the absence of a path.
struct SearchBudget {
  std::size_t max_expansions = std::numeric_limits<std::size_t>::max();
  std::size_t used = 0;   ///< cells expanded so far
  bool exceeded = false;  ///< some search stopped on the limit

  /// Counts one expansion; false once the limit is passed.
  bool spend() {
    if (++used <= max_expansions) return true;
    exceeded = true;
    return false;
  }
};

/// The whole grid as a window.
CellWindow full_window(const GridGeometry& g);
/// The bounding box of two cells grown by margin cells, clipped to the grid.
CellWindow window_around(const GridGeometry& g, const Eigen::Vector2i& a, const Eigen::Vector2i& b,
                         int margin_cells);

/// Both searches treat the start cell as passable (as Nav2 clears it) and return nothing when the
/// goal cell is blocked or unreachable. Throws std::invalid_argument when the cost map is empty,
/// or the start or goal lies outside the grid (or the window).
std::optional<CellPath> astar(const CostMap& cost, const Eigen::Vector2i& start,
                              const Eigen::Vector2i& goal, const ObstacleModel& obstacles = {});
std::optional<CellPath> astar(const CostMap& cost, const Eigen::Vector2i& start,
                              const Eigen::Vector2i& goal, const ObstacleModel& obstacles,
                              const CellWindow& window, SearchBudget* budget = nullptr);
std::optional<CellPath> theta_star(const CostMap& cost, const Eigen::Vector2i& start,
                                   const Eigen::Vector2i& goal, const ThetaStarConfig& config = {},
                                   const ObstacleModel& obstacles = {});
std::optional<CellPath> theta_star(const CostMap& cost, const Eigen::Vector2i& start,
                                   const Eigen::Vector2i& goal, const ThetaStarConfig& config,
                                   const ObstacleModel& obstacles, const CellWindow& window,
                                   SearchBudget* budget = nullptr);

/// A*'s cost of one step into a cell of value c under the NavFn model, or a negative value when
/// the cell is blocked. diagonal: a √2 step.
double astar_step_cost(std::uint8_t c, bool diagonal, const ObstacleModel& obstacles = {});
/// The cost of a cell path under A*'s model (consecutive cells must be 8-neighbours).
double astar_path_cost(const CostMap& cost, const CellPath& path,
                       const ObstacleModel& obstacles = {});

/// True when the segment between two map points [m] passes only through passable cells: every
/// cell the segment touches (an exact supercover, both cells where it runs along a cell border
/// or through a corner) is inside the grid and not blocked by the obstacle model.
bool segment_is_free(const CostMap& cost, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const ObstacleModel& obstacles = {});
/// Every cell (col, row) the segment touches, in order, as segment_is_free walks them (cells
/// outside the grid included).
std::vector<Eigen::Vector2i> segment_cells(const GridGeometry& g, const Eigen::Vector2d& a,
                                           const Eigen::Vector2d& b);

/// Calls visit(col, row) for every cell the segment between two map points [m] touches, in
/// order (the supercover of segment_cells); stops early and returns false when visit does.
/// Throws std::invalid_argument when an end point is not finite or lies more than 2^29 cells from
/// the grid's origin (cell indices would overflow).
template <typename Visit>
bool for_each_segment_cell(const GridGeometry& g, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b, Visit&& visit) {
  const double ux0 = (a.x() - g.origin_x_m) / g.resolution_m;
  const double uy0 = (a.y() - g.origin_y_m) / g.resolution_m;
  const double ux1 = (b.x() - g.origin_x_m) / g.resolution_m;
  const double uy1 = (b.y() - g.origin_y_m) / g.resolution_m;
  constexpr double kMaxCells = 536870912.0;  // 2^29: every cell difference fits in an int
  for (const double u : {ux0, uy0, ux1, uy1}) {
    if (!(std::abs(u) <= kMaxCells)) {
      throw std::invalid_argument(
          "segment cells: an end point is not finite or lies too far from the grid");
    }
  }
  int cx = static_cast<int>(std::floor(ux0)), cy = static_cast<int>(std::floor(uy0));
  const int ex = static_cast<int>(std::floor(ux1)), ey = static_cast<int>(std::floor(uy1));
  const double dx = ux1 - ux0, dy = uy1 - uy0;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kEps = 1e-9;
  const double tdx = dx != 0.0 ? std::abs(1.0 / dx) : kInf;
  const double tdy = dy != 0.0 ? std::abs(1.0 / dy) : kInf;
  double tmx = dx > 0 ? (cx + 1 - ux0) * tdx : (dx < 0 ? (ux0 - cx) * tdx : kInf);
  double tmy = dy > 0 ? (cy + 1 - uy0) * tdy : (dy < 0 ? (uy0 - cy) * tdy : kInf);
  // A segment running exactly along a cell border touches the cells on both sides.
  const bool on_x_border = dx == 0.0 && ux0 == std::floor(ux0);
  const bool on_y_border = dy == 0.0 && uy0 == std::floor(uy0);
  auto emit = [&](int c, int r) {
    if (!visit(c, r)) return false;
    if (on_x_border && !visit(c - 1, r)) return false;
    if (on_y_border && !visit(c, r - 1)) return false;
    return true;
  };
  if (!emit(cx, cy)) return false;
  int steps = std::abs(ex - cx) + std::abs(ey - cy);
  while (steps > 0) {
    if (steps >= 2 && std::abs(tmx - tmy) < kEps) {
      // Through a corner: both orthogonal cells touch the segment.
      if (!emit(cx + sx, cy) || !emit(cx, cy + sy)) return false;
      cx += sx;
      cy += sy;
      tmx += tdx;
      tmy += tdy;
      steps -= 2;
    } else if (tmx < tmy) {
      cx += sx;
      tmx += tdx;
      --steps;
    } else {
      cy += sy;
      tmy += tdy;
      --steps;
    }
    if (!emit(cx, cy)) return false;
  }
  return true;
}

}  // namespace agronav
