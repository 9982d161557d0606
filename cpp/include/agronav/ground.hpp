// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agronav/types.hpp"

namespace agronav {

/// Settings of the local-ground estimate.
struct GroundConfig {
  double cell_m = 1.0;         ///< size of the ground grid's cells [m]
  double max_slope = 0.5;      ///< steepest ground the estimate follows [rise / run]
};

/// The terrain under the orchard as a grid of local ground heights, so that "height above the
/// ground" holds on slopes and undulating ground. Cells without data take the nearest estimate.
struct GroundModel {
  double origin_x_m = 0.0;     ///< lower-left corner of cell (0, 0) [m]
  double origin_y_m = 0.0;
  double cell_m = 1.0;         ///< [m]
  int width = 0;               ///< cells along +x
  int height = 0;              ///< cells along +y
  std::vector<float> z_m;      ///< ground height per cell, row-major, row 0 = lowest y [m]

  /// Ground height at a map-frame point, bilinearly interpolated, clamped at the border [m].
  double height_at(double x_m, double y_m) const;
};

/// Estimates the ground under a cloud (see ground.cpp for the method).
GroundModel estimate_ground(const PointCloud& cloud, const GroundConfig& config = {});

}  // namespace agronav
