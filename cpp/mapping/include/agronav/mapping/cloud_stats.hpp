// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "agronav/mapping/ground.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// Settings of cloud_stats: what the figures count. The defaults are the definitions the real
/// LIO-SAM figures (lio_sam_apple_reference) were measured with.
struct CloudStatsConfig {
  double margin_m = 5.0;            ///< the block is the trunks' extent grown by this [m]
  double cell_m = 1.0;              ///< ground cells [m]
  double ground_percentile = 0.05;  ///< a cell's ground level: this quantile of its heights
  double ground_above_m = 0.15;     ///< ground points lie at most this above their cell's level [m]
  double band_min_m = 0.3;          ///< trunk band above the ground model [m]
  double band_max_m = 0.8;          ///< [m]
  double trunk_gate_m = 0.3;        ///< band points "of a trunk": within this of its centre [m]
  double spread_gate_m = 0.5;       ///< spread and centroid: band points within this [m]
  double canopy_min_m = 0.8;        ///< canopy band above the ground model [m]
  double canopy_max_m = 2.0;        ///< [m]
  double canopy_gate_m = 1.0;       ///< canopy points "of a tree": within this of its centre [m]
  double robust_quantile = 0.02;    ///< without trunks, the block is the [q, 1 − q] quantile
                                    ///< extent of the points in x and y
  /// The ground model the band heights are taken above: the quantile alone (window_points 0),
  /// as the real map's figures were measured, not the lower layer the map build takes.
  GroundConfig ground = quantile_ground();

  static GroundConfig quantile_ground() {
    GroundConfig g;
    g.window_points = 0;
    return g;
  }
};

/// What a cloud looks like around its trees: the figures that tell a dense simulated cloud from
/// a map as a SLAM system saves it. Counts are per block area (the trunks' oriented extent grown
/// by margin_m); trunk figures are over the given trunk centres (0 when none are given).
struct CloudStats {
  std::size_t points = 0;                ///< finite points of the cloud
  std::size_t trunks = 0;                ///< trunk centres the per-tree figures use
  double block_area_m2 = 0.0;            ///< [m²]
  double bbox_area_m2 = 0.0;             ///< the whole cloud's x-y bounding box [m²]
  double bbox_to_block = 0.0;            ///< bbox_area_m2 / block_area_m2
  double points_per_m2 = 0.0;            ///< points inside the block per m² [1/m²]
  double ground_points_per_m2 = 0.0;     ///< ground points (≤ ground_above_m above the
                                         ///< ground_percentile of their cell) per m² [1/m²]
  double ground_empty_cell_fraction = 0.0;  ///< block cells without a ground point
  double ground_nn_median_m = 0.0;       ///< nearest-neighbour distance between ground points,
                                         ///< median [m]
  double ground_nn_p90_m = 0.0;          ///< the same, 90th percentile [m]
  double band_points_median = 0.0;       ///< band points within trunk_gate_m of a trunk, median
  double band_points_min = 0.0;          ///< the same, the fewest at any trunk
  double band_spread_rms_median_m = 0.0;  ///< rms distance of the band points within
                                          ///< spread_gate_m of a trunk from their centroid,
                                          ///< median over trunks [m]
  double centroid_offset_median_m = 0.0;  ///< distance of that centroid from the trunk centre,
                                          ///< median [m]
  double centroid_offset_p90_m = 0.0;    ///< the same, 90th percentile [m]
  double band_non_trunk_fraction = 0.0;  ///< band points of the block farther than trunk_gate_m
                                         ///< from every trunk (canopy, suckers, grass, noise)
  double canopy_points_median = 0.0;     ///< canopy-band points within canopy_gate_m of a tree,
                                         ///< median
};

/// Measures a cloud (N×3, map frame, z up) around the given trunk centres (the surveyed trees,
/// or detected ones). Without trunks the block is the robust extent of the points and the
/// per-tree figures stay 0. NaN or infinite points are ignored. Throws std::invalid_argument for
/// a cloud without finite points or bad settings.
CloudStats cloud_stats(const Eigen::Ref<const PointCloud>& cloud,
                       const std::vector<Eigen::Vector2d>& trunks,
                       const CloudStatsConfig& config = {});

/// The figures of a real LIO-SAM map of an apple-orchard block (4 rows of 31-56 trees, rows
/// 3.5-4.0 m apart, trees 1.1-1.7 m apart, trees surveyed by GNSS; 166 k points), measured with
/// the default CloudStatsConfig: 45 points/m², 15 ground points/m², a quarter of the cells
/// without ground, 0.11 m between ground points, 20 band points per trunk (at least 5), 0.27 m
/// spread, centroids 0.08 m off (0.14 m at p90), two thirds of the band not trunk, 260 canopy
/// points per tree, bounds 15 times the block. Figures it does not give stay 0.
CloudStats lio_sam_apple_reference();

}  // namespace agronav
