// SPDX-License-Identifier: Apache-2.0
// Inputs many farms already have, besides a SLAM cloud: tree positions, surveyed tree lines, and
// an existing Nav2 occupancy map.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "agronav/grid.hpp"
#include "agronav/rows.hpp"
#include "agronav/trunks.hpp"

namespace agronav {

/// A WGS84 origin for converting longitude/latitude to local east/north metres.
struct GeoOrigin {
  double lon_deg = 0.0;
  double lat_deg = 0.0;
};

/// Tree positions from a CSV with a header naming at least `x` and `y` [m] (optional `radius`).
std::vector<Trunk> read_tree_csv(const std::string& path);

/// Surveyed tree lines: every LineString (or MultiLineString part) of a GeoJSON file becomes one
/// TreeRow. Coordinates are local metres, or WGS84 longitude/latitude converted about `origin`
/// (when not given, about the mean of all coordinates) when the file is geographic.
std::vector<TreeRow> read_tree_lines_geojson(const std::string& path,
                                             std::optional<GeoOrigin> origin = std::nullopt);

/// Settings for finding trunks and poles in an occupancy grid.
struct PoleConfig {
  double min_radius_m = 0.02;   ///< smaller blobs are noise [m]
  double max_radius_m = 0.35;   ///< larger blobs are walls, not poles [m]
};

/// Trunks and poles as the small occupied blobs of an occupancy grid.
std::vector<Trunk> extract_poles(const OccupancyGrid& grid, const PoleConfig& config = {});

}  // namespace agronav
