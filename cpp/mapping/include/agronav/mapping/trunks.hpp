// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "agronav/mapping/ground.hpp"
#include "agronav/core/fields.hpp"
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
  int min_circle_inliers = 16;   ///< a circle needs this many inlier voxels (sparser trunks
                                 ///< are left to the blob search, which centres them better)
  int min_arc_sectors = 4;       ///< below 3 · min_circle_inliers inliers, they must cover this
                                 ///< many of the 8 45° sectors around the centre (a sparse arc
                                 ///< too short to place a centre leaves the cluster to the blob
                                 ///< search)
  double max_circle_offset = 0.5;  ///< and the circle's centre lies within this fraction of its
                                   ///< radius (plus circle_inlier_m) of its inliers' centroid;
                                   ///< farther, the sparse arc is too lopsided to place the
                                   ///< centre and the blob search takes the cluster

  // Blobs: trunks as sparse SLAM maps keep them (a smeared column of a few points, not a circle),
  // searched among the band points no circle fit explained. The point thresholds adapt to the
  // local background: a blob must stand out of the points around it.
  double blob_radius_m = 0.15;     ///< a blob's points lie within this of its centre [m]
  double blob_background_m = 0.6;  ///< the background is counted in the ring from
                                   ///< 1.5 · blob_radius_m out to this [m]
  double blob_separation_m = 0.8;  ///< two trunks are at least this far apart [m]
  int blob_min_points = 5;         ///< a blob on its own needs this many voxels and
  double blob_sigma = 3.5;         ///< this many standard deviations above the background count
  int blob_weak_points = 3;        ///< weaker blobs (this many voxels and
  double blob_weak_sigma = 2.0;    ///< this many sigmas) count only where the row structure
                                   ///< confirms them
  double blob_min_roundness = 0.08;  ///< the voxels within blob_background_m of a blob must
                                     ///< not lie along a line: the smaller over the larger
                                     ///< eigenvalue of their spread is at least this (rejects
                                     ///< walls, fences, hedges)
  int blob_min_levels = 3;         ///< the blob's voxels occupy this many of the band's
                                   ///< 0.1 m height levels (rejects grass and canopy tips)
  double row_offset_m = 0.15;      ///< row structure: a weak blob lies this close to the line
                                   ///< through two trunks of its row [m]
  double row_spacing_tolerance = 0.25;  ///< and within this fraction of the local tree spacing
                                        ///< of a whole number of spacings from both
  double canopy_check_m = 1.2;     ///< a weak blob also needs canopy: points up to this far
                                   ///< above the band [m]
  double canopy_radius_m = 0.5;    ///< within this of its centre [m]
  double min_canopy_fraction = 0.3;  ///< at least this fraction of the median count above the
                                     ///< trunks found (no test where they carry none)
};

