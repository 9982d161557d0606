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

/// What is drawn over the map, and around it.
struct RenderOverlay {
  std::vector<Pose2D> path;             ///< drawn as a line when it has two or more poses
  std::vector<std::uint8_t> path_kind;  ///< per pose of a coverage route: 0 row (magenta), 1 turn
                                        ///< (cyan), 2 transit (violet); empty: all magenta
  std::optional<Pose2D> start;          ///< a marker with a heading tick
  std::optional<Pose2D> goal;           ///< a marker with a heading tick
  std::vector<Eigen::Vector2d> via;     ///< small markers [m]
  int max_side_px = 2400;               ///< the map's longer side, at least one pixel per cell
                                        ///< (the margins of the annotations come on top)
  std::string title;                    ///< the map's name, above it with the path's length
  bool legend = true;                   ///< a legend of every colour drawn, right of the map
  bool scale_bar = true;                ///< a scale bar in metres, under the legend
  bool grid = true;                     ///< grid lines at round metres, labelled on two axes
};

/// An 8-bit RGB image, row-major, top row first (pixels.size() == width · height · 3).
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
  int map_left_px = 0;       ///< column of the map's left edge (0 without annotations)
  int map_top_px = 0;        ///< row of the map's top edge (0 without annotations)
  double px_per_m = 0.0;     ///< pixels per metre of the map
  double scale_bar_m = 0.0;  ///< length of the scale bar [m], 0 when none is drawn
};

/// Draws the cost map (free white to high-cost orange-gray, lethal dark, unknown gray-blue),
/// trunks, tree rows, graph edges (lateral ones in orange) and the overlay; around it, as the
/// overlay asks, a title (name and path length), a metre grid with labels, a legend and a scale
/// bar (OpenCV's Hershey font, sized to the picture). Throws std::invalid_argument when the map
/// has no cost map, max_side_px is not positive, or the path, start, goal or a via point lies
/// off the map (the message says which and how far off).
RgbImage render_map(const OrchardMap& map, const RenderOverlay& overlay = {});

/// The cells of a cost map in render_map's colours, one pixel per cell, top row first.
RgbImage cost_colors(const CostMap& cost);

/// A named colour of render_map's pictures.
struct PaletteColor {
  std::string name;  ///< free, cost, lethal, unknown, trunk, row, corridor_edge, headland_edge,
                     ///< path_row, path_turn, path_transit, via, start, goal
  std::uint8_t r, g, b;
};

/// The colours render_map draws with (the legend's), for other plotters to match.
std::vector<PaletteColor> render_palette();

/// The round length a scale bar or grid step takes for `span_m`: 1, 2 or 5 × 10^k, at most
/// span_m / `parts` [m].
double round_step_m(double span_m, double parts);

/// Writes the image as a PNG. The format is not inferred: a name without the extension .png
/// (any case) throws std::invalid_argument naming the file and the name to use instead;
/// std::runtime_error when it cannot be written.
void write_png(const RgbImage& image, const std::string& path);

}  // namespace agronav
