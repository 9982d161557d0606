// SPDX-License-Identifier: Apache-2.0
// Synthetic orchards, the ground model and trunk detection.
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/ground.hpp"
#include "agronav/synthetic.hpp"
#include "agronav/trunks.hpp"
#include "common.hpp"

namespace agronav::py_bindings {
namespace {

using CloudArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

/// A zero-copy view of an (N, 3) float32 array (forcecast copies other dtypes once).
Eigen::Map<const PointCloud> cloud_view(const CloudArray& a, const char* name = "cloud") {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::ostringstream os;
    os << name << ": must have shape (N, 3), got (";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
    os << ")";
    throw std::invalid_argument(os.str());
  }
  return {a.data(), static_cast<Eigen::Index>(a.shape(0)), 3};
}

/// Trunks as an (M, 4) float64 array: x, y, radius [m], supporting points.
py::array_t<double> trunks_to_numpy(const std::vector<Trunk>& trunks) {
  std::vector<double> v;
  v.reserve(trunks.size() * 4);
  for (const auto& t : trunks) {
    v.insert(v.end(), {t.center_m.x(), t.center_m.y(), t.radius_m, double(t.points)});
  }
  return move_to_numpy(std::move(v), {static_cast<py::ssize_t>(trunks.size()), 4});
}

py::array_t<double> polyline_to_numpy(const Polyline2D& l) {
  std::vector<double> v;
  for (const auto& p : l) v.insert(v.end(), {p.x(), p.y()});
  return move_to_numpy(std::move(v), {static_cast<py::ssize_t>(l.size()), 2});
}

template <typename T>
std::string fields_repr(const char* name, const T& obj,
                        const std::vector<std::pair<const char*, double T::*>>& fields) {
  std::ostringstream os;
  os << name << "(";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    os << (i ? ", " : "") << fields[i].first << "=" << obj.*(fields[i].second);
  }
  os << ")";
  return os.str();
}

/// A default object with the given fields set (Python keyword arguments); an unknown field name
/// raises ValueError naming it.
template <typename T>
T from_kwargs(const char* type, const py::kwargs& kw) {
  T obj;
  py::object view = py::cast(&obj, py::return_value_policy::reference);
  for (const auto& item : kw) {
    const std::string key = py::str(item.first);
    if (key.rfind("_", 0) == 0 || !py::hasattr(view, key.c_str())) {
      throw std::invalid_argument(std::string(type) + ": unknown field '" + key + "'");
    }
    view.attr(key.c_str()) = item.second;
  }
  return obj;
}

}  // namespace

