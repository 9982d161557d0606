// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/mapping/ground.hpp"
#include "agronav/mapping/trunks.hpp"
#include "agronav/core/fields.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// Settings of the occupancy grid and the linear cost map.
struct GridConfig {
  double resolution_m = 0.05;       ///< cell size [m]
  double obstacle_min_m = 0.3;      ///< lower edge of the obstacle band above local ground;
                                    ///< grass and clutter below it are traversable [m]
  double obstacle_max_m = 1.5;      ///< upper edge of the obstacle band above local ground: the
                                    ///< robot's height with its sensors plus clearance. Canopy
                                    ///< above it overhangs the robot and is no obstacle [m]
  double max_ground_depth_m = 0.5;  ///< points deeper below the local ground are noise and
                                    ///< ignored (they do not make a cell seen) [m]
  double margin_m = 2.0;            ///< border added around the data's extent (unknown) [m]
  double crop_margin_m = 10.0;      ///< build_map: the grid covers the orchard (its rows' trunks
                                    ///< and graph) grown by this (the headlands); farther points
                                    ///< (far structures, stray returns, trunks in no row) are
                                    ///< cropped and counted (0: no crop) [m]
  double d_max_m = 1.0;             ///< cost falls linearly from 254 to 0 at this distance [m]
  int min_obstacle_points = 1;      ///< band points in a cell that make it occupied
  int min_blob_points = 3;          ///< occupied 8-connected blobs with fewer band points in all
                                    ///< are stray returns and are cleared (1 keeps every blob)
  double seen_dilation_m = 0.1;     ///< "seen" grown by at least this radius: ground-sampling
                                    ///< gaps are free, not unknown (0 turns it off) [m]
  double seen_spacing_factor = 2.0;  ///< ... and by at least this many times the measured ground
                                     ///< point spacing, so that a sparse cloud's gaps close at
                                     ///< its own scale (0 turns it off)
  double max_seen_radius_m = 1.0;   ///< the grown radius never exceeds this [m]
  double max_hole_m2 = 9.0;         ///< unseen patches up to this area, enclosed by seen or
                                    ///< occupied cells, are gaps in the survey: free (0: none) [m²]
  double seen_closing_m = 1.0;      ///< the seen mask is closed (dilated, then eroded) by this
                                    ///< radius: gaps narrower than twice it between seen cells
                                    ///< are free, also where they open to the unsurveyed land;
                                    ///< 1 m, the ground model's cell (0 turns it off) [m]
  double trunk_radius_m = 0.1;      ///< disc drawn for a tree given without a radius [m]
  double line_half_width_m = 0.15;  ///< half width of a surveyed tree line drawn as occupied [m]
};

template <>
struct ConfigFields<GridConfig> {
  using C = GridConfig;
  static constexpr const char* name = "GridConfig";
  static constexpr auto fields = std::make_tuple(
      field("resolution_m", &C::resolution_m, "cell size [m]", {0.005, 100}),
      field("obstacle_min_m", &C::obstacle_min_m,
            "lower edge of the obstacle band above local ground [m]", {-100, 100}),
      field("obstacle_max_m", &C::obstacle_max_m,
            "upper edge of the obstacle band above local ground: the robot's height with "
            "clearance; canopy above it is no obstacle [m]",
            {-100, 100}),
      field("max_ground_depth_m", &C::max_ground_depth_m,
            "points deeper below the local ground are noise [m]", {0, 100}),
      field("margin_m", &C::margin_m, "border around the data's extent [m]", {0, 1000}),
      field("d_max_m", &C::d_max_m, "cost reaches 0 at this distance [m]", {0.001, 100}),
      field("min_obstacle_points", &C::min_obstacle_points,
            "band points in a cell that make it occupied", {1, 255}),
      field("min_blob_points", &C::min_blob_points,
            "occupied blobs with fewer band points in all are cleared as stray returns", {1, 1e9}),
      field("seen_dilation_m", &C::seen_dilation_m,
            "least radius by which the seen mask grows over ground-sampling gaps [m]", {0, 100}),
      field("trunk_radius_m", &C::trunk_radius_m,
            "disc drawn for a tree given without a radius [m]", {0.001, 100}),
      field("line_half_width_m", &C::line_half_width_m,
            "half width of a surveyed tree line drawn as occupied [m]", {0.001, 100}),
      field("crop_margin_m", &C::crop_margin_m,
            "build_map: the grid covers the orchard (its rows' trunks and graph) grown by this; "
            "farther points are cropped and counted (0: no crop) [m]",
            {0, 1000}),
      field("seen_spacing_factor", &C::seen_spacing_factor,
            "the seen mask grows by at least this many measured ground spacings", {0, 1000}),
      field("max_seen_radius_m", &C::max_seen_radius_m, "largest growth of the seen mask [m]",
            {0, 1000}),
      field("max_hole_m2", &C::max_hole_m2,
            "enclosed unseen patches up to this area are free [m^2]", {0, 1000}),
      field("seen_closing_m", &C::seen_closing_m,
            "the seen mask is closed by this radius: narrower gaps between seen cells are free "
            "[m]",
            {0, 100}));
};

