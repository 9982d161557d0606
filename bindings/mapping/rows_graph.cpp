// SPDX-License-Identifier: Apache-2.0
// Rows, the topological graph, its GeoJSON files, and the other inputs (tree CSV, tree-line
// GeoJSON, poles in a Nav2 map). Trunks cross the boundary as (M, 4) arrays x, y, radius, points.
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agronav/mapping/graph.hpp"
#include "agronav/mapping/inputs.hpp"
#include "agronav/mapping/rows.hpp"
#include "config.hpp"

namespace agronav::py_bindings {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> polyline_to_array(const Polyline2D& l) {
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> a(static_cast<Eigen::Index>(l.size()),
                                                              2);
  for (std::size_t k = 0; k < l.size(); ++k) a.row(static_cast<Eigen::Index>(k)) = l[k].transpose();
  return a;
}

Polyline2D array_to_polyline(const py::object& obj, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || (a.shape(0) > 0 && a.shape(1) != 2)) {
    throw std::invalid_argument(std::string(what) + " must be an (N, 2) array of x, y [m]");
  }
  Polyline2D l;
  for (py::ssize_t k = 0; k < a.shape(0); ++k) l.emplace_back(a.at(k, 0), a.at(k, 1));
  return l;
}

/// Trunks from an (M, 2+) array (x, y[, radius[, points]]) or a sequence of objects with
/// center_m / radius_m / points attributes.
std::vector<Trunk> trunks_from(const py::object& obj) {
  std::vector<Trunk> out;
  if (py::isinstance<py::sequence>(obj) && !py::isinstance<py::array>(obj) && py::len(obj) > 0 &&
      py::hasattr(py::reinterpret_borrow<py::sequence>(obj)[0], "center_m")) {
    for (const auto& item : py::reinterpret_borrow<py::sequence>(obj)) {
      Trunk t;
      t.center_m = item.attr("center_m").cast<Eigen::Vector2d>();
      if (py::hasattr(item, "radius_m")) t.radius_m = item.attr("radius_m").cast<double>();
      if (py::hasattr(item, "points")) t.points = item.attr("points").cast<int>();
      out.push_back(t);
    }
    return out;
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || (a.size() > 0 && (a.ndim() != 2 || a.shape(1) < 2))) {
    throw std::invalid_argument("trunks must be an (M, 2+) array of x, y[, radius[, points]] [m]");
  }
  if (a.size() == 0) return out;
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    Trunk t;
    t.center_m = {a.at(k, 0), a.at(k, 1)};
    if (a.shape(1) > 2) t.radius_m = a.at(k, 2);
    if (a.shape(1) > 3) t.points = static_cast<int>(a.at(k, 3));
    out.push_back(t);
  }
  return out;
}

/// One flag of every edge as an (E,) bool array.
py::array_t<bool> edge_flags(const TopoGraph& g, bool TopoGraph::Edge::*flag) {
  py::array_t<bool> a(static_cast<py::ssize_t>(g.edges.size()));
  auto r = a.mutable_unchecked<1>();
  for (std::size_t k = 0; k < g.edges.size(); ++k) r(static_cast<py::ssize_t>(k)) = g.edges[k].*flag;
  return a;
}

py::array_t<double> trunks_to_array(const std::vector<Trunk>& t) {
  RowMat a(static_cast<Eigen::Index>(t.size()), 4);
  for (std::size_t k = 0; k < t.size(); ++k) {
    a.row(static_cast<Eigen::Index>(k)) << t[k].center_m.x(), t[k].center_m.y(), t[k].radius_m,
        t[k].points;
  }
  return move_to_numpy(std::move(a));
}

