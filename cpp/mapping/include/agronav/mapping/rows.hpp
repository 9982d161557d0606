// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/mapping/trunks.hpp"
#include "agronav/core/fields.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

/// A tree-row line: a polyline of PCA segments, two points for a straight row.
struct TreeRow {
  Polyline2D line;             ///< ordered along the row [m]
  std::vector<int> trunk_ids;  ///< indices into the trunk list the row was fitted to (may be empty)
  std::string source_id = {};  ///< the row's id in its source (a tree-line GeoJSON feature's id
                               ///< or label property); empty when the rows were fitted

  bool operator==(const TreeRow& o) const {
    return line == o.line && trunk_ids == o.trunk_ids && source_id == o.source_id;
  }
};

/// Settings of row fitting.
struct RowFitConfig {
  double max_gap_m = 20.0;            ///< largest along-row gap between two trunks of one row [m]
  double max_lateral_m = 0.6;         ///< largest distance of a trunk from its row line [m]
  int min_trunks = 4;                 ///< fewer trunks do not make a row
  double max_segment_error_m = 0.08;  ///< a PCA segment splits when its trunks bend farther from
                                      ///< the line than this (systematic bend, not noise) [m]
  double direction_radius_m = 10.0;   ///< neighbourhood that votes on the local row direction [m]
  double min_trunk_distance_m = 0.3;  ///< detections closer than this are one trunk (a pole seen as
                                      ///< two blobs); all of them go into trunk_ids [m]
  double max_offset_m = 0.25;  ///< a trunk this far off the line of its neighbours along the row
                               ///< (a sucker, a weed clump, a blob pulled off its tree) is left
                               ///< out of the row; it stays a trunk of the map [m]
};

template <>
struct ConfigFields<RowFitConfig> {
  using C = RowFitConfig;
  static constexpr const char* name = "RowFitConfig";
  static constexpr auto fields = std::make_tuple(
      field("max_gap_m", &C::max_gap_m, "largest along-row gap between two trunks of one row [m]",
            {0.001, 10000}),
      field("max_lateral_m", &C::max_lateral_m, "largest distance of a trunk from its row line [m]",
            {0.001, 100}),
      field("min_trunks", &C::min_trunks, "fewer trunks do not make a row", {2, 1e6}),
      field("max_segment_error_m", &C::max_segment_error_m,
            "a row splits into a polyline when it bends farther than this [m]", {0.0001, 100}),
      field("direction_radius_m", &C::direction_radius_m,
            "neighbourhood that votes on the local row direction [m]", {0.001, 10000}),
      field("min_trunk_distance_m", &C::min_trunk_distance_m,
            "detections closer than this are one trunk [m]", {0, 100}),
      field("max_offset_m", &C::max_offset_m,
            "a trunk this far off the line of its neighbours along the row is left out of the "
            "row [m]",
            {0.001, 100}));
};

/// Groups trunks into rows and fits each by PCA (endpoints from the extreme projections).
///
/// Method: detections closer than `min_trunk_distance_m` are merged first. Every trunk gets a local
/// row direction, the dominant orientation of the vectors between the trunks within
/// `direction_radius_m` (pairs weighted by 1/length, so the short along-row spacing outvotes the
/// longer cross-row spacing, also at the end of a row), kept within 15° of the direction the
/// area around it (about 25 m) votes for where its own links support that. Each trunk then links to its nearest trunk
/// ahead and behind along that direction (within `max_gap_m`, at most `max_lateral_m` off the
/// line); mutual links form chains. A trunk farther than `max_offset_m` from the line or curve of
/// its neighbours in its chain (up to three on each side) leaves the chain, the worst first, so a
/// sucker or weed clump beside a row neither bends its line nor splits it. Chains whose ends line
/// up across a gap are then joined (along the arc of a curved chain's end). A chain
/// with fewer than `min_trunks` trunks is dropped (this removes isolated false trunks). Each chain
/// is fitted by PCA and split at its middle, recursively, while a quadratic fit bends more than
/// `max_segment_error_m` away from the PCA line: a straight row stays one segment, a curved row
/// becomes a polyline. Neighbouring segments meet where their lines intersect. The longest row is
/// oriented with its direction angle in (−90°, 90°], every other row the same way as the longest;
/// rows are ordered across that direction.
///
/// Throws std::invalid_argument naming the stage ("row fitting: no tree rows found ...") when no
/// row can be formed, and for bad settings or non-finite trunk positions.
std::vector<TreeRow> fit_rows(const std::vector<Trunk>& trunks, const RowFitConfig& config = {});

/// The unit direction of a row from its first to its last point (the paper's u_i).
Eigen::Vector2d row_direction(const TreeRow& row);

}  // namespace agronav