/// The occupancy value at or above which a cell counts as an obstacle for the cost map (as
/// map_server's occupied_thresh 0.65).
constexpr int kOccupiedMin = 65;

/// An axis-aligned region of the map frame [m].
struct Extent2D {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();
};

/// Figures of one occupancy build.
struct OccupancyBuildStats {
  double ground_spacing_m = 0.0;   ///< typical spacing of the ground points, 1/sqrt of the median
                                   ///< density of the 1 m cells that hold ground (0: none) [m]
  double seen_radius_m = 0.0;      ///< radius the seen mask was grown by [m]
  std::size_t holes_filled = 0;    ///< enclosed unseen patches taken as free
  std::size_t cropped_points = 0;  ///< finite points outside the grid
  Extent2D cloud_extent;           ///< XY extent of the finite points [m]
};

/// Occupancy from the points of the obstacle band, in one pass over the cloud. The grid covers
/// `extent` (default: the cloud's XY extent) plus `margin_m`, its origin on a multiple of the
/// resolution; points outside it are skipped and counted. A cell is
///  - occupied (100) where at least `min_obstacle_points` points have a height above the local
///    ground in [obstacle_min_m, obstacle_max_m], unless the cell's 8-connected blob of such
///    cells holds fewer than `min_blob_points` band points in all (isolated outliers);
///  - free (0) where the cloud saw the ground (points below the band, at most
///    `max_ground_depth_m` under the local ground) and the cell is not occupied. What counts as
///    seen is estimated at the scale of the cloud's own spacing: the mask of cells with ground
///    or band points is grown by max(seen_dilation_m, seen_spacing_factor × the measured ground
///    spacing), at most max_seen_radius_m, then closed by seen_closing_m (a gap narrower than
///    twice that between seen cells is free, also where it opens to the outside), and unseen
///    patches of up to max_hole_m2 that seen or occupied cells enclose (holes in a sparse SLAM
///    map's ground) are free as well;
///  - unknown (−1) elsewhere (unsurveyed: no data, or only points above the band, such as
///    canopy, in a patch too large or open to the outside).
/// Non-finite points are skipped. Throws std::invalid_argument for an empty cloud, inconsistent
/// settings or a grid too large for the resolution.
/// The cloud is read in place (a PointCloud or a mapped (N, 3) float array, no copy).
OccupancyGrid build_occupancy(const Eigen::Ref<const PointCloud>& cloud, const GroundModel& ground,
                              const GridConfig& config = {}, const Extent2D* extent = nullptr,
                              OccupancyBuildStats* stats = nullptr);

/// The share of the cells inside the convex hull of `points` (e.g. the trunks and the graph's
/// headland nodes: the orchard) that are unknown, in [0, 1]; 0 for fewer than 3 points or a hull
/// outside the grid.
double unknown_fraction_inside(const OccupancyGrid& grid,
                               const std::vector<Eigen::Vector2d>& points);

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
