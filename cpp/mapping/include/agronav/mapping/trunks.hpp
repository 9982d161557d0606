// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "agronav/mapping/ground.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// A detected tree trunk (or pole): a vertical cylinder seen in the trunk band.
struct Trunk {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  ///< map frame [m]
  double radius_m = 0.0;                               ///< fitted radius [m]
  int points = 0;                                      ///< cloud points that support it
};

/// Settings of trunk detection. Members carry their default and unit.
struct TrunkDetectorConfig {
  GroundConfig ground;
  double band_min_m = 0.3;       ///< lower edge of the trunk band above local ground [m]
  double band_max_m = 0.8;       ///< upper edge of the trunk band above local ground [m]
  double voxel_m = 0.05;         ///< voxel size of the downsampling before clustering [m]
  double cluster_tolerance_m = 0.25;  ///< Euclidean clustering distance [m]
  int min_cluster_points = 8;    ///< smaller clusters (in voxels) are noise
  int max_cluster_points = 20000;  ///< larger clusters (in voxels) are walls or hedges
  double min_radius_m = 0.02;    ///< trunks thinner than this are rejected [m]
  double max_radius_m = 0.35;    ///< trunks wider than this (canopy, bushes) are rejected [m]
  double max_footprint_m = 1.2;  ///< clusters whose horizontal extent exceeds this are rejected
                                 ///< before the circle fit (canopy, bushes, walls) [m]
  double min_vertical_fraction = 0.6;  ///< a cluster must span this fraction of the band height
                                       ///< (rejects grass tufts and canopy tips)
  double circle_inlier_m = 0.04;  ///< points farther than this from the fitted circle are
                                  ///< outliers of the fit (branches, suckers, stray returns) [m]
  double min_inlier_fraction = 0.5;  ///< fewer circle inliers than this fraction: not a trunk
  double max_fit_rmse_m = 0.03;  ///< RMS distance of the inliers from the circle above this:
                                 ///< not a trunk [m]
};

/// Counts from one detection run, for reports and tests.
struct TrunkStats {
  std::size_t input_points = 0;
  std::size_t dropped_points = 0;   ///< points with a NaN or infinite coordinate, ignored
  std::size_t band_points = 0;      ///< points inside the trunk band
  std::size_t voxels = 0;           ///< band points after voxel downsampling
  std::size_t clusters = 0;         ///< clusters before filtering
  std::size_t rejected = 0;         ///< clusters the filters rejected
  double ground_ms = 0.0;           ///< wall time of the ground estimate (0 when given) [ms]
  double band_ms = 0.0;             ///< wall time of the band filter and voxel grid [ms]
  double cluster_ms = 0.0;          ///< wall time of the kd-tree and clustering [ms]
  double fit_ms = 0.0;              ///< wall time of the filters and circle fits [ms]
};

/// Finds trunks in a cloud: ground removal, the trunk band, voxel downsampling, PCL Euclidean
/// clustering, filters on size, width and verticality, and a circle fit per cluster (algebraic
/// Kåsa fit and three-point RANSAC candidates, refined by robust Gauss–Newton on the geometric
/// distance; a cluster thinner than min_radius_m is rejected, and above max_radius_m the radius
/// is clamped and only the centre fitted, as for trunks seen from one side). Points with a NaN
/// or infinite coordinate are dropped and counted in the stats. Throws std::invalid_argument for
/// an empty cloud or inconsistent settings.
std::vector<Trunk> detect_trunks(const PointCloud& cloud, const TrunkDetectorConfig& config = {},
                                 TrunkStats* stats = nullptr);

/// The same with a ground model computed beforehand (the map builder shares one).
std::vector<Trunk> detect_trunks(const PointCloud& cloud, const GroundModel& ground,
                                 const TrunkDetectorConfig& config, TrunkStats* stats = nullptr);

/// The same two on a view of N×3 row-major floats (a numpy array or an Eigen::Map), no copy.
std::vector<Trunk> detect_trunks(const Eigen::Ref<const PointCloud>& cloud,
                                 const TrunkDetectorConfig& config, TrunkStats* stats = nullptr);
std::vector<Trunk> detect_trunks(const Eigen::Ref<const PointCloud>& cloud,
                                 const GroundModel& ground, const TrunkDetectorConfig& config,
                                 TrunkStats* stats = nullptr);

}  // namespace agronav
