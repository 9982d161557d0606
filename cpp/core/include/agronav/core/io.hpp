// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "agronav/core/grid.hpp"
#include "agronav/core/types.hpp"

namespace agronav {

// ---- input limits -----------------------------------------------------------------------------

/// Ceilings on what one input makes agronav allocate. Beyond these, and beyond what a file's size
/// can hold, a reader refuses the input with std::invalid_argument naming the file and the limit,
/// before allocating.
struct InputLimits {
  std::size_t max_points = 400'000'000;      ///< points of one cloud (12 bytes each in memory)
  std::size_t max_grid_cells = 400'000'000;  ///< cells of one occupancy or cost grid (1 byte each)
  std::size_t max_graph_nodes = 20'000'000;  ///< nodes of one topological graph
};

/// The limits in force (process-wide; the defaults above until set_input_limits is called).
InputLimits input_limits();
/// Replaces the limits in force. Throws std::invalid_argument when a limit is 0.
void set_input_limits(const InputLimits& limits);

// ---- point clouds -----------------------------------------------------------------------------

/// What a cloud file holds, read without keeping the points.
struct CloudInfo {
  std::string format;               ///< "pcd/ascii", "pcd/binary", "pcd/binary_compressed", "ply"
  std::size_t points = 0;           ///< points stored in the file
  std::size_t finite_points = 0;    ///< points whose x, y and z are all finite
  std::vector<std::string> fields;  ///< field names in file order, e.g. {"x","y","z","intensity"}
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< bounds of the finite points [m]
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

/// Reads x, y, z of a PCD (ascii, binary, binary_compressed) or PLY file; other fields are ignored.
/// Points with a NaN or infinite coordinate are dropped; `dropped`, when given, receives their
/// number. The header is checked before PCL reads the body (fields, sizes, types, counts,
/// WIDTH × HEIGHT = POINTS, and a body that holds what the header claims), so that nothing larger
/// than the file is allocated. Throws std::invalid_argument naming the file when it is missing,
/// malformed, truncated, has no float x/y/z fields, or claims more than InputLimits::max_points.
PointCloud read_cloud(const std::string& path, std::size_t* dropped = nullptr);

/// Like read_cloud, but returns the file's description.
CloudInfo inspect_cloud(const std::string& path);

/// Writes a PCD file with fields x y z (binary unless `ascii`). Throws std::runtime_error when the
/// file cannot be written.
void write_cloud_pcd(const std::string& path, const PointCloud& cloud, bool ascii = false);

// ---- Nav2 map_server maps ---------------------------------------------------------------------

/// How map_server turns pixel values into occupancy (nav2_map_server's `mode`).
enum class MapMode { kTrinary, kScale, kRaw };

const char* to_string(MapMode mode);
/// Parses "trinary", "scale" or "raw"; throws std::invalid_argument otherwise.
MapMode map_mode_from_string(const std::string& s);

/// The fields of a map_server YAML file.
struct MapMetadata {
  std::string image;           ///< image path as written in the YAML (relative to the YAML)
  double resolution_m = 0.05;  ///< [m/px]
  double origin_x_m = 0.0;     ///< lower-left pixel, map frame [m]
  double origin_y_m = 0.0;
  double origin_yaw_rad = 0.0;
  bool negate = false;            ///< true: white is occupied
  double occupied_thresh = 0.65;  ///< p ≥ this → occupied
  double free_thresh = 0.196;     ///< p ≤ this → free
  MapMode mode = MapMode::kTrinary;
};

/// Reads a map_server map: a YAML file, or a directory holding `map.yaml`. The image is PGM or PNG
/// (any format OpenCV reads), resolved relative to the YAML. Pixels follow nav2_map_server's
/// current rule: p = (255 − gray)/255 (gray/255 with negate), occupied if p ≥ occupied_thresh, free
/// if p ≤ free_thresh; alpha < 255 is unknown; raw keeps gray 0..100. Throws std::invalid_argument
/// naming the file and the problem: missing file, no `resolution`/`image`/`origin`, non-positive
/// resolution, thresholds out of order, an image that does not exist or cannot be decoded.
OccupancyGrid read_nav2_map(const std::string& yaml_or_dir, MapMetadata* metadata = nullptr);

/// Options for writing a map_server map.
struct MapWriteOptions {
  /// kAuto writes trinary when the grid holds only −1, 0 and 100 and raw otherwise, so that a read
  /// gives back the same grid; kScale needs a .png (unknown cells are transparent).
  enum class Mode { kAuto, kTrinary, kScale, kRaw } mode = Mode::kAuto;
  std::string image_extension = ".pgm";  ///< ".pgm" or ".png"
  double occupied_thresh = 0.65;         ///< written for scale and raw; trinary always writes 0.65
  double free_thresh = 0.196;            ///< written for scale and raw; trinary always writes 0.196
};

/// Writes `<stem>.yaml` and its image `<stem><ext>` next to it, so that read_nav2_map gives back
/// the same grid. `yaml_path` must end in .yaml. Throws std::runtime_error when writing fails.
void write_nav2_map(const std::string& yaml_path, const OccupancyGrid& grid,
                    const MapWriteOptions& options = {});

/// Writes a cost map as an 8-bit grayscale image (top row first), value = Nav2 cost.
void write_cost_image(const std::string& path, const CostMap& costmap);
/// Writes the Nav2 map_server YAML that loads a cost image (written by write_cost_image, named
/// `image_name` relative to the YAML) as an occupancy grid: `mode: scale`, `negate: 1`,
/// `free_thresh: 0`, `occupied_thresh: 254/255`, so cost 0 reads 0, cost c in 1..253 reads
/// round(100 c / 254) and 254 (lethal) and 255 (unknown: a PGM has no alpha) read 100.
void write_cost_yaml(const std::string& yaml_path, const std::string& image_name,
                     const GridGeometry& geometry);
/// Reads a cost image written by write_cost_image onto the given geometry.
CostMap read_cost_image(const std::string& path, const GridGeometry& geometry);

}  // namespace agronav
