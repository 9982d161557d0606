// SPDX-License-Identifier: Apache-2.0
#include "agronav/core/grid.hpp"

#include <cmath>

namespace agronav {

bool GridGeometry::operator==(const GridGeometry& o) const {
  return width == o.width && height == o.height && resolution_m == o.resolution_m &&
         origin_x_m == o.origin_x_m && origin_y_m == o.origin_y_m &&
         origin_yaw_rad == o.origin_yaw_rad;
}

OccupancyStats occupancy_stats(const OccupancyGrid& grid, int occupied_min) {
  OccupancyStats s;
  if (grid.data.empty()) return s;
  std::size_t n_free = 0, n_occ = 0, n_unknown = 0;
  for (const std::int8_t v : grid.data) {
    if (v < 0) {
      ++n_unknown;
    } else if (v == 0) {
      ++n_free;
    } else if (v >= occupied_min) {
      ++n_occ;
    }
  }
  const double n = static_cast<double>(grid.data.size());
  s.free = n_free / n;
  s.occupied = n_occ / n;
  s.unknown = n_unknown / n;
  return s;
}

}  // namespace agronav
