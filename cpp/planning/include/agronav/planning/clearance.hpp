// SPDX-License-Identifier: Apache-2.0
// A clearance field over the cost map: for every cell, the chessboard distance (in cells) to the
// nearest obstacle cell or the grid's border, computed once per planner. It answers "is this
// segment free?" with a few lookups away from obstacles, where the exact supercover walk is only
// needed next to them.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "agronav/core/grid.hpp"

namespace agronav {

/// The cell holding a map point, as GridGeometry::world_to_cell computes it (floor of the offset
/// divided by the resolution), by one multiplication: where the product lies within 1e-6 of a
/// cell border, the quotient decides, so the cell is always the same as world_to_cell's.
struct CellLocator {
  explicit CellLocator(const GridGeometry& g)
      : ox(g.origin_x_m), oy(g.origin_y_m), res(g.resolution_m), inv(1.0 / g.resolution_m),
        width(g.width), height(g.height) {}

  /// Floor of the offset in cells along one axis.
  double floor_cells(double offset) const {
    const double u = offset * inv;
    const double f = std::floor(u);
    const double frac = u - f;
    if (frac < 1e-6 || frac > 1.0 - 1e-6) return std::floor(offset / res);
    return f;
  }
  /// True (and the cell) when the point lies in the grid.
  bool cell(const Eigen::Vector2d& p, int* col, int* row) const {
    const double fc = floor_cells(p.x() - ox), fr = floor_cells(p.y() - oy);
    if (!(fc >= 0.0 && fr >= 0.0 && fc < width && fr < height)) return false;
    *col = static_cast<int>(fc);
    *row = static_cast<int>(fr);
    return true;
  }

  double ox, oy, res, inv;
  int width, height;
};

class ClearanceField {
 public:
  /// Distances are capped at kCap cells.
  static constexpr std::uint8_t kCap = 250;

  ClearanceField() = default;
  /// The field of a cost map under an obstacle model: 0 on obstacle cells, otherwise the
  /// chessboard distance to the nearest obstacle cell, cells outside the grid counting as
  /// obstacles (so a cell on the border has 1). Two raster passes.
  ClearanceField(const CostMap& cost, const ObstacleModel& obstacles);

  const ObstacleModel& obstacles() const { return obstacles_; }
  const GridGeometry& geometry() const { return geometry_; }
  bool empty() const { return data_.empty(); }
  /// The clearance of cell (col, row), which must lie in the grid [cells]: every cell closer
  /// than this in the chessboard metric is inside the grid and no obstacle.
  std::uint8_t at(int col, int row) const { return data_[geometry_.index(col, row)]; }

  /// Exactly segment_is_free(cost, a, b, obstacles()) for the cost map the field was built from:
  /// true when every cell the segment touches is inside the grid and no obstacle. The segment is
  /// crossed in strides as long as the clearance where each starts allows; next to an obstacle
  /// (clearance ≤ 2) the supercover walk decides.
  bool segment_free(const CostMap& cost, const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// True when the strides alone show the segment free with a cell to spare on every side (so
  /// any segment within a rounding error of it is free as well); false near obstacles.
  bool segment_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  std::size_t bytes() const { return data_.capacity(); }

 private:
  /// 1: free by strides; 0: an obstacle is near (or a is outside the grid), undecided.
  int stride_check(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  GridGeometry geometry_;
  ObstacleModel obstacles_;
  std::vector<std::uint8_t> data_;
};

/// The clearance fields a planner's smoother needs: one for its obstacle model and, when the map
/// has unknown cells the model blocks, one with them passable (a route whose grid legs had to
/// cross unknown cells is checked under that model).
class SmootherFields {
 public:
  SmootherFields(const CostMap& cost, const ObstacleModel& obstacles);
  /// The field built for this model, or nullptr (the smoother then walks the cost map).
  const ClearanceField* for_model(const ObstacleModel& obstacles) const;

 private:
  ClearanceField main_, unknown_passable_;
};

}  // namespace agronav
