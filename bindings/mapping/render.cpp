// SPDX-License-Identifier: Apache-2.0
#include <optional>
#include <string>

#include "agronav/mapping/render.hpp"
#include "common.hpp"

namespace agronav::py_bindings {
namespace {

std::vector<Pose2D> poses_from(const py::object& o) {
  std::vector<Pose2D> out;
  if (o.is_none()) return out;
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || (a.size() > 0 && (a.ndim() != 2 || a.shape(1) != 3))) {
    throw std::invalid_argument("path must have shape (M, 3): x, y, yaw");
  }
  for (py::ssize_t i = 0; a.size() > 0 && i < a.shape(0); ++i) {
    out.push_back({a.at(i, 0), a.at(i, 1), a.at(i, 2)});
  }
  return out;
}

}  // namespace

void bind_render(py::module_& m) {
  m.def(
      "render_map",
      [](const OrchardMap& map, const py::object& path, const py::object& start,
         const py::object& goal, const py::object& via, int max_side_px,
         const py::object& path_kind, const std::string& title, bool legend, bool scale_bar,
         bool grid) {
        RenderOverlay o;
        o.path = poses_from(path);
        if (!path_kind.is_none()) {
          o.path_kind = path_kind.cast<std::vector<std::uint8_t>>();
          if (o.path_kind.size() != o.path.size()) {
            throw std::invalid_argument("render_map: path_kind needs one kind per pose of path");
          }
        }
        if (!start.is_none()) o.start = pose_from(start, "start");
        if (!goal.is_none()) o.goal = pose_from(goal, "goal");
        o.via = points_from(via, "via");
        o.max_side_px = max_side_px;
        o.title = title;
        o.legend = legend;
        o.scale_bar = scale_bar;
        o.grid = grid;
        RgbImage im;
        {
          py::gil_scoped_release release;
          im = render_map(map, o);
        }
        const py::ssize_t h = im.height, w = im.width;
        py::dict layout;
        layout["map_left_px"] = im.map_left_px;
        layout["map_top_px"] = im.map_top_px;
        layout["px_per_m"] = im.px_per_m;
        layout["scale_bar_m"] = im.scale_bar_m;
        return py::make_tuple(move_to_numpy(std::move(im.pixels), {h, w, 3}), layout);
      },
      py::arg("map"), py::arg("path") = py::none(), py::arg("start") = py::none(),
      py::arg("goal") = py::none(), py::arg("via") = py::none(),
      py::arg("max_side_px") = RenderOverlay{}.max_side_px, py::arg("path_kind") = py::none(),
      py::arg("title") = "", py::arg("legend") = RenderOverlay{}.legend,
      py::arg("scale_bar") = RenderOverlay{}.scale_bar, py::arg("grid") = RenderOverlay{}.grid,
      "The map (and a path) as an (H, W, 3) uint8 RGB image, top row first, and its layout "
      "(map_left_px, map_top_px, px_per_m, scale_bar_m); path_kind (one code per pose: 0 row, "
      "1 turn, 2 transit) colours a coverage route");
  m.def(
      "cost_colors",
      [](const CostMap& cost) {
        RgbImage im = cost_colors(cost);
        const py::ssize_t h = im.height, w = im.width;
        return move_to_numpy(std::move(im.pixels), {h, w, 3});
      },
      py::arg("cost"), "The cells of a cost map in render_map's colours: (H, W, 3) uint8 RGB, top "
                       "row first (one pixel per cell)");
  m.def("round_step_m", &round_step_m, py::arg("span_m"), py::arg("parts"),
        "The round length (1, 2 or 5 x 10^k) at most span_m / parts: render_map's scale bar and "
        "grid step [m]");
  m.def(
      "render_palette",
      [] {
        py::dict d;
        for (const auto& c : render_palette()) d[py::str(c.name)] = py::make_tuple(c.r, c.g, c.b);
        return d;
      },
      "render_map's colours by name, as (r, g, b) 0-255");
  m.def(
      "write_png",
      [](const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& rgb,
         const std::string& path) {
        if (rgb.ndim() != 3 || rgb.shape(2) != 3) {
          throw std::invalid_argument("write_png: the image must have shape (H, W, 3)");
        }
        RgbImage im;
        im.height = static_cast<int>(rgb.shape(0));
        im.width = static_cast<int>(rgb.shape(1));
        im.pixels.assign(rgb.data(), rgb.data() + rgb.size());
        py::gil_scoped_release release;
        write_png(im, path);
      },
      py::arg("image"), py::arg("path"), "Writes an (H, W, 3) uint8 RGB image as a PNG");
}

}  // namespace agronav::py_bindings
