// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "agronav/core/types.hpp"

namespace agronav {

/// One rectangular (or curved) block of parallel tree rows.
///
/// Straight rows: tree t of row r stands at origin + t·tree_spacing·u + r·row_spacing·n, with u the
/// heading direction and n its left normal. Curved rows are concentric arcs that bend to the right
/// of the heading: row 0 has radius curve_radius_m, row r has curve_radius_m + r·row_spacing_m, all
/// rows span the same angle, and the tree spacing is exact along row 0 (it grows with the radius on
/// the outer rows).
struct OrchardBlockSpec {
  int rows = 8;                       ///< number of tree rows
  int trees_per_row = 40;             ///< tree positions per row (before density removal)
  double row_spacing_m = 4.0;         ///< distance between adjacent rows [m]
  double tree_spacing_m = 2.5;        ///< distance between trees along a row [m]
  double heading_rad = 0.0;           ///< direction of the rows, counter-clockwise from +x [rad]
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  ///< first tree of the first row [m]
  double curve_radius_m = 0.0;        ///< 0: straight rows; > 0: rows follow concentric arcs [m]
};

/// A synthetic orchard: blocks, trees, terrain and clutter, sampled like a SLAM map.
///
/// Surfaces (ground, trunk cylinders, canopy shells, branches, suckers, grass) are sampled on a
/// jittered grid of `point_spacing_m`; the point count scales with 1/point_spacing_m². The
/// "default" preset gives about 1.0 M points, "large" about 10 M (see orchard_preset).
struct OrchardSpec {
  std::vector<OrchardBlockSpec> blocks{OrchardBlockSpec{}};
  double density = 1.0;               ///< fraction of tree positions that hold a tree (exact count)
  double trunk_radius_min_m = 0.06;   ///< [m]
  double trunk_radius_max_m = 0.12;   ///< [m]
  double canopy_base_m = 0.9;         ///< height of the lowest branches above ground [m]
  double canopy_radius_min_m = 0.7;   ///< horizontal semi-axis of the canopy shell, lower bound [m]
  double canopy_radius_max_m = 1.1;   ///< horizontal semi-axis of the canopy shell, upper bound [m]
  double canopy_top_m = 3.0;          ///< height of the canopy top above ground [m]
  double canopy_offset_m = 0.08;      ///< std. dev. of the canopy centre around the trunk [m]
  double ground_slope = 0.0;          ///< rise per metre along slope_heading_rad
  double slope_heading_rad = 0.0;     ///< [rad]
  double undulation_m = 0.0;          ///< amplitude of sinusoidal ground undulation [m]
  double undulation_wavelength_m = 12.0;  ///< [m]
  double ground_noise_m = 0.01;       ///< std. dev. of ground points around the terrain [m]
  double trunk_position_noise_m = 0.0;    ///< std. dev. of tree positions around the layout [m]
  double trunk_surface_noise_m = 0.01;    ///< std. dev. of trunk points around the cylinder
                                          ///< (bark, range noise) [m]
  double grass_tufts_per_100m2 = 0.0;     ///< small clutter blobs (0.1-0.5 m tall) on the ground
  double low_branch_probability = 0.0;    ///< chance per tree of a low branch dipping into the
                                          ///< trunk band (0.5-0.9 m up, rising outwards)
  double sucker_probability = 0.0;        ///< chance per tree of a thin shoot 0.15-0.35 m beside
                                          ///< the trunk, 0.4-0.9 m tall
  double outlier_fraction = 0.0;      ///< extra points scattered uniformly, as a fraction of the
                                      ///< surface points
  bool trunk_sides_only = false;      ///< keep only the trunk surface that faces the corridors
                                      ///< (and headlands), as sparse LIO-SAM feature maps do
  double trunk_side_half_angle_rad = 0.9;  ///< with trunk_sides_only: visible sector each side,
                                           ///< around the row normal [rad]
  double surface_keep_fraction = 1.0;  ///< fraction of sampled surface points kept (random
                                       ///< thinning, as feature maps); 1 keeps all
  double point_spacing_m = 0.09;      ///< sampling of surfaces [m]; see the point counts above
  double headland_m = 6.0;            ///< ground beyond the rows' ends and sides [m]
  std::uint64_t seed = 1;             ///< the same seed gives the same orchard