/// The frame of a GeoJSON file from the Python arguments; the origin validated.
GeoJsonFrame geojson_frame(const std::optional<std::pair<double, double>>& origin_lonlat,
                           bool wgs84) {
  GeoJsonFrame f;
  if (origin_lonlat) {
    f.origin = GeoOrigin{origin_lonlat->first, origin_lonlat->second};
    validate_geo_origin(*f.origin, "origin_lonlat");
  }
  f.wgs84 = wgs84;
  return f;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void bind_rows_graph(py::module_& m) {
  bind_config<RowFitConfig>(m, "Settings of row fitting (defaults from C++).");


  // The polygon as a (K, 2) array, as every polyline of the Python API.
  bind_config<GraphConfig>(m, "Settings of the topological graph (defaults from C++).")
      .def_property(
          "driving_region",
          [](const GraphConfig& c) { return move_to_numpy(polyline_to_array(c.driving_region)); },
          [](GraphConfig& c, const py::object& o) {
            c.driving_region = array_to_polyline(o, "driving_region");
          },
          field_doc<GraphConfig>("driving_region"));

  py::class_<TreeRow>(m, "TreeRow", "A tree-row line: a polyline of PCA segments.")
      .def(py::init([](const py::object& line, std::vector<int> trunk_ids, std::string source_id) {
             return TreeRow{array_to_polyline(line, "line"), std::move(trunk_ids),
                            std::move(source_id)};
           }),
           py::arg("line"), py::arg("trunk_ids") = std::vector<int>{}, py::arg("source_id") = "")
      .def_property(
          "line", [](const TreeRow& r) { return move_to_numpy(polyline_to_array(r.line)); },
          [](TreeRow& r, const py::object& o) { r.line = array_to_polyline(o, "line"); },
          "(K, 2) points along the row [m]")
      .def_readwrite("trunk_ids", &TreeRow::trunk_ids,
                     "indices into the trunks the row was fitted to")
      .def_readwrite("source_id", &TreeRow::source_id,
                     "the row's id in its source (a tree-line GeoJSON feature's id or label "
                     "property); empty when the rows were fitted")
      .def_property_readonly(
          "direction", [](const TreeRow& r) { return row_direction(r); },
          "unit direction from the first to the last point")
      .def_property_readonly("length_m", [](const TreeRow& r) { return polyline_length(r.line); })
      .def("__eq__", &TreeRow::operator==)
      .def("__repr__", [](const TreeRow& r) {
        return "<agronav.TreeRow " + std::to_string(r.line.size()) + " points, " +
               fmt(polyline_length(r.line)) + " m, " + std::to_string(r.trunk_ids.size()) +
               " trunks>";
      });

  py::class_<Corridor>(m, "Corridor", "The driving lane between two adjacent tree rows.")
      .def_readonly("row_a", &Corridor::row_a)
      .def_readonly("row_b", &Corridor::row_b)
      .def_property_readonly(
          "centerline",
          [](const Corridor& c) { return move_to_numpy(polyline_to_array(c.centerline)); },
          "(K, 2) axis of the corridor [m]")
      .def_readonly("spacing_m", &Corridor::spacing_m)
      .def_readonly("nodes", &Corridor::nodes, "graph nodes in order along the corridor")
      .def("__repr__", [](const Corridor& c) {
        return "<agronav.Corridor rows " + std::to_string(c.row_a) + "-" + std::to_string(c.row_b) +
               ", " + fmt(c.spacing_m) + " m, " + std::to_string(c.nodes.size()) + " nodes>";
      });

  py::class_<TopoGraph>(m, "TopoGraph", "The graph over corridors and headland connectors.")
      .def_property_readonly(
          "nodes", [](const TopoGraph& g) { return move_to_numpy(polyline_to_array(g.nodes)); },
          "(N, 2) node positions [m]")
      .def_property_readonly(
          "edges",
          [](const TopoGraph& g) {
            return edge_index_pairs(g.edges, &TopoGraph::Edge::a, &TopoGraph::Edge::b);
          },
          "(E, 2) int64 node indices of the undirected edges")
      .def_property_readonly(
          "edge_lengths",
          [](const TopoGraph& g) {
            std::vector<double> v;
            for (const auto& e : g.edges) v.push_back(e.length_m);
            const auto n = static_cast<py::ssize_t>(v.size());
            return move_to_numpy(std::move(v), {n});
          },
          "(E,) edge lengths [m]")
      .def_property_readonly(
          "edge_lateral", [](const TopoGraph& g) { return edge_flags(g, &TopoGraph::Edge::lateral); },
          "(E,) True for headland (cross-row) edges")
      .def_property_readonly(
          "edge_connector",
          [](const TopoGraph& g) { return edge_flags(g, &TopoGraph::Edge::connector); },
          "(E,) True for pieces of connectors between the graph's parts")
      .def_property_readonly(
          "node_corridor",
          [](const TopoGraph& g) {
            std::vector<int> v = g.node_corridor;
            const auto n = static_cast<py::ssize_t>(v.size());
            return move_to_numpy(std::move(v), {n});
          },
          "(N,) corridor of each node, -1 on lateral edges")
      .def_readonly("corridors", &TopoGraph::corridors)
      .def("components", &TopoGraph::components, py::call_guard<py::gil_scoped_release>(),
           "connected components, each a sorted list of node indices, largest first")
      .def("__eq__", &TopoGraph::operator==)
      .def("__repr__", [](const TopoGraph& g) {
        return "<agronav.TopoGraph " + std::to_string(g.nodes.size()) + " nodes, " +
               std::to_string(g.edges.size()) + " edges, " + std::to_string(g.corridors.size()) +
               " corridors, " + std::to_string(g.components().size()) + " components>";
      });

  m.def(
      "fit_rows",
      [](const py::object& trunks, const RowFitConfig& config) {
        std::vector<Trunk> t = trunks_from(trunks);
        py::gil_scoped_release nogil;
        return fit_rows(t, config);
      },
      py::arg("trunks"), py::arg("config") = RowFitConfig{});
  m.def("build_graph", &build_graph, py::arg("rows"), py::arg("config") = GraphConfig{},
        py::call_guard<py::gil_scoped_release>());
  m.def(
      "write_route_graph_geojson",
      [](const std::string& path, const TopoGraph& graph, double headland_speed_limit,
         double headland_penalty, std::optional<std::pair<double, double>> origin_lonlat,
         bool wgs84) {
        write_route_graph_geojson(path, graph, {headland_speed_limit, headland_penalty},
                                  geojson_frame(origin_lonlat, wgs84));
      },
      py::arg("path"), py::arg("graph"), py::arg("headland_speed_limit") = 0.0,
      py::arg("headland_penalty") = 0.0, py::arg("origin_lonlat") = py::none(),
      py::arg("wgs84") = false, py::call_guard<py::gil_scoped_release>());
  m.def("route_server_graph", &route_server_graph, py::arg("graph"),
        py::arg("spacing_m") = GraphConfig{}.route_spacing_m,
        py::call_guard<py::gil_scoped_release>());
  m.def("read_route_graph_geojson", &read_route_graph_geojson, py::arg("path"),
        py::call_guard<py::gil_scoped_release>());
  m.def(
      "write_rows_geojson",
      [](const std::string& path, const std::vector<TreeRow>& rows,
         std::optional<std::pair<double, double>> origin_lonlat, bool wgs84) {
        write_rows_geojson(path, rows, geojson_frame(origin_lonlat, wgs84));
      },
      py::arg("path"), py::arg("rows"), py::arg("origin_lonlat") = py::none(),
      py::arg("wgs84") = false, py::call_guard<py::gil_scoped_release>());
  m.def("read_rows_geojson", &read_rows_geojson, py::arg("path"),
        py::call_guard<py::gil_scoped_release>());
  m.def(
      "read_tree_csv",
      [](const std::string& path) {
        std::vector<Trunk> t;
        {
          py::gil_scoped_release nogil;
          t = read_tree_csv(path);
        }
        return trunks_to_array(t);
      },
      py::arg("path"));
  m.def(
      "read_tree_lines_geojson",
      [](const std::string& path, std::optional<std::pair<double, double>> origin_lonlat,
         const std::string& coordinates, const std::string& required_property,
         const std::string& label_property) {
        TreeLinesOptions o;
        if (origin_lonlat) o.origin = GeoOrigin{origin_lonlat->first, origin_lonlat->second};
        if (coordinates == "auto") {
          o.coordinates = GeoJsonCoordinates::kAuto;
        } else if (coordinates == "local") {
          o.coordinates = GeoJsonCoordinates::kLocalMetres;
        } else if (coordinates == "wgs84") {
          o.coordinates = GeoJsonCoordinates::kWgs84;
        } else {
          throw std::invalid_argument("coordinates must be 'auto', 'local' or 'wgs84', not '" +
                                      coordinates + "'");
        }
        o.required_property = required_property;
        o.label_property = label_property;
        std::vector<std::string> labels;
        std::optional<GeoOrigin> used;
        std::vector<TreeRow> rows;
        {
          py::gil_scoped_release nogil;
          rows = read_tree_lines_geojson(path, o, &labels, &used);
        }
        py::object origin = py::none();
        if (used) origin = py::make_tuple(used->lon_deg, used->lat_deg);
        return py::make_tuple(rows, labels, origin);
      },
      py::arg("path"), py::arg("origin_lonlat") = py::none(), py::arg("coordinates") = "auto",
      py::arg("required_property") = "", py::arg("label_property") = "");
  m.def(
      "lonlat_to_local",
      [](double lon, double lat, double lon0, double lat0) {
        return lonlat_to_local(lon, lat, GeoOrigin{lon0, lat0});
      },
      py::arg("lon_deg"), py::arg("lat_deg"), py::arg("origin_lon_deg"), py::arg("origin_lat_deg"));
  m.def(
      "local_to_lonlat",
      [](double x, double y, double lon0, double lat0) {
        const GeoOrigin o{lon0, lat0};
        validate_geo_origin(o, "origin");
        return local_to_lonlat({x, y}, o);
      },
      py::arg("x_m"), py::arg("y_m"), py::arg("origin_lon_deg"), py::arg("origin_lat_deg"));
  m.def(
      "geo_proj_string",
      [](double lon0, double lat0) {
        const GeoOrigin o{lon0, lat0};
        validate_geo_origin(o, "origin");
        return geo_proj_string(o);
      },
      py::arg("origin_lon_deg"), py::arg("origin_lat_deg"));

  bind_config<PoleConfig>(m,
                          "Settings for finding poles in an occupancy grid (defaults from C++).");
  m.def(
      "extract_poles",
      [](const OccupancyGrid& grid, const PoleConfig& config) {
        std::vector<Trunk> t;
        {
          py::gil_scoped_release nogil;
          t = extract_poles(grid, config);
        }
        return trunks_to_array(t);
      },
      py::arg("grid"), py::arg("config") = PoleConfig{});
}

}  // namespace agronav::py_bindings
