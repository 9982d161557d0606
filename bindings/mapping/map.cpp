// SPDX-License-Identifier: Apache-2.0
// The cost map, OrchardMap (held by std::shared_ptr so that a Planner can share it), the map
// pipeline and the map configs.
#include <pybind11/functional.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "agronav/mapping/costmap.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "config.hpp"

namespace agronav::py_bindings {
namespace {

// A C++ progress callback that calls progress(stage, fraction, message) with the GIL held. The
// library copies and drops the callback without the GIL, so the Python object is held by a
// shared_ptr (copies touch no reference count) whose deleter takes the GIL. An exception raised
// by the callable propagates as itself (py::error_already_set through the C++ stages).
ProgressCallback wrap_progress(const py::object& progress) {
  if (progress.is_none()) return {};
  if (!PyCallable_Check(progress.ptr())) {
    throw py::type_error("progress must be callable as progress(stage, fraction, message)");
  }
  std::shared_ptr<py::object> f(new py::object(progress), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [f](const ProgressStep& step) {
    py::gil_scoped_acquire gil;
    (*f)(step.stage, step.fraction(), step.message);
  };
}

// Trees from an (N, 2..4) array: x, y[, radius[, points]] (the trunk arrays of agronav).
std::vector<Trunk> trunks_from_array(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  if (a.rows() > 0 && (a.cols() < 2 || a.cols() > 4)) {
    throw std::invalid_argument(
        "trees must be an (N, 2..4) array of x, y[, radius[, points]] "
        "[m], got " +
        std::to_string(a.cols()) + " columns");
  }
  std::vector<Trunk> out(static_cast<std::size_t>(a.rows()));
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    Trunk& t = out[static_cast<std::size_t>(i)];
    t.center_m = {a(i, 0), a(i, 1)};
    if (a.cols() > 2) t.radius_m = a(i, 2);
    if (a.cols() > 3) t.points = static_cast<int>(a(i, 3));
  }
  return out;
}

std::shared_ptr<OrchardMap> shared(OrchardMap&& m) {
  return std::make_shared<OrchardMap>(std::move(m));
}

/// One string member of each element, in order (the names and ids of a TopologicalMap).
template <typename T>
std::vector<std::string> strings_of(const std::vector<T>& items, std::string T::*member) {
  std::vector<std::string> out;
  out.reserve(items.size());
  for (const T& x : items) out.push_back(x.*member);
  return out;
}

}  // namespace

void bind_map(py::module_& m) {
  bind_config<GridConfig>(m, "Settings of the occupancy grid and the linear cost map");
  bind_config<MapConfig>(m,
                         "Every parameter of the offline stage; defaults come from the C++ structs")
      .def("to_yaml", &dump_map_config, "Every parameter as YAML")
      .def_static("from_yaml", &parse_map_config, py::arg("text"), py::arg("source") = "<string>",
                  "Parse config YAML text (unknown keys and wrong types raise ValueError)");

  py::class_<BuildReport>(m, "BuildReport", "Figures of one map build")
      .def_readonly("input_kind", &BuildReport::input_kind)
      .def_readonly("input_points", &BuildReport::input_points)
      .def_readonly("dropped_points", &BuildReport::dropped_points)
      .def_readonly("trunks", &BuildReport::trunks)
      .def_readonly("trunk_clusters", &BuildReport::trunk_clusters)
      .def_readonly("trunk_rejected", &BuildReport::trunk_rejected)
      .def_readonly("rows", &BuildReport::rows)
      .def_readonly("corridors", &BuildReport::corridors)
      .def_readonly("nodes", &BuildReport::nodes)
      .def_readonly("edges", &BuildReport::edges)
      .def_readonly("components", &BuildReport::components)
      .def_readonly("component_sizes", &BuildReport::component_sizes)
      .def_readonly("side_lanes", &BuildReport::side_lanes,
                    "lanes along the outer side of each block's outer rows (add_side_lanes)")
      .def_readonly("connectors", &BuildReport::connectors,
                    "connectors joining the graph's parts through the cost map")
      .def_readonly("connector_length_m", &BuildReport::connector_length_m)
      .def_readonly("connector_unknown_m", &BuildReport::connector_unknown_m)
      .def_readonly("trunk_rejections", &BuildReport::trunk_rejections,
                    "(filter, clusters rejected) per trunk filter")
      .def_readonly("cropped_points", &BuildReport::cropped_points,
                    "finite points outside the grid (far structures, stray returns)")
      .def_readonly("cloud_extent_m", &BuildReport::cloud_extent_m,
                    "xmin, ymin, xmax, ymax of the input cloud [m]")
      .def_readonly("grid_extent_m", &BuildReport::grid_extent_m,
                    "xmin, ymin, xmax, ymax of the grid [m]")
      .def_readonly("ground_spacing_m", &BuildReport::ground_spacing_m,
                    "measured spacing of the ground points [m]")
      .def_readonly("seen_radius_m", &BuildReport::seen_radius_m,
                    "growth of the seen mask at that spacing [m]")
      .def_readonly("holes_filled", &BuildReport::holes_filled,
                    "enclosed unseen patches taken as free")
      .def_readonly("unknown_inside", &BuildReport::unknown_inside,
                    "share of unknown cells inside the orchard (the hull of its rows' trunks and the graph)")
      .def_readonly("warnings", &BuildReport::warnings, "quality warnings, one line each")
      .def_property_readonly(
          "stage_ms",
          [](const BuildReport& r) {
            py::dict d;
            for (const auto& [k, v] : r.stage_ms) d[py::str(k)] = v;
            return d;
          },
          "wall time per stage [ms], in stage order")
      .def_readonly("total_ms", &BuildReport::total_ms)
      .def("to_json", &report_to_json)
      .def("__repr__", [](const BuildReport& r) {
        return "<agronav.BuildReport " + r.input_kind + ": " + std::to_string(r.input_points) +
               " in, " + std::to_string(r.dropped_points) + " dropped, " +
               std::to_string(r.trunks) + " trunks, " + std::to_string(r.rows) + " rows, " +
               std::to_string(r.corridors) + " corridors, " + std::to_string(r.nodes) + " nodes, " +
               std::to_string(r.edges) + " edges, " + std::to_string(r.components) +
               " component(s), " + std::to_string(r.total_ms) + " ms>";
      });

  py::class_<OrchardMap, std::shared_ptr<OrchardMap>>(
      m, "OrchardMap", "Occupancy, cost, trunks, rows, graph and the parameters used")
      .def_readonly("config", &OrchardMap::config)
      .def_readonly("occupancy", &OrchardMap::occupancy)
      .def_readonly("cost", &OrchardMap::cost)
      .def_property_readonly(
          "trunks",
          [](const OrchardMap& om) {
            Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> a(
                static_cast<Eigen::Index>(om.trunks.size()), 4);
            for (std::size_t i = 0; i < om.trunks.size(); ++i) {
              const Trunk& t = om.trunks[i];
              a.row(static_cast<Eigen::Index>(i)) << t.center_m.x(), t.center_m.y(), t.radius_m,
                  t.points;
            }
            return move_to_numpy(std::move(a));
          },
          "(K, 4) float64 array: x, y, radius [m] and supporting points of each trunk")
      .def_readonly("rows", &OrchardMap::rows)
      .def_readonly("graph", &OrchardMap::graph)
      .def_readonly("report", &OrchardMap::report)
      .def_property(
          "geo_origin",
          [](const OrchardMap& om) -> std::optional<std::pair<double, double>> {
            if (!om.geo_origin) return std::nullopt;
            return std::pair{om.geo_origin->lon_deg, om.geo_origin->lat_deg};
          },
          [](OrchardMap& om, std::optional<std::pair<double, double>> o) {
            if (!o) {
              om.geo_origin.reset();
              return;
            }
            const GeoOrigin g{o->first, o->second};
            validate_geo_origin(g, "geo_origin");
            om.geo_origin = g;
          },
          "(lon, lat) [deg] WGS84 of the map frame's (0, 0), x east and y north, or None; "
          "saved in agronav.yaml, and with it save writes graph_wgs84.geojson and "
          "rows_wgs84.geojson")
      .def(
          "save",
          [](const OrchardMap& om, const std::filesystem::path& dir, const py::object& progress) {
            const ProgressCallback cb = wrap_progress(progress);
            py::gil_scoped_release nogil;
            save_map(om, dir.string(), cb);
          },
          py::arg("dir"), py::arg("progress") = py::none(),
          "Write the map directory (temporary sibling, renamed into place); progress(file, "
          "fraction, size) after each file")
      .def_static(
          "load",
          [](const std::filesystem::path& dir) {
            OrchardMap om;
            {
              py::gil_scoped_release nogil;
              om = load_map(dir.string());
            }
            return shared(std::move(om));
          },
          py::arg("dir"), "Read a map directory written by save")
      .def("__repr__", [](const OrchardMap& om) {
        return "<agronav.OrchardMap " + std::to_string(om.occupancy.geometry.width) + "x" +
               std::to_string(om.occupancy.geometry.height) + " cells, " +
               std::to_string(om.trunks.size()) + " trunks, " + std::to_string(om.rows.size()) +
               " rows, " + std::to_string(om.graph.corridors.size()) + " corridors, " +
               std::to_string(om.graph.nodes.size()) + " nodes, " +
               std::to_string(om.report.components) + " component(s)>";
      });

  m.def(
      "build_map",
      [](const Eigen::Ref<const PointCloud>& cloud, const MapConfig& config,
         const py::object& progress) {
        const ProgressCallback cb = wrap_progress(progress);
        OrchardMap om;
        {
          py::gil_scoped_release nogil;
          // The one copy of the points (the stages take an owning PointCloud), which also drops
          // the non-finite ones; the report counts them as build_map would.
          const Eigen::Index n = cloud.rows();
          Eigen::Index kept = 0;
          for (Eigen::Index i = 0; i < n; ++i) kept += cloud.row(i).allFinite();
          if (kept == 0 && n > 0) {
            throw std::invalid_argument("cloud: the cloud is empty (all " + std::to_string(n) +
                                        " points are NaN or infinite)");
          }
          PointCloud pc(kept, 3);
          for (Eigen::Index i = 0, k = 0; i < n; ++i) {
            if (cloud.row(i).allFinite()) pc.row(k++) = cloud.row(i);
          }
          om = build_map(pc, config, cb);
          om.report.input_points = static_cast<std::size_t>(n);
          om.report.dropped_points = static_cast<std::size_t>(n - kept);
        }
        return shared(std::move(om));
      },
      py::arg("cloud"), py::arg("config") = MapConfig{}, py::arg("progress") = py::none());
  m.def(
      "build_map_from_trees",
      [](const Eigen::Ref<const Eigen::MatrixXd>& trees, const MapConfig& config,
         const py::object& progress) {
        const std::vector<Trunk> t = trunks_from_array(trees);
        const ProgressCallback cb = wrap_progress(progress);
        OrchardMap om;
        {
          py::gil_scoped_release nogil;
          om = build_map_from_trees(t, config, cb);
        }
        return shared(std::move(om));
      },
      py::arg("trees"), py::arg("config") = MapConfig{}, py::arg("progress") = py::none());
  m.def(
      "build_map_from_rows",
      [](const std::vector<TreeRow>& rows, const MapConfig& config, const py::object& progress) {
        const ProgressCallback cb = wrap_progress(progress);
        OrchardMap om;
        {
          py::gil_scoped_release nogil;
          om = build_map_from_rows(rows, config, cb);
        }
        return shared(std::move(om));
      },
      py::arg("rows"), py::arg("config") = MapConfig{}, py::arg("progress") = py::none());
  m.def(
      "build_map_from_occupancy",
      [](const OccupancyGrid& grid, const MapConfig& config, const py::object& progress) {
        const ProgressCallback cb = wrap_progress(progress);
        OrchardMap om;
        {
          py::gil_scoped_release nogil;
          om = build_map_from_occupancy(grid, config, cb);
        }
        return shared(std::move(om));
      },
      py::arg("occupancy"), py::arg("config") = MapConfig{}, py::arg("progress") = py::none());
  m.def(
      "save_map",
      [](const OrchardMap& om, const std::string& dir, const py::object& progress) {
        const ProgressCallback cb = wrap_progress(progress);
        py::gil_scoped_release nogil;
        save_map(om, dir, cb);
      },
      py::arg("map"), py::arg("dir"), py::arg("progress") = py::none());
  py::class_<TopologicalMap> tmap(m, "TopologicalMap",
                                  "A STRANDS .tmap: named nodes with a pose, directed edges");
  tmap.def_readwrite("name", &TopologicalMap::name, "the map's pointset (and map, map_2d) name")
      .def_property_readonly(
          "node_names",
          [](const TopologicalMap& t) { return strings_of(t.nodes, &TopologicalMap::Node::name); },
          "node names, in file order")
      .def_property_readonly(
          "positions",
          [](const TopologicalMap& t) {
            Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> a(
                static_cast<Eigen::Index>(t.nodes.size()), 2);
            for (std::size_t i = 0; i < t.nodes.size(); ++i) {
              a.row(static_cast<Eigen::Index>(i)) = t.nodes[i].position_m.transpose();
            }
            return move_to_numpy(std::move(a));
          },
          "(N, 2) float64 node positions x, y [m] in the map frame")
      .def_property_readonly(
          "yaws",
          [](const TopologicalMap& t) {
            std::vector<double> a;
            for (const auto& n : t.nodes) a.push_back(n.yaw_rad);
            const auto n = static_cast<py::ssize_t>(a.size());
            return move_to_numpy(std::move(a), {n});
          },
          "(N,) float64 node headings [rad]")
      .def_property_readonly(
          "edges",
          [](const TopologicalMap& t) {
            return edge_index_pairs(t.edges, &TopologicalMap::Edge::from,
                                    &TopologicalMap::Edge::to);
          },
          "(E, 2) int64 directed edges as node indices (from, to)")
      .def("__repr__", [](const TopologicalMap& t) {
        return "<agronav.TopologicalMap '" + t.name + "' " + std::to_string(t.nodes.size()) +
               " nodes, " + std::to_string(t.edges.size()) + " directed edges>";
      });
  using EdgeText = std::string TopologicalMap::Edge::*;
  for (const auto& [name, member, doc] :
       {std::tuple<const char*, EdgeText, const char*>{"edge_ids", &TopologicalMap::Edge::edge_id,
                                                       "edge ids, in the order of edges"},
        std::tuple<const char*, EdgeText, const char*>{"actions", &TopologicalMap::Edge::action,
                                                       "each edge's action (e.g. move_base)"}}) {
    tmap.def_property_readonly(
        name, [m = member](const TopologicalMap& t) { return strings_of(t.edges, m); }, doc);
  }
  m.def("read_tmap", &read_tmap, py::arg("path"), py::call_guard<py::gil_scoped_release>());
  m.def(
      "write_tmap",
      [](const std::string& path, const TopologicalMap& t) { write_tmap(path, t); },
      py::arg("path"), py::arg("tmap"), py::call_guard<py::gil_scoped_release>());
  m.def("tmap_to_graph", &tmap_to_graph, py::arg("tmap"),
        py::call_guard<py::gil_scoped_release>());
  m.def("graph_to_tmap", &graph_to_tmap, py::arg("graph"), py::arg("name"),
        py::arg("action") = "move_base", py::call_guard<py::gil_scoped_release>());
  m.def(
      "build_map_from_tmap",
      [](const TopologicalMap& t, const MapConfig& config,
         std::optional<OccupancyGrid> occupancy) {
        OrchardMap om;
        {
          py::gil_scoped_release nogil;
          om = build_map_from_tmap(t, config, occupancy ? &*occupancy : nullptr);
        }
        return shared(std::move(om));
      },
      py::arg("tmap"), py::arg("config") = MapConfig{}, py::arg("occupancy") = py::none());
  m.def(
      "load_map",
      [](const std::string& dir) {
        OrchardMap om;
        {
          py::gil_scoped_release nogil;
          om = load_map(dir);
        }
        return shared(std::move(om));
      },
      py::arg("dir"));
  m.def(
      "build_occupancy",
      [](const Eigen::Ref<const PointCloud>& cloud, const GroundModel& ground,
         const GridConfig& config) {
        py::gil_scoped_release nogil;
        return build_occupancy(cloud, ground, config);
      },
      py::arg("cloud"), py::arg("ground"), py::arg("config") = GridConfig{});
  m.def("build_costmap", &build_costmap, py::arg("occupancy"),
        py::arg("d_max_m") = GridConfig{}.d_max_m, py::call_guard<py::gil_scoped_release>());
  m.def("linear_cost", &linear_cost, py::arg("d_m"), py::arg("d_max_m"));
  m.def("load_map_config", &load_map_config, py::arg("path"));
  m.def("parse_map_config", &parse_map_config, py::arg("text"), py::arg("source") = "<string>");
  m.def("dump_map_config", &dump_map_config, py::arg("config") = MapConfig{});
}

}  // namespace agronav::py_bindings
