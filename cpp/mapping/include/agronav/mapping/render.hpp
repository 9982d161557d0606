// SPDX-License-Identifier: Apache-2.0
// Pictures of a map: the cost map with trunks, rows, graph and, optionally, a path with its
// start, goal and via points, as an RGB image or a PNG file (OpenCV inside).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agronav/core/types.hpp"
#include "agronav/mapping/orchard_map.hpp"

namespace agronav {

/// What is drawn over the map.
struct RenderOverlay {
  std::vector<Pose2D> path;             ///< drawn as a line when it has two or more poses
  std::vector<std::uint8_t> path_kind;  ///< per pose of a coverage route: 0 row (magenta), 1 turn
                                        ///< (cyan), 2 transit (violet); empty: all magenta
  std::optional<Pose2D> start;          ///< a marker with a heading tick
  std::optional<Pose2D> goal;           ///< a marker with a heading tick
  std::vector<Eigen::Vector2d> via;     ///< small markers [m]
  int max_side_px = 2400;               ///< the longer image side, at least one pixel per cell
};

/// An 8-bit RGB image, row-major, top row first (pixels.size() == width · height · 3).
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

/// Draws the cost map (free white to high-cost orange-gray, lethal dark, unknown gray-blue),
/// trunks, tree rows, graph edges (lateral ones in orange) and the overlay. Throws
/// std::invalid_argument when the map has no cost map or max_side_px is not positive.
RgbImage render_map(const OrchardMap& map, const RenderOverlay& overlay = {});

/// Writes the image as a PNG. Throws std::invalid_argument naming the file when its extension
/// is not .png, and std::runtime_error when it cannot be written.
void write_png(const RgbImage& image, const std::string& path);

}  // namespace agronav
