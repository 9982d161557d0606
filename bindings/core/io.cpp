// SPDX-License-Identifier: Apache-2.0
#include <stdexcept>
#include <string>

#include "agronav/core/grid.hpp"
#include "agronav/core/io.hpp"
#include "common.hpp"
#include "config.hpp"

namespace agronav::py_bindings {
namespace {

template <typename T>
py::array_t<T> grid_to_numpy(const Grid<T>& g) {
  std::vector<T> copy = g.data;
  return move_to_numpy(std::move(copy), {g.geometry.height, g.geometry.width});
}

template <typename T>
Grid<T> grid_from_numpy(const GridGeometry& geometry,
                        py::array_t<T, py::array::c_style | py::array::forcecast> a) {
  if (a.ndim() != 2 || a.shape(0) != geometry.height || a.shape(1) != geometry.width) {
    throw std::invalid_argument("grid data must have shape (height, width) = (" +
                                std::to_string(geometry.height) + ", " +
                                std::to_string(geometry.width) + ")");
  }
  Grid<T> g;
  g.geometry = geometry;
  g.data.assign(a.data(), a.data() + a.size());
  return g;
}

template <typename T>
void bind_grid(py::module_& m, const char* name, const char* doc) {
  py::class_<Grid<T>>(m, name, doc)
      .def(py::init(&grid_from_numpy<T>), py::arg("geometry"), py::arg("data"))
      // A copy: the grid of a shared map (OrchardMap.cost) must not be resized from Python.
      .def_property_readonly("geometry", [](const Grid<T>& g) { return g.geometry; })
      .def_property_readonly("data", &grid_to_numpy<T>,
                             "(height, width) array, row 0 = lowest y (a copy)")
      .def("__repr__", [name](const Grid<T>& g) {
        return std::string("<agronav.") + name + " " + std::to_string(g.geometry.width) + "x" +
               std::to_string(g.geometry.height) + " @ " + std::to_string(g.geometry.resolution_m) +
               " m>";
      });
}

}  // namespace

void bind_io(py::module_& m) {
  bind_config<ObstacleModel>(m, "Which cost-map cells are obstacles (Nav2 lethal_from, allow_unknown)");
  py::class_<GridGeometry>(m, "GridGeometry")
      .def(py::init<>())
      .def(py::init([](int width, int height, double resolution_m, double origin_x_m,
                       double origin_y_m) {
             if (width <= 0 || height <= 0)
               throw std::invalid_argument("grid width and height must be positive");
             if (!(resolution_m > 0.0))
               throw std::invalid_argument("grid resolution_m must be positive");
             GridGeometry g;
             g.width = width;
             g.height = height;
             g.resolution_m = resolution_m;
             g.origin_x_m = origin_x_m;
             g.origin_y_m = origin_y_m;
             return g;
           }),
           py::arg("width"), py::arg("height"), py::arg("resolution_m"),
           py::arg("origin_x_m") = 0.0, py::arg("origin_y_m") = 0.0)
      .def_readwrite("width", &GridGeometry::width)
      .def_readwrite("height", &GridGeometry::height)
      .def_readwrite("resolution_m", &GridGeometry::resolution_m)
      .def_readwrite("origin_x_m", &GridGeometry::origin_x_m)
      .def_readwrite("origin_y_m", &GridGeometry::origin_y_m)
      .def_readwrite("origin_yaw_rad", &GridGeometry::origin_yaw_rad)
      .def(
          "world_to_cell",
          [](const GridGeometry& g, double x, double y) -> py::object {
            const auto c = g.world_to_cell(x, y);
            if (!c) return py::none();
            return py::make_tuple((*c)(0), (*c)(1));
          },
          py::arg("x_m"), py::arg("y_m"), "(col, row) of the cell holding a point, or None")
      .def("cell_center", &GridGeometry::cell_center, py::arg("col"), py::arg("row"))
      .def("__eq__", &GridGeometry::operator==)
      .def("__repr__", [](const GridGeometry& g) {
        return "GridGeometry(width=" + std::to_string(g.width) +
               ", height=" + std::to_string(g.height) +
               ", resolution_m=" + std::to_string(g.resolution_m) + ", origin=(" +
               std::to_string(g.origin_x_m) + ", " + std::to_string(g.origin_y_m) + "))";
      });

  bind_grid<std::int8_t>(m, "OccupancyGrid", "Occupancy: 0 free .. 100 occupied, -1 unknown");
  bind_grid<std::uint8_t>(m, "CostMap",
                          "Nav2 costs: 0 free .. 252, 253 inscribed, 254 lethal, 255 unknown");

  py::class_<CloudInfo>(m, "CloudInfo")
      .def_readonly("format", &CloudInfo::format)
      .def_readonly("points", &CloudInfo::points)
      .def_readonly("finite_points", &CloudInfo::finite_points)
      .def_readonly("fields", &CloudInfo::fields)
      .def_readonly("min", &CloudInfo::min)
      .def_readonly("max", &CloudInfo::max)
      .def("__repr__", [](const CloudInfo& c) {
        return "<agronav.CloudInfo " + c.format + ", " + std::to_string(c.points) + " points>";
      });

  py::enum_<MapMode>(m, "MapMode")
      .value("TRINARY", MapMode::kTrinary)
      .value("SCALE", MapMode::kScale)
      .value("RAW", MapMode::kRaw);

  py::class_<MapMetadata>(m, "MapMetadata")
      .def_readonly("image", &MapMetadata::image)
      .def_readonly("resolution_m", &MapMetadata::resolution_m)
      .def_property_readonly("origin",
                             [](const MapMetadata& md) {
                               return py::make_tuple(md.origin_x_m, md.origin_y_m,
                                                     md.origin_yaw_rad);
                             })
      .def_readonly("negate", &MapMetadata::negate)
      .def_readonly("occupied_thresh", &MapMetadata::occupied_thresh)
      .def_readonly("free_thresh", &MapMetadata::free_thresh)
      .def_property_readonly("mode",
                             [](const MapMetadata& md) { return std::string(to_string(md.mode)); });

  m.def(
      "read_cloud",
      [](const std::string& path) {
        std::size_t dropped = 0;
        PointCloud pc;
        {
          py::gil_scoped_release nogil;
          pc = read_cloud(path, &dropped);
        }
        return py::make_tuple(move_to_numpy(std::move(pc)), dropped);
      },
      py::arg("path"));
  m.def("inspect_cloud", &inspect_cloud, py::arg("path"), py::call_guard<py::gil_scoped_release>());
  m.def(
      "write_cloud_pcd",
      [](const std::string& path, const Eigen::Ref<const PointCloud>& points, bool ascii) {
        py::gil_scoped_release nogil;
        write_cloud_pcd(path, points, ascii);
      },
      py::arg("path"), py::arg("points"), py::arg("ascii") = false);
  m.def(
      "read_nav2_map",
      [](const std::string& path) {
        MapMetadata md;
        OccupancyGrid g;
        {
          py::gil_scoped_release nogil;
          g = read_nav2_map(path, &md);
        }
        return py::make_tuple(std::move(g), md);
      },
      py::arg("path"));
  m.def(
      "write_nav2_map",
      [](const std::string& yaml_path, const OccupancyGrid& grid, const std::string& mode,
         const std::string& image_extension, double occupied_thresh, double free_thresh) {
        MapWriteOptions o;
        if (mode == "auto")
          o.mode = MapWriteOptions::Mode::kAuto;
        else if (mode == "trinary")
          o.mode = MapWriteOptions::Mode::kTrinary;
        else if (mode == "scale")
          o.mode = MapWriteOptions::Mode::kScale;
        else if (mode == "raw")
          o.mode = MapWriteOptions::Mode::kRaw;
        else
          throw std::invalid_argument("mode '" + mode +
                                      "' is not one of auto, trinary, scale, raw");
        o.image_extension = image_extension;
        o.occupied_thresh = occupied_thresh;
        o.free_thresh = free_thresh;
        py::gil_scoped_release nogil;
        write_nav2_map(yaml_path, grid, o);
      },
      py::arg("yaml_path"), py::arg("grid"), py::arg("mode") = "auto",
      py::arg("image_extension") = ".pgm",
      py::arg("occupied_thresh") = MapWriteOptions{}.occupied_thresh,
      py::arg("free_thresh") = MapWriteOptions{}.free_thresh);
  m.def("write_cost_image", &write_cost_image, py::arg("path"), py::arg("costmap"));
  m.def("read_cost_image", &read_cost_image, py::arg("path"), py::arg("geometry"));
}

}  // namespace agronav::py_bindings