template <>
struct ConfigFields<TrunkDetectorConfig> {
  using C = TrunkDetectorConfig;
  static constexpr const char* name = "TrunkDetectorConfig";
  static constexpr auto fields = std::make_tuple(
      field("ground", &C::ground, "the local-ground estimate"),
      field("band_min_m", &C::band_min_m, "lower edge of the trunk band above local ground [m]",
            {-100, 100}),
      field("band_max_m", &C::band_max_m, "upper edge of the trunk band above local ground [m]",
            {-100, 100}),
      field("voxel_m", &C::voxel_m, "voxel size of the downsampling before clustering [m]",
            {0.001, 10}),
      field("cluster_tolerance_m", &C::cluster_tolerance_m, "Euclidean clustering distance [m]",
            {0.001, 10}),
      field("min_cluster_points", &C::min_cluster_points, "smaller clusters (in voxels) are noise",
            {1, 1e9}),
      field("max_cluster_points", &C::max_cluster_points,
            "larger clusters (in voxels) are walls or hedges", {1, 2147483647}),
      field("min_radius_m", &C::min_radius_m, "trunks thinner than this are rejected [m]",
            {0, 10}),
      field("max_radius_m", &C::max_radius_m,
            "trunks wider than this (canopy, bushes) are rejected [m]", {0, 10}),
      field("max_footprint_m", &C::max_footprint_m,
            "clusters whose horizontal extent exceeds this are rejected before the circle fit "
            "[m]",
            {0.001, 100}),
      field("min_vertical_fraction", &C::min_vertical_fraction,
            "a cluster must span this fraction of the band height", {0, 1}),
      field("circle_inlier_m", &C::circle_inlier_m,
            "points farther than this from the fitted circle are outliers of the fit [m]",
            {0, 10}),
      field("min_inlier_fraction", &C::min_inlier_fraction,
            "fewer circle inliers than this fraction: not a trunk", {0, 1}),
      field("max_fit_rmse_m", &C::max_fit_rmse_m,
            "RMS distance of the inliers from the circle above this: not a trunk [m]", {0, 10}),
      field("min_circle_inliers", &C::min_circle_inliers,
            "a circle needs this many inlier voxels (sparser trunks are left to the blob search)",
            {0, 1e6}),
      field("min_arc_sectors", &C::min_arc_sectors,
            "below 3 x min_circle_inliers inliers, they must cover this many of the 8 45-degree "
            "sectors around the centre",
            {0, 1e6}),
      field("max_circle_offset", &C::max_circle_offset,
            "the circle's centre lies within this fraction of its radius (plus circle_inlier_m) "
            "of its inliers' centroid",
            {0, 100}),
      field("blob_radius_m", &C::blob_radius_m, "a blob's points lie within this of its centre [m]",
            {0, 1000}),
      field("blob_background_m", &C::blob_background_m,
            "the background is counted in the ring from 1.5 x blob_radius_m out to this [m]",
            {0, 1000}),
      field("blob_separation_m", &C::blob_separation_m,
            "two trunks are at least this far apart [m]", {0, 1000}),
      field("blob_min_points", &C::blob_min_points, "a blob on its own needs this many voxels and",
            {0, 1e6}),
      field("blob_sigma", &C::blob_sigma,
            "this many standard deviations above the background count", {0, 100}),
      field("blob_weak_points", &C::blob_weak_points, "weaker blobs (this many voxels and",
            {0, 1e6}),
      field("blob_weak_sigma", &C::blob_weak_sigma,
            "this many sigmas) count only where the row structure confirms them", {0, 100}),
      field("blob_min_roundness", &C::blob_min_roundness,
            "the smaller over the larger eigenvalue of the spread of the voxels around a blob is "
            "at least this (rejects walls, fences, hedges)",
            {0, 100}),
      field("blob_min_levels", &C::blob_min_levels,
            "the blob's voxels occupy this many of the band's 0.1 m height levels", {0, 1e6}),
      field("row_offset_m", &C::row_offset_m,
            "row structure: a weak blob lies this close to the line through two trunks of its "
            "row [m]",
            {0, 1000}),
      field("row_spacing_tolerance", &C::row_spacing_tolerance,
            "and within this fraction of the local tree spacing of a whole number of spacings "
            "from both",
            {0, 100}),
      field("canopy_check_m", &C::canopy_check_m,
            "a weak blob also needs canopy: points up to this far above the band [m]", {0, 1000}),
      field("canopy_radius_m", &C::canopy_radius_m, "within this of its centre [m]", {0, 1000}),
      field("min_canopy_fraction", &C::min_canopy_fraction,
            "at least this fraction of the median count above the trunks found", {0, 1}));
};

/// Counts from one detection run, for reports and tests.
struct TrunkStats {
  std::size_t input_points = 0;
  std::size_t dropped_points = 0;   ///< points with a NaN or infinite coordinate, ignored
  std::size_t band_points = 0;      ///< points inside the trunk band
  std::size_t voxels = 0;           ///< band points after voxel downsampling
  std::size_t clusters = 0;         ///< clusters before filtering
  std::size_t rejected = 0;         ///< clusters the filters rejected (the sum of the three)
  std::size_t rejected_size = 0;    ///< clusters with too few or too many voxels
  std::size_t rejected_shape = 0;   ///< clusters too wide, too thin or too short
  std::size_t rejected_fit = 0;     ///< clusters without a good circle
  std::size_t circle_trunks = 0;    ///< trunks found by a circle fit
  std::size_t blob_candidates = 0;  ///< blob candidates among the unexplained band points
  std::size_t blob_trunks = 0;      ///< blobs strong enough on their own
  std::size_t row_trunks = 0;       ///< weak blobs the row structure confirmed
  std::size_t blob_rejected = 0;    ///< blob candidates rejected (weak and unconfirmed, too few
                                    ///< levels, or no contrast to the background)
  double ground_ms = 0.0;           ///< wall time of the ground estimate (0 when given) [ms]
  double band_ms = 0.0;             ///< wall time of the band filter and voxel grid [ms]
  double cluster_ms = 0.0;          ///< wall time of the kd-tree and clustering [ms]
  double fit_ms = 0.0;              ///< wall time of the filters and circle fits [ms]
};

/// Finds trunks in a cloud: ground removal, the trunk band, voxel downsampling, PCL Euclidean
/// clustering, filters on size, width and verticality, and a circle fit per cluster (algebraic
/// Kåsa fit and three-point RANSAC candidates, refined by robust Gauss–Newton on the geometric
/// distance; a cluster thinner than min_radius_m is rejected, and above max_radius_m the radius
/// is clamped and only the centre fitted, as for trunks seen from one side). Then, among the
/// band voxels no circle explained, blobs: peaks of the voxel count within blob_radius_m that
/// stand blob_sigma above their background ring and span the band's height, centred by a
/// mean shift over the lower band; weaker peaks are kept only where the row structure confirms
/// them (on the line through two found trunks, a whole number of tree spacings from both), so
/// no trunk is made up in a row's gap. Points with a NaN or infinite coordinate are dropped and
/// counted in the stats. Throws std::invalid_argument for an empty cloud or inconsistent
/// settings.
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
