// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/mapping/ground.hpp"
#include "agronav/mapping/trunks.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// Settings of the occupancy grid and the linear cost map.
struct GridConfig {
  double resolution_m = 0.05;       ///< cell size [m]
  double obstacle_min_m = 0.3;      ///< lower edge of the obstacle band above local ground;
                                    ///< grass and clutter below it are traversable [m]
  double obstacle_max_m = 2.0;      ///< upper edge of the obstacle band above local ground [m]
  double max_ground_depth_m = 0.5;  ///< points deeper below the local ground are noise and
                                    ///< ignored (they do not make a cell seen) [m]
  double margin_m = 2.0;            ///< border added around the data's extent (unknown) [m]
  double d_max_m = 1.0;             ///< cost falls linearly from 254 to 0 at this distance [m]
  int min_obstacle_points = 1;      ///< band points in a cell that make it occupied
  int min_blob_points = 3;          ///< occupied 8-connected blobs with fewer band points in all
                                    ///< are stray returns and are cleared (1 keeps every blob)
  double seen_dilation_m = 0.1;     ///< "seen" grown by this radius: ground-sampling gaps are
                                    ///< free, not unknown (0 turns it off) [m]
  double trunk_radius_m = 0.1;      ///< disc drawn for a tree given without a radius [m]
  double line_half_width_m = 0.15;  ///< half width of a surveyed tree line drawn as occupied [m]
};

/// The occupancy value at or above which a cell counts as an obstacle for the cost map (as
/// map_server's occupied_thresh 0.65).
constexpr int kOccupiedMin = 65;

/// Occupancy from the points of the obstacle band, in one pass over the cloud. The grid covers
/// the cloud's XY extent plus `margin_m`, its origin on a multiple of the resolution. A cell is
///  - occupied (100) where at least `min_obstacle_points` points have a height above the local
///    ground in [obstacle_min_m, obstacle_max_m], unless the cell's 8-connected blob of such
///    cells holds fewer than `min_blob_points` band points in all (isolated outliers);
///  - free (0) where the cloud saw the ground (points below the band, at most
///    `max_ground_depth_m` under the local ground) and the cell is not
///    occupied; the seen mask (ground or band points) is first dilated by `seen_dilation_m`, so
///    that the sampling gaps between the ground points of a sparse cloud are free, not unknown;
///  - unknown (−1) elsewhere (no data, or only points above the band, such as canopy).
/// Non-finite points are skipped. Throws std::invalid_argument for an empty cloud, inconsistent
/// settings or a grid too large for the resolution.
/// The cloud is read in place (a PointCloud or a mapped (N, 3) float array, no copy).
OccupancyGrid build_occupancy(const Eigen::Ref<const PointCloud>& cloud, const GroundModel& ground,
                              const GridConfig& config = {});

/// Marks a disc per trunk occupied (its radius, or `default_radius_m` when it has none; at least
/// the cell that holds its centre). A cloud shows a trunk's surface, never its inside: build_map
/// fills the detected trunks so that they are solid in the occupancy and lethal in the cost.
void mark_trunks(OccupancyGrid* grid, const std::vector<Trunk>& trunks, double default_radius_m);

/// Linear cost with d the Euclidean distance from the centre of a cell to the centre of the
/// nearest occupied cell (occupancy ≥ kOccupiedMin) by OpenCV's exact distance transform:
///   cost = 254 (lethal)                                   at occupied cells (d = 0),
///   cost = min(252, round(254 · (1 − d / d_max)))         for 0 < d < d_max,
///   cost = 0                                              for d ≥ d_max,
///   cost = 255                                            at unknown cells (occupancy < 0).
/// 253 (inscribed) is not produced. A grid without occupied cells costs 0 wherever known.
/// Throws std::invalid_argument for a non-positive d_max or an inconsistent grid.
CostMap build_costmap(const OccupancyGrid& occupancy, double d_max_m = 1.0);

/// The linear cost formula above for one distance [m] (d = 0 gives 254).
std::uint8_t linear_cost(double d_m, double d_max_m);

/// Occupancy for inputs without a cloud: a grid over `extent_min`..`extent_max` plus `margin_m`,
/// free everywhere (the surveyed block is taken as traversable), with a disc per trunk (its
/// radius, or `trunk_radius_m` when it has none) and a band of `line_half_width_m` along each
/// polyline marked occupied. Throws std::invalid_argument for inconsistent settings.
OccupancyGrid rasterize_occupancy(const std::vector<Trunk>& trunks,
                                  const std::vector<Polyline2D>& lines,
                                  const Eigen::Vector2d& extent_min,
                                  const Eigen::Vector2d& extent_max, const GridConfig& config = {});

}  // namespace agronav
