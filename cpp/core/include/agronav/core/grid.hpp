// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "agronav/core/fields.hpp"

namespace agronav {

/// Placement of a 2D grid in the map frame, as nav_msgs/OccupancyGrid: cell (col, row) covers
/// x ∈ [origin_x + col·res, origin_x + (col+1)·res), y likewise from origin_y; row 0 is the bottom
/// (lowest y) row. Images are stored top row first, so readers and writers flip rows.
struct GridGeometry {
  int width = 0;                ///< number of columns (cells along +x)
  int height = 0;               ///< number of rows (cells along +y)
  double resolution_m = 0.05;   ///< edge length of one square cell [m]
  double origin_x_m = 0.0;      ///< map-frame x of the lower-left corner of cell (0, 0) [m]
  double origin_y_m = 0.0;      ///< map-frame y of the lower-left corner of cell (0, 0) [m]
  double origin_yaw_rad = 0.0;  ///< kept for map_server compatibility; agronav requires 0

  std::size_t size() const { return static_cast<std::size_t>(width) * height; }
  bool in_bounds(int col, int row) const {
    return col >= 0 && row >= 0 && col < width && row < height;
  }
  /// The cell that holds a map-frame point, or nothing when the point lies outside the grid.
  /// Inline: the planner calls it for every pose it checks.
  std::optional<Eigen::Vector2i> world_to_cell(double x_m, double y_m) const {
    const double fc = std::floor((x_m - origin_x_m) / resolution_m);
    const double fr = std::floor((y_m - origin_y_m) / resolution_m);
    if (!(fc >= 0.0 && fr >= 0.0 && fc < width && fr < height)) return std::nullopt;
    return Eigen::Vector2i(static_cast<int>(fc), static_cast<int>(fr));
  }
  /// Map-frame centre of a cell [m].
  Eigen::Vector2d cell_center(int col, int row) const {
    return {origin_x_m + (col + 0.5) * resolution_m, origin_y_m + (row + 0.5) * resolution_m};
  }
  std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * width + col; }
  bool operator==(const GridGeometry& o) const;
};

/// A grid of values in row-major order, row 0 at the bottom.
template <typename T>
struct Grid {
  GridGeometry geometry;
  std::vector<T> data;  ///< geometry.size() values, index = row · width + col

  Grid() = default;
  Grid(const GridGeometry& g, T fill) : geometry(g), data(g.size(), fill) {}
  T& at(int col, int row) { return data[geometry.index(col, row)]; }
  const T& at(int col, int row) const { return data[geometry.index(col, row)]; }
};

/// Occupancy in nav_msgs/OccupancyGrid values: 0 free … 100 occupied, −1 unknown.
using OccupancyGrid = Grid<std::int8_t>;
/// Costs in Nav2 costmap values (see namespace cost).
using CostMap = Grid<std::uint8_t>;

namespace occupancy {
constexpr std::int8_t kFree = 0;
constexpr std::int8_t kOccupied = 100;
constexpr std::int8_t kUnknown = -1;
}  // namespace occupancy

/// Nav2's costmap value conventions (nav2_costmap_2d/cost_values.hpp).
namespace cost {
constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kMaxNonObstacle = 252;
constexpr std::uint8_t kInscribed = 253;
constexpr std::uint8_t kLethal = 254;
constexpr std::uint8_t kUnknown = 255;
}  // namespace cost

/// Which cost-map cells are obstacles: the one obstacle model that every search, check and
/// smoother of a query shares (Nav2's lethal_from and allow_unknown).
struct ObstacleModel {
  std::uint8_t lethal_from = cost::kInscribed;  ///< cells with cost ≥ this are obstacles
  bool allow_unknown = false;                   ///< treat unknown (255) cells as passable

  /// True when a cell of value v may not be entered.
  bool blocks(std::uint8_t v) const {
    return v == cost::kUnknown ? !allow_unknown : v >= lethal_from;
  }
  bool operator==(const ObstacleModel& o) const {
    return lethal_from == o.lethal_from && allow_unknown == o.allow_unknown;
  }
};

template <>
struct ConfigFields<ObstacleModel> {
  static constexpr const char* name = "ObstacleModel";
  static constexpr auto fields = std::make_tuple(
      field("lethal_from", &ObstacleModel::lethal_from,
            "cells with cost >= this are obstacles (Nav2: 253, inscribed)"),
      field("allow_unknown", &ObstacleModel::allow_unknown,
            "treat unknown (255) cells as passable"));
};

/// Fractions of free (value 0), occupied (value ≥ occupied_min) and unknown (−1) cells; cells with
/// intermediate values count in none of the three.
struct OccupancyStats {
  double free = 0.0;
  double occupied = 0.0;
  double unknown = 0.0;
};
OccupancyStats occupancy_stats(const OccupancyGrid& grid, int occupied_min = 65);

}  // namespace agronav