  // SLAM-map realism (the "slam" presets). Every default leaves it off, and then the cloud is
  // the same as without these fields.
  int max_missing_run = 0;            ///< > 0: trees go missing in runs of 1 to this many
                                      ///< consecutive positions (never longer), still exactly
                                      ///< round(density · positions) kept; 0: one by one
  double ground_points_per_m2 = 0.0;  ///< > 0: ground as uniform random points at this density
                                      ///< instead of the jittered grid [1/m²]
  double ground_hole_fraction = 0.0;  ///< with ground_points_per_m2: fraction of the 1 m ground
                                      ///< cells that hold no ground point (unseen patches)
  double trunk_points_per_m = 0.0;    ///< > 0: trunks as sparse blobs of random surface points,
                                      ///< this many per metre of height on average (each tree
                                      ///< draws its own rate, 0.25-1.75 times this), instead of
                                      ///< the surface grid [1/m]
  double canopy_base_spread_m = 0.0;  ///< each tree's canopy base is uniform in
                                      ///< canopy_base_m ± this [m]
  double row_clutter_per_m2 = 0.0;    ///< random points 0.2-1.0 m above ground within
                                      ///< row_clutter_half_width_m of each row line, gaps
                                      ///< included (weeds, suckers, twigs under the trees) [1/m²]
  double row_clutter_half_width_m = 0.6;  ///< [m]
  double tree_clutter_points = 0.0;   ///< mean count of random points 0.2-1.0 m up at one side of
                                      ///< each tree's foot, 0.2-0.5 m from its centre (weeds,
                                      ///< shoots)
  double drift_m = 0.0;               ///< SLAM drift: each tree's points shift along its row by
                                      ///< up to this much, a smooth function of the position
                                      ///< (the truth keeps the surveyed centre) [m]
  double drift_wavelength_m = 25.0;   ///< wavelength of the drift along a row [m]
  double far_structures_m = 0.0;      ///< > 0: a building, a fence, a block of bushes and stray
                                      ///< returns up to this far beyond the headlands [m]
  double voxel_leaf_m = 0.0;          ///< > 0: the whole cloud voxel-downsampled at the end (one
                                      ///< centroid per occupied voxel), as SLAM maps are saved [m]
};

/// Ground truth of a synthetic orchard.
struct OrchardTruth {
  struct Tree {
    Eigen::Vector2d center_m;
    double radius_m;
    int block;
    int row;                          ///< row index within the block
  };
  struct Row {
    int block;
    Polyline2D line;                  ///< the true tree line through all positions (kept or not):
                                      ///< 2 points for a straight row, ≤ 0.5 m steps on an arc
  };
  struct Corridor {
    int block;
    int row_a, row_b;                 ///< indices into rows
    Polyline2D centerline;            ///< midway between the two rows, first to last position
    double spacing_m;
  };
  std::vector<Tree> trees;
  std::vector<Row> rows;
  std::vector<Corridor> corridors;
};

struct SyntheticOrchard {
  PointCloud cloud;
  OrchardTruth truth;
};

/// Generates the orchard; deterministic for a spec (seed included). The random draws are the same
/// with every standard library (std::mt19937_64 with agronav's own distributions, not std::'s);
/// coordinates can differ in their last bits only where two libm's sin/cos/log differ.
/// Throws std::invalid_argument naming the field for impossible specs.
SyntheticOrchard simulate_orchard(const OrchardSpec& spec = {});

/// The true terrain height of the orchard at a map-frame point (slope + undulation) [m].
double orchard_ground_height(const OrchardSpec& spec, double x_m, double y_m);

/// Named specs for tests, benchmarks and the demo (point counts at the preset's spacing):
///  - "default":    8 rows × 40 trees, 4.0 m × 2.5 m, slope 3 %, 0.15 m undulation, grass,
///                  low branches, suckers, 0.2 % outliers (≈ 1.0 M points)
///  - "sparse":     "default" at density 0.7
///  - "rotated":    10 rows × 40 trees, 3.5 m × 1.8 m, heading 35°, 5 cm position noise
///  - "curved":     6 rows × 40 trees on arcs of 150 m radius
///  - "two_blocks": two 6 × 30 blocks at headings 0° and 60°
///  - "lio_sam":    "default" as a sparse feature map: trunk sides facing the corridors only,
///                  half of the surface points, at 0.06 m (≈ 1.2 M points, 20-40 per trunk in
///                  the 0.3-0.8 m band)
///  - "flat":       "default" without slope, undulation or clutter
///  - "small":      4 rows × 10 trees, for quick checks
///  - "large":      "default" at 0.0285 m spacing (≈ 10 M points), for benchmarks
///  - "slam":       a LIO-SAM map of an apple block as saved: 4 rows × 45 trees, 3.75 m × 1.4 m,
///                  ground as 15 random points per m² with a quarter of the 1 m cells empty,
///                  trunks as sparse noisy blobs (5-40 band points), canopy from 0.6-1.2 m,
///                  weeds and suckers under the trees, 4 cm drift along the rows, runs of up to
///                  4 missing trees, far structures (bounds ≈ 15 × the block), 0.1 m voxels
///                  (≈ 0.1 M points; see cloud_stats)
///  - "slam_sparse": "slam" at density 0.7
///  - "slam_half":  "slam" at density 0.5
/// Throws std::invalid_argument naming the preset when it is unknown.
OrchardSpec orchard_preset(const std::string& name);

/// The names orchard_preset knows, in the order above.
std::vector<std::string> orchard_preset_names();

/// The truth as JSON (trunks, rows, corridors), the `truth.json` of `agronav_plan simulate`.
std::string truth_to_json(const OrchardTruth& truth);

/// The trunk centres of a `truth.json` text (its "trunks" array of {x, y, ...}; other members
/// are not read). Throws std::invalid_argument naming `what` (a file name, say) when the text is
/// not JSON or a trunk lacks a numeric x or y.
std::vector<Eigen::Vector2d> truth_trunks_from_json(const std::string& text,
                                                    const std::string& what = "truth");

}  // namespace agronav
