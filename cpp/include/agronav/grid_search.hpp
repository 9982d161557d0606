// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "agronav/grid.hpp"

namespace agronav {

/// Grid A* with Nav2's cost models on a Nav2 cost map; 8-connected.
struct AStarConfig {
  bool allow_unknown = false;        ///< treat 255 cells as traversable
  std::uint8_t lethal_from = 253;    ///< cells with cost ≥ this are blocked
};

/// Theta* with nav2_theta_star_planner's semantics.
struct ThetaStarConfig {
  double w_euc_cost = 1.0;           ///< weight of Euclidean step length
  double w_traversal_cost = 2.0;     ///< weight of (cost / 252)² per step
  bool allow_unknown = false;
  std::uint8_t lethal_from = 253;
};

/// A path of cells from start to goal, or nothing when none exists.
using CellPath = std::vector<Eigen::Vector2i>;

std::optional<CellPath> astar(const CostMap& cost, const Eigen::Vector2i& start,
                              const Eigen::Vector2i& goal, const AStarConfig& config = {});
std::optional<CellPath> theta_star(const CostMap& cost, const Eigen::Vector2i& start,
                                   const Eigen::Vector2i& goal, const ThetaStarConfig& config = {});

}  // namespace agronav
