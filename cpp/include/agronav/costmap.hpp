// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "agronav/grid.hpp"
#include "agronav/ground.hpp"
#include "agronav/types.hpp"

namespace agronav {

/// Settings of the occupancy grid and the linear cost map.
struct GridConfig {
  double resolution_m = 0.05;        ///< cell size [m]
  double obstacle_min_m = 0.15;      ///< lower edge of the obstacle band above local ground [m]
  double obstacle_max_m = 2.0;       ///< upper edge of the obstacle band above local ground [m]
  double margin_m = 2.0;             ///< free border added around the cloud's extent [m]
  double d_max_m = 1.0;              ///< cost falls linearly from 254 to 0 at this distance [m]
};

/// Occupancy from the points of the obstacle band: occupied where band points fall, free where
/// the cloud saw ground, unknown where there is no data.
OccupancyGrid build_occupancy(const PointCloud& cloud, const GroundModel& ground,
                              const GridConfig& config = {});

/// Linear cost: 254 at occupied cells, 254·(1 − d/d_max) beyond (capped at 252), 0 from d_max
/// on; unknown cells stay 255. Distances by OpenCV's exact Euclidean distance transform.
CostMap build_costmap(const OccupancyGrid& occupancy, double d_max_m = 1.0);

}  // namespace agronav
