// SPDX-License-Identifier: Apache-2.0
// Inputs many farms already have, besides a SLAM cloud: tree positions, surveyed tree lines, and
// an existing Nav2 occupancy map.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "agronav/core/fields.hpp"
#include "agronav/core/grid.hpp"
#include "agronav/mapping/geo.hpp"
#include "agronav/mapping/rows.hpp"
#include "agronav/mapping/trunks.hpp"

namespace agronav {

/// Tree positions from a CSV with a header naming at least `x` and `y` [m] (optional `radius`
/// [m] and `points`; other columns are ignored; `#` starts a comment line). Throws
/// std::invalid_argument naming the file and line of any problem.
std::vector<Trunk> read_tree_csv(const std::string& path);

/// How the coordinates of a tree-line GeoJSON file are read.
enum class GeoJsonCoordinates {
  kAuto,         ///< WGS84 when the `crs` member says so (CRS84, EPSG:4326), local metres when it
                 ///< names another CRS; without `crs`: WGS84 (RFC 7946) when every coordinate is a
                 ///< valid longitude/latitude and the extent is below one degree, else local metres
  kLocalMetres,  ///< map-frame metres, used as they are
  kWgs84,        ///< longitude, latitude [deg]
};

/// Options of read_tree_lines_geojson.
struct TreeLinesOptions {
  std::optional<GeoOrigin> origin;  ///< WGS84 origin; default: the mean of all coordinates read
  GeoJsonCoordinates coordinates = GeoJsonCoordinates::kAuto;  ///< how coordinates are read
  std::string required_property;  ///< when set, only features whose properties hold this key
                                  ///< (e.g. "vine_row_id" in a farm GIS export) are tree lines
  std::string label_property;     ///< when set, its value per line is the row's source_id;
                                  ///< else the Feature's `id` member, else properties.id
};

/// Surveyed tree lines: every LineString (or MultiLineString part) of a GeoJSON file becomes one
/// TreeRow (polygons and points are ignored) whose source_id is the feature's id (see
/// TreeLinesOptions::label_property). Coordinates are local metres, or WGS84 longitude/latitude
/// converted about `origin` (when not given, about the mean of all coordinates) when the file is
/// geographic. Throws std::invalid_argument naming the file, also for an origin out of range
/// (validate_geo_origin) or more than 100 km from the lines, with a hint when the origin's or the
/// file's longitude and latitude look swapped.
std::vector<TreeRow> read_tree_lines_geojson(const std::string& path,
                                             std::optional<GeoOrigin> origin = std::nullopt);

/// The same with every option; `labels` (optional) receives each row's source_id ("" when its
/// feature has none), and `origin_used` the WGS84 origin (when geographic).
std::vector<TreeRow> read_tree_lines_geojson(const std::string& path,
                                             const TreeLinesOptions& options,
                                             std::vector<std::string>* labels = nullptr,
                                             std::optional<GeoOrigin>* origin_used = nullptr);

/// Settings for finding trunks and poles in an occupancy grid.
struct PoleConfig {
  double min_radius_m = 0.02;          ///< smaller blobs are noise [m]
  double max_radius_m = 0.35;          ///< larger blobs are walls, not poles [m]
  int occupied_min = 65;               ///< occupancy value (0..100) from which a cell is occupied
  double merge_m = 0.1;                ///< occupied cells closer than this form one blob [m]
  double isolation_m = 0.4;            ///< a pole has no other occupied cell this close [m]
  double max_unknown_fraction = 0.25;  ///< at most this fraction of the cells around a pole may be
                                       ///< unknown (blobs on the edge of the mapped area are noise)
  double max_elongation = 3.0;         ///< longest over shortest side of a blob's box, at most
};

template <>
struct ConfigFields<PoleConfig> {
  using C = PoleConfig;
  static constexpr const char* name = "PoleConfig";
  static constexpr auto fields = std::make_tuple(
      field("min_radius_m", &C::min_radius_m, "smaller blobs are noise [m]", {0, 100}),
      field("max_radius_m", &C::max_radius_m, "larger blobs are walls, not poles [m]",
            {0.001, 100}),
      field("occupied_min", &C::occupied_min,
            "occupancy value (0..100) from which a cell is occupied", {1, 100}),
      field("merge_m", &C::merge_m, "occupied cells closer than this form one blob [m]", {0, 100}),
      field("isolation_m", &C::isolation_m, "a pole has no other occupied cell this close [m]",
            {0, 100}),
      field("max_unknown_fraction", &C::max_unknown_fraction,
            "at most this fraction of the cells around a pole may be unknown", {0, 1}),
      field("max_elongation", &C::max_elongation,
            "longest over shortest side of a blob's box, at most", {1, 1000}));
};

/// Trunks and poles as the small occupied blobs of an occupancy grid: connected components of the
/// occupied cells (OpenCV, 8-connected, after merging cells closer than merge_m), kept when their
/// size, shape and surroundings fit a pole. Center = centroid of the blob's cells, radius = the
/// radius of a disc of the blob's area (at least half a cell), points = its number of cells.
std::vector<Trunk> extract_poles(const OccupancyGrid& grid, const PoleConfig& config = {});

}  // namespace agronav