void bind_perception(py::module_& m) {
  // ---- synthetic orchards ------------------------------------------------------------------
  py::class_<OrchardBlockSpec>(m, "OrchardBlockSpec",
                               "One block of parallel (or curved) rows. Fields can be given as "
                               "keyword arguments; assign origin_m as a whole (a copy is read).")
      .def(py::init([](const py::kwargs& kw) {
        return from_kwargs<OrchardBlockSpec>("OrchardBlockSpec", kw);
      }))
      .def_readwrite("rows", &OrchardBlockSpec::rows)
      .def_readwrite("trees_per_row", &OrchardBlockSpec::trees_per_row)
      .def_readwrite("row_spacing_m", &OrchardBlockSpec::row_spacing_m)
      .def_readwrite("tree_spacing_m", &OrchardBlockSpec::tree_spacing_m)
      .def_readwrite("heading_rad", &OrchardBlockSpec::heading_rad)
      .def_readwrite("origin_m", &OrchardBlockSpec::origin_m)
      .def_readwrite("curve_radius_m", &OrchardBlockSpec::curve_radius_m)
      .def("__repr__", [](const OrchardBlockSpec& b) {
        std::ostringstream os;
        os << "OrchardBlockSpec(rows=" << b.rows << ", trees_per_row=" << b.trees_per_row
           << ", row_spacing_m=" << b.row_spacing_m << ", tree_spacing_m=" << b.tree_spacing_m
           << ", heading_rad=" << b.heading_rad << ", origin_m=(" << b.origin_m.x() << ", "
           << b.origin_m.y() << "), curve_radius_m=" << b.curve_radius_m << ")";
        return os.str();
      });

  py::class_<OrchardSpec> spec(m, "OrchardSpec",
                               "A synthetic orchard (fields as keyword arguments). `blocks` is a "
                               "list: assign a new list to "
                               "change it (spec.blocks = [b]); editing an element of "
                               "spec.blocks in place changes a copy.");
  spec.def(py::init(
               [](const py::kwargs& kw) { return from_kwargs<OrchardSpec>("OrchardSpec", kw); }))
      .def_readwrite("blocks", &OrchardSpec::blocks)
      .def_readwrite("seed", &OrchardSpec::seed)
      .def_readwrite("trunk_sides_only", &OrchardSpec::trunk_sides_only);
#define AGRONAV_FIELD(f) spec.def_readwrite(#f, &OrchardSpec::f)
  AGRONAV_FIELD(density);
  AGRONAV_FIELD(trunk_radius_min_m);
  AGRONAV_FIELD(trunk_radius_max_m);
  AGRONAV_FIELD(canopy_base_m);
  AGRONAV_FIELD(canopy_radius_min_m);
  AGRONAV_FIELD(canopy_radius_max_m);
  AGRONAV_FIELD(canopy_top_m);
  AGRONAV_FIELD(ground_slope);
  AGRONAV_FIELD(slope_heading_rad);
  AGRONAV_FIELD(undulation_m);
  AGRONAV_FIELD(undulation_wavelength_m);
  AGRONAV_FIELD(ground_noise_m);
  AGRONAV_FIELD(trunk_position_noise_m);
  AGRONAV_FIELD(trunk_surface_noise_m);
  AGRONAV_FIELD(grass_tufts_per_100m2);
  AGRONAV_FIELD(low_branch_probability);
  AGRONAV_FIELD(sucker_probability);
  AGRONAV_FIELD(outlier_fraction);
  AGRONAV_FIELD(trunk_side_half_angle_rad);
  AGRONAV_FIELD(surface_keep_fraction);
  AGRONAV_FIELD(point_spacing_m);
  AGRONAV_FIELD(headland_m);
#undef AGRONAV_FIELD
  spec.def("__repr__", [](const OrchardSpec& s) {
    std::ostringstream os;
    int trees = 0;
    for (const auto& b : s.blocks) trees += b.rows * b.trees_per_row;
    os << "OrchardSpec(" << s.blocks.size() << " blocks, " << trees << " positions, density="
       << s.density << ", slope=" << s.ground_slope << ", undulation_m=" << s.undulation_m
       << ", point_spacing_m=" << s.point_spacing_m << ", seed=" << s.seed << ")";
    return os.str();
  });

  m.def("orchard_preset", &orchard_preset, py::arg("name"),
        "A named OrchardSpec (see orchard_preset_names()).");
  m.def("orchard_preset_names", &orchard_preset_names);
  m.def("orchard_ground_height", &orchard_ground_height, py::arg("spec"), py::arg("x_m"),
        py::arg("y_m"), "The true terrain height of a synthetic orchard [m].");

  using Truth = OrchardTruth;
  py::class_<Truth::Tree>(m, "OrchardTree", "A true tree: centre, radius, block and row.")
      .def_readonly("center_m", &Truth::Tree::center_m)
      .def_readonly("radius_m", &Truth::Tree::radius_m)
      .def_readonly("block", &Truth::Tree::block)
      .def_readonly("row", &Truth::Tree::row, "row index within the block")
      .def("__repr__", [](const Truth::Tree& t) {
        std::ostringstream os;
        os << "OrchardTree(center_m=(" << t.center_m.x() << ", " << t.center_m.y()
           << "), radius_m=" << t.radius_m << ", block=" << t.block << ", row=" << t.row << ")";
        return os.str();
      });
  py::class_<Truth::Row>(m, "OrchardRow", "A true tree line through all layout positions.")
      .def_readonly("block", &Truth::Row::block)
      .def_property_readonly(
          "line", [](const Truth::Row& r) { return polyline_to_numpy(r.line); },
          "(K, 2) [m]: 2 points for a straight row, <= 0.5 m steps on an arc")
      .def("__repr__", [](const Truth::Row& r) {
        return "OrchardRow(block=" + std::to_string(r.block) + ", " +
               std::to_string(r.line.size()) + " points)";
      });
  py::class_<Truth::Corridor>(m, "OrchardCorridor", "The centerline between two adjacent rows.")
      .def_readonly("block", &Truth::Corridor::block)
      .def_readonly("row_a", &Truth::Corridor::row_a, "index into OrchardTruth.rows")
      .def_readonly("row_b", &Truth::Corridor::row_b, "index into OrchardTruth.rows")
      .def_readonly("spacing_m", &Truth::Corridor::spacing_m)
      .def_property_readonly(
          "centerline", [](const Truth::Corridor& c) { return polyline_to_numpy(c.centerline); },
          "(K, 2) [m], first to last position")
      .def("__repr__", [](const Truth::Corridor& c) {
        std::ostringstream os;
        os << "OrchardCorridor(block=" << c.block << ", rows " << c.row_a << "-" << c.row_b
           << ", spacing_m=" << c.spacing_m << ")";
        return os.str();
      });
  py::class_<Truth>(m, "OrchardTruth", "Ground truth of a synthetic orchard.")
      .def_property_readonly(
          "trees",
          [](const Truth& t) {
            std::vector<double> v;
            for (const auto& tr : t.trees) {
              v.insert(v.end(), {tr.center_m.x(), tr.center_m.y(), tr.radius_m});
            }
            return move_to_numpy(std::move(v), {static_cast<py::ssize_t>(t.trees.size()), 3});
          },
          "(T, 3) float64: x, y, radius [m] of every kept tree")
      .def_property_readonly(
          "tree_block_row",
          [](const Truth& t) {
            std::vector<std::int32_t> v;
            for (const auto& tr : t.trees) v.insert(v.end(), {tr.block, tr.row});
            return move_to_numpy(std::move(v), {static_cast<py::ssize_t>(t.trees.size()), 2});
          },
          "(T, 2) int32: block and row (within the block) of each tree")
      .def_readonly("tree_list", &Truth::trees, "the trees as OrchardTree objects")
      .def_readonly("rows", &Truth::rows)
      .def_readonly("corridors", &Truth::corridors)
      .def("to_json", &truth_to_json, "the truth.json text of `agronav_plan simulate`")
      .def("__repr__", [](const Truth& t) {
        return "OrchardTruth(" + std::to_string(t.trees.size()) + " trees, " +
               std::to_string(t.rows.size()) + " rows, " + std::to_string(t.corridors.size()) +
               " corridors)";
      });

  m.def(
      "simulate_orchard",
      [](const OrchardSpec& s) {
        SyntheticOrchard o;
        {
          py::gil_scoped_release release;
          o = simulate_orchard(s);
        }
        return py::make_tuple(move_to_numpy(std::move(o.cloud)), std::move(o.truth));
      },
      py::arg("spec"), "(cloud (N, 3) float32 [m], OrchardTruth)");

  // ---- ground --------------------------------------------------------------------------------
  py::class_<GroundConfig>(m, "GroundConfig", "Settings of the local-ground estimate.")
      .def(py::init(
          [](const py::kwargs& kw) { return from_kwargs<GroundConfig>("GroundConfig", kw); }))
      .def_readwrite("cell_m", &GroundConfig::cell_m)
      .def_readwrite("max_slope", &GroundConfig::max_slope)
      .def_readwrite("percentile", &GroundConfig::percentile)
      .def_readwrite("min_points", &GroundConfig::min_points)
      .def_readwrite("outlier_margin_m", &GroundConfig::outlier_margin_m)
      .def_readwrite("smoothing_passes", &GroundConfig::smoothing_passes)
      .def_readwrite("refine_band_m", &GroundConfig::refine_band_m)
      .def("__repr__", [](const GroundConfig& c) {
        std::ostringstream os;
        os << "GroundConfig(cell_m=" << c.cell_m << ", max_slope=" << c.max_slope
           << ", percentile=" << c.percentile << ", min_points=" << c.min_points
           << ", outlier_margin_m=" << c.outlier_margin_m
           << ", smoothing_passes=" << c.smoothing_passes << ", refine_band_m=" << c.refine_band_m
           << ")";
        return os.str();
      });

  py::class_<GroundModel>(m, "GroundModel", "Grid of local ground heights.")
      .def_readonly("origin_x_m", &GroundModel::origin_x_m)
      .def_readonly("origin_y_m", &GroundModel::origin_y_m)
      .def_readonly("cell_m", &GroundModel::cell_m)
      .def_readonly("width", &GroundModel::width)
      .def_readonly("height", &GroundModel::height)
      .def_property_readonly("z_m",
                             [](const GroundModel& g) {
                               std::vector<float> copy = g.z_m;
                               return move_to_numpy(std::move(copy), {g.height, g.width});
                             },
                             "(height, width) float32 ground heights, row 0 = lowest y (a copy)")
      .def("height_at", &GroundModel::height_at, py::arg("x_m"), py::arg("y_m"))
      .def("__repr__", [](const GroundModel& g) {
        std::ostringstream os;
        os << "<agronav.GroundModel " << g.width << "x" << g.height << " cells of " << g.cell_m
           << " m at (" << g.origin_x_m << ", " << g.origin_y_m << ")>";
        return os.str();
      });

  m.def(
      "estimate_ground",
      [](const CloudArray& cloud, const GroundConfig& config) {
        const auto view = cloud_view(cloud);
        py::gil_scoped_release release;
        return estimate_ground(Eigen::Ref<const PointCloud>(view), config);
      },
      py::arg("cloud"), py::arg("config") = GroundConfig{});

  // ---- trunks --------------------------------------------------------------------------------
  py::class_<TrunkDetectorConfig> tc(m, "TrunkDetectorConfig", "Settings of trunk detection.");
  tc.def(py::init([](const py::kwargs& kw) {
      return from_kwargs<TrunkDetectorConfig>("TrunkDetectorConfig", kw);
    }))
      .def_readwrite("ground", &TrunkDetectorConfig::ground)
      .def_readwrite("min_cluster_points", &TrunkDetectorConfig::min_cluster_points)
      .def_readwrite("max_cluster_points", &TrunkDetectorConfig::max_cluster_points);
#define AGRONAV_FIELD(f) tc.def_readwrite(#f, &TrunkDetectorConfig::f)
  AGRONAV_FIELD(band_min_m);
  AGRONAV_FIELD(band_max_m);
  AGRONAV_FIELD(voxel_m);
  AGRONAV_FIELD(cluster_tolerance_m);
  AGRONAV_FIELD(min_radius_m);
  AGRONAV_FIELD(max_radius_m);
  AGRONAV_FIELD(max_footprint_m);
  AGRONAV_FIELD(min_vertical_fraction);
  AGRONAV_FIELD(circle_inlier_m);
  AGRONAV_FIELD(min_inlier_fraction);
  AGRONAV_FIELD(max_fit_rmse_m);
#undef AGRONAV_FIELD
  tc.def("__repr__", [](const TrunkDetectorConfig& c) {
    std::string r = fields_repr<TrunkDetectorConfig>(
        "TrunkDetectorConfig", c,
        {{"band_min_m", &TrunkDetectorConfig::band_min_m},
         {"band_max_m", &TrunkDetectorConfig::band_max_m},
         {"voxel_m", &TrunkDetectorConfig::voxel_m},
         {"cluster_tolerance_m", &TrunkDetectorConfig::cluster_tolerance_m},
         {"min_radius_m", &TrunkDetectorConfig::min_radius_m},
         {"max_radius_m", &TrunkDetectorConfig::max_radius_m},
         {"max_footprint_m", &TrunkDetectorConfig::max_footprint_m},
         {"min_vertical_fraction", &TrunkDetectorConfig::min_vertical_fraction},
         {"circle_inlier_m", &TrunkDetectorConfig::circle_inlier_m},
         {"min_inlier_fraction", &TrunkDetectorConfig::min_inlier_fraction},
         {"max_fit_rmse_m", &TrunkDetectorConfig::max_fit_rmse_m}});
    r.pop_back();  // the closing parenthesis
    return r + ", min_cluster_points=" + std::to_string(c.min_cluster_points) +
           ", max_cluster_points=" + std::to_string(c.max_cluster_points) +
           ", ground=" + py::repr(py::cast(c.ground)).cast<std::string>() + ")";
  });

  py::class_<TrunkStats>(m, "TrunkStats", "Counts and times of one detection run.")
      .def_readonly("input_points", &TrunkStats::input_points)
      .def_readonly("dropped_points", &TrunkStats::dropped_points)
      .def_readonly("band_points", &TrunkStats::band_points)
      .def_readonly("voxels", &TrunkStats::voxels)
      .def_readonly("clusters", &TrunkStats::clusters)
      .def_readonly("rejected", &TrunkStats::rejected)
      .def_readonly("ground_ms", &TrunkStats::ground_ms)
      .def_readonly("band_ms", &TrunkStats::band_ms)
      .def_readonly("cluster_ms", &TrunkStats::cluster_ms)
      .def_readonly("fit_ms", &TrunkStats::fit_ms)
      .def("__repr__", [](const TrunkStats& s) {
        std::ostringstream os;
        os << "TrunkStats(input_points=" << s.input_points << ", dropped_points="
           << s.dropped_points << ", band_points=" << s.band_points << ", voxels=" << s.voxels
           << ", clusters=" << s.clusters << ", rejected=" << s.rejected << ", ms: ground "
           << s.ground_ms << ", band " << s.band_ms << ", cluster " << s.cluster_ms << ", fit "
           << s.fit_ms << ")";
        return os.str();
      });

  m.def(
      "detect_trunks",
      [](const CloudArray& cloud, const TrunkDetectorConfig& config,
         const GroundModel* ground) {
        const auto view = cloud_view(cloud);
        TrunkStats stats;
        std::vector<Trunk> trunks;
        {
          py::gil_scoped_release release;
          const Eigen::Ref<const PointCloud> ref(view);
          trunks = ground ? detect_trunks(ref, *ground, config, &stats)
                          : detect_trunks(ref, config, &stats);
        }
        return py::make_tuple(trunks_to_numpy(trunks), stats);
      },
      py::arg("cloud"), py::arg("config") = TrunkDetectorConfig{}, py::arg("ground") = nullptr,
      "(trunks (M, 4) float64: x, y, radius [m], supporting points; TrunkStats); with a "
      "GroundModel, that ground instead of a new estimate");
}

}  // namespace agronav::py_bindings
