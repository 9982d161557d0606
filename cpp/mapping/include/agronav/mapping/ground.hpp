// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agronav/core/fields.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// Settings of the local-ground estimate.
struct GroundConfig {
  double cell_m = 1.0;         ///< size of the ground grid's cells [m]
  double max_slope = 0.5;      ///< steepest ground the estimate follows [rise / run]
  double percentile = 0.05;    ///< the cell's ground is this low quantile of its z values
  int min_points = 5;          ///< cells with fewer points hold no estimate (filled from around)
  int window_points = 3;       ///< the cell's ground is never above its lowest dense layer:
                               ///< the lowest point that this many points (and 0.5 % of the
                               ///< cell's, for stray returns below the ground) lie within
                               ///< window_m above. In a sparse map's rows the canopy outnumbers
                               ///< the ground points, and the quantile alone would fall on the
                               ///< canopy (0: off)
  double window_m = 0.1;       ///< the layer's thickness [m]
  double outlier_margin_m = 0.3;  ///< a cell farther than this (plus max_slope · distance) from
                                  ///< the median of its 5 × 5 neighbours is rejected [m]
  int smoothing_passes = 1;    ///< 3 × 3 mean filter passes over the grid
  double refine_band_m = 0.12;  ///< last, each cell moves by the mean residual of its points
                                ///< within this distance of the estimate (0: no refinement) [m]
};

// The allowed ranges: beyond them a value means nothing physical, or asks for unbounded work.
template <>
struct ConfigFields<GroundConfig> {
  using C = GroundConfig;
  static constexpr const char* name = "GroundConfig";
  static constexpr auto fields = std::make_tuple(
      field("cell_m", &C::cell_m, "size of the ground grid's cells [m]", {0.05, 100}),
      field("max_slope", &C::max_slope, "steepest ground the estimate follows [rise / run]",
            {0, 100}),
      field("percentile", &C::percentile, "the cell's ground is this low quantile of its z values",
            {0, 1}),
      field("min_points", &C::min_points,
            "cells with fewer points hold no estimate (filled from around)", {1, 1e6}),
      field("window_m", &C::window_m,
            "the cell's ground is never above the lowest of its points that window_points "
            "points lie within this of [m]",
            {0, 100}),
      field("window_points", &C::window_points,
            "points the lowest dense layer of a cell holds (0: the quantile alone)", {0, 1e6}),
      field("outlier_margin_m", &C::outlier_margin_m,
            "a cell farther than this (plus max_slope x distance) from the median of its 5 x 5 "
            "neighbours is rejected [m]",
            {0, 1000}),
      field("smoothing_passes", &C::smoothing_passes, "3 x 3 mean filter passes over the grid",
            {0, 1000}),
      field("refine_band_m", &C::refine_band_m,
            "last, each cell moves by the mean residual of its points within this distance of "
            "the estimate (0: no refinement) [m]",
            {0, 100}));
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

  /// Ground height at a map-frame point, bilinearly interpolated between cell centres, clamped
  /// at the border [m]. Throws std::logic_error on an empty model.
  double height_at(double x_m, double y_m) const;
};

/// Estimates the ground under a cloud in O(N): the points are bucketed into a grid of cell_m
/// cells (a counting sort); each cell's ground is a low percentile of its heights, never above
/// its lowest dense layer (window_points points within window_m); cells that
/// disagree with their 5 × 5 neighbourhood by more than outlier_margin_m + max_slope · distance
/// (canopy without ground below, stray returns) or that have fewer than 3 supported neighbours are
/// rejected; holes are filled outwards from the supported cells (breadth first, mean of the filled
/// neighbours); then smoothing_passes 3 × 3 mean filters; last, each cell is moved by the mean
/// residual of its points within refine_band_m of the estimate (a second O(N) pass). Points with
/// a NaN or infinite coordinate are ignored. Throws std::invalid_argument for a cloud without
/// finite points or bad settings.
GroundModel estimate_ground(const PointCloud& cloud, const GroundConfig& config = {});

/// The same on a view of N×3 row-major floats (a numpy array or an Eigen::Map), without a copy.
GroundModel estimate_ground(const Eigen::Ref<const PointCloud>& cloud, const GroundConfig& config);

}  // namespace agronav
