// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agronav/trunks.hpp"
#include "agronav/types.hpp"

namespace agronav {

/// A tree-row line: a polyline of PCA segments, two points for a straight row.
struct TreeRow {
  Polyline2D line;             ///< ordered along the row [m]
  std::vector<int> trunk_ids;  ///< indices into the trunk list the row was fitted to (may be empty)
};

/// Settings of row fitting.
struct RowFitConfig {
  double max_gap_m = 12.0;          ///< largest along-row gap bridged inside one row [m]
  double max_lateral_m = 0.6;       ///< largest distance of a trunk from its row line [m]
  int min_trunks = 4;               ///< fewer trunks do not make a row
  double max_segment_error_m = 0.08;  ///< a PCA segment splits when a trunk is farther [m]
};

/// Groups trunks into rows and fits each by PCA (endpoints from the extreme projections).
/// Curved rows become chains of PCA segments. Throws std::invalid_argument("... no tree rows
/// found ...") when no row can be formed.
std::vector<TreeRow> fit_rows(const std::vector<Trunk>& trunks, const RowFitConfig& config = {});

}  // namespace agronav
