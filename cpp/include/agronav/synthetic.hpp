// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "agronav/types.hpp"

namespace agronav {

/// One rectangular (or curved) block of parallel tree rows.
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
struct OrchardSpec {
  std::vector<OrchardBlockSpec> blocks{OrchardBlockSpec{}};
  double density = 1.0;               ///< fraction of tree positions that hold a tree
  double trunk_radius_min_m = 0.06;   ///< [m]
  double trunk_radius_max_m = 0.12;   ///< [m]
  double canopy_base_m = 0.9;         ///< height of the lowest branches above ground [m]
  double canopy_radius_min_m = 0.7;   ///< [m]
  double canopy_radius_max_m = 1.1;   ///< [m]
  double canopy_top_m = 3.0;          ///< [m]
  double ground_slope = 0.0;          ///< rise per metre along slope_heading_rad
  double slope_heading_rad = 0.0;     ///< [rad]
  double undulation_m = 0.0;          ///< amplitude of sinusoidal ground undulation [m]
  double undulation_wavelength_m = 12.0;  ///< [m]
  double trunk_position_noise_m = 0.0;    ///< std. dev. of tree positions around the layout [m]
  double grass_tufts_per_100m2 = 0.0;     ///< small clutter blobs on the ground
  double outlier_fraction = 0.0;      ///< fraction of extra points scattered at random
  double point_spacing_m = 0.05;      ///< sampling of surfaces [m]
  double headland_m = 6.0;            ///< ground beyond the rows' ends and sides [m]
  std::uint64_t seed = 1;             ///< the same seed gives the same orchard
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
    Polyline2D line;                  ///< the true tree line through all positions (kept or not)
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

/// Generates the orchard; deterministic for a spec (seed included). Throws std::invalid_argument
/// for impossible specs.
SyntheticOrchard simulate_orchard(const OrchardSpec& spec = {});

/// The truth as JSON (trunks, rows, corridors), the `truth.json` of `agronav_plan simulate`.
std::string truth_to_json(const OrchardTruth& truth);

}  // namespace agronav
