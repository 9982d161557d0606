// SPDX-License-Identifier: Apache-2.0
// Synthetic orchards, the ground model and trunk detection.
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/mapping/cloud_stats.hpp"
#include "agronav/mapping/ground.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/trunks.hpp"
#include "config.hpp"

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

}  // namespace

void bind_perception(py::module_& m) {
  // ---- synthetic orchards ------------------------------------------------------------------
  py::class_<OrchardBlockSpec> block_spec(
      m, "OrchardBlockSpec",
      "One block of parallel (or curved) rows. Fields can be given as keyword arguments; assign "
      "origin_m as a whole (a copy is read).");
  block_spec.def_readwrite("rows", &OrchardBlockSpec::rows)
      .def_readwrite("trees_per_row", &OrchardBlockSpec::trees_per_row)
      .def_readwrite("row_spacing_m", &OrchardBlockSpec::row_spacing_m)
      .def_readwrite("tree_spacing_m", &OrchardBlockSpec::tree_spacing_m)
      .def_readwrite("heading_rad", &OrchardBlockSpec::heading_rad)
      .def_readwrite("origin_m", &OrchardBlockSpec::origin_m)
      .def_readwrite("curve_radius_m", &OrchardBlockSpec::curve_radius_m);
  def_attribute_config(block_spec);

  py::class_<OrchardSpec> spec(m, "OrchardSpec",
                               "A synthetic orchard (fields as keyword arguments). `blocks` is a "
                               "list: assign a new list to "
                               "change it (spec.blocks = [b]); editing an element of "
                               "spec.blocks in place changes a copy.");
  spec.def_readwrite("blocks", &OrchardSpec::blocks)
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
  AGRONAV_FIELD(canopy_offset_m);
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
  AGRONAV_FIELD(max_missing_run);
  AGRONAV_FIELD(ground_points_per_m2);
  AGRONAV_FIELD(ground_hole_fraction);
  AGRONAV_FIELD(trunk_points_per_m);
  AGRONAV_FIELD(canopy_base_spread_m);
  AGRONAV_FIELD(row_clutter_per_m2);
  AGRONAV_FIELD(row_clutter_half_width_m);
  AGRONAV_FIELD(tree_clutter_points);
  AGRONAV_FIELD(drift_m);
  AGRONAV_FIELD(drift_wavelength_m);
  AGRONAV_FIELD(far_structures_m);
  AGRONAV_FIELD(voxel_leaf_m);
#undef AGRONAV_FIELD
  def_attribute_config(spec);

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
  bind_config<GroundConfig>(m, "Settings of the local-ground estimate.");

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
  bind_config<TrunkDetectorConfig>(m, "Settings of trunk detection.");

  py::class_<TrunkStats>(m, "TrunkStats", "Counts and times of one detection run.")
      .def_readonly("input_points", &TrunkStats::input_points)
      .def_readonly("dropped_points", &TrunkStats::dropped_points)
      .def_readonly("band_points", &TrunkStats::band_points)
      .def_readonly("voxels", &TrunkStats::voxels)
      .def_readonly("clusters", &TrunkStats::clusters)
      .def_readonly("rejected", &TrunkStats::rejected)
      .def_readonly("rejected_size", &TrunkStats::rejected_size)
      .def_readonly("rejected_shape", &TrunkStats::rejected_shape)
      .def_readonly("rejected_fit", &TrunkStats::rejected_fit)
      .def_readonly("circle_trunks", &TrunkStats::circle_trunks)
      .def_readonly("blob_candidates", &TrunkStats::blob_candidates)
      .def_readonly("blob_trunks", &TrunkStats::blob_trunks)
      .def_readonly("row_trunks", &TrunkStats::row_trunks)
      .def_readonly("blob_rejected", &TrunkStats::blob_rejected)
      .def_readonly("ground_ms", &TrunkStats::ground_ms)
      .def_readonly("band_ms", &TrunkStats::band_ms)
      .def_readonly("cluster_ms", &TrunkStats::cluster_ms)
      .def_readonly("fit_ms", &TrunkStats::fit_ms)
      .def("__repr__", [](const TrunkStats& s) {
        std::ostringstream os;
        os << "TrunkStats(input_points=" << s.input_points << ", dropped_points="
           << s.dropped_points << ", band_points=" << s.band_points << ", voxels=" << s.voxels
           << ", clusters=" << s.clusters << ", rejected=" << s.rejected << " (size "
           << s.rejected_size << ", shape " << s.rejected_shape << ", fit " << s.rejected_fit
           << "), circle_trunks=" << s.circle_trunks << ", blob_trunks=" << s.blob_trunks
           << ", row_trunks=" << s.row_trunks << ", blob_rejected=" << s.blob_rejected
           << ", ms: ground "
           << s.ground_ms << ", band " << s.band_ms << ", cluster " << s.cluster_ms << ", fit "
           << s.fit_ms << ")";
        return os.str();
      });

  m.def(
      "detect_trunks",
      [](const CloudArray& cloud, const TrunkDetectorConfig& config,
         const std::optional<GroundModel>& ground) {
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
      py::arg("cloud"), py::arg("config") = TrunkDetectorConfig{}, py::arg("ground") = py::none(),
      "(trunks (M, 4) float64: x, y, radius [m], supporting points; TrunkStats); with a "
      "GroundModel, that ground instead of a new estimate");
  // ---- cloud statistics ----------------------------------------------------------------------
  py::class_<CloudStatsConfig> stats_config(m, "CloudStatsConfig",
                                            "What the figures of cloud_stats count.");
  stats_config.def_readwrite("margin_m", &CloudStatsConfig::margin_m)
      .def_readwrite("cell_m", &CloudStatsConfig::cell_m)
      .def_readwrite("ground_percentile", &CloudStatsConfig::ground_percentile)
      .def_readwrite("ground_above_m", &CloudStatsConfig::ground_above_m)
      .def_readwrite("band_min_m", &CloudStatsConfig::band_min_m)
      .def_readwrite("band_max_m", &CloudStatsConfig::band_max_m)
      .def_readwrite("trunk_gate_m", &CloudStatsConfig::trunk_gate_m)
      .def_readwrite("spread_gate_m", &CloudStatsConfig::spread_gate_m)
      .def_readwrite("canopy_min_m", &CloudStatsConfig::canopy_min_m)
      .def_readwrite("canopy_max_m", &CloudStatsConfig::canopy_max_m)
      .def_readwrite("canopy_gate_m", &CloudStatsConfig::canopy_gate_m)
      .def_readwrite("robust_quantile", &CloudStatsConfig::robust_quantile)
      .def_readwrite("ground", &CloudStatsConfig::ground);
  def_attribute_config(stats_config);

  using CS = CloudStats;
  static const std::vector<std::pair<const char*, double CS::*>> kStatFields = {
      {"block_area_m2", &CS::block_area_m2},
      {"bbox_area_m2", &CS::bbox_area_m2},
      {"bbox_to_block", &CS::bbox_to_block},
      {"points_per_m2", &CS::points_per_m2},
      {"ground_points_per_m2", &CS::ground_points_per_m2},
      {"ground_empty_cell_fraction", &CS::ground_empty_cell_fraction},
      {"ground_nn_median_m", &CS::ground_nn_median_m},
      {"ground_nn_p90_m", &CS::ground_nn_p90_m},
      {"band_points_median", &CS::band_points_median},
      {"band_points_min", &CS::band_points_min},
      {"band_spread_rms_median_m", &CS::band_spread_rms_median_m},
      {"centroid_offset_median_m", &CS::centroid_offset_median_m},
      {"centroid_offset_p90_m", &CS::centroid_offset_p90_m},
      {"band_non_trunk_fraction", &CS::band_non_trunk_fraction},
      {"canopy_points_median", &CS::canopy_points_median},
  };
  py::class_<CS> cs(m, "CloudStats", "Figures of a cloud around its trees (see cloud_stats).");
  cs.def_readonly("points", &CS::points).def_readonly("trunks", &CS::trunks);
  for (const auto& [name, member] : kStatFields) {
    const auto mp = member;
    cs.def_property_readonly(name, [mp](const CS& s) { return s.*mp; });
  }
  cs.def("to_dict", [](const CS& s) {
    py::dict d;
    d["points"] = s.points;
    d["trunks"] = s.trunks;
    for (const auto& [name, member] : kStatFields) d[name] = s.*member;
    return d;
  });
  cs.def("__repr__", [](const CS& s) {
    std::ostringstream os;
    os << "CloudStats(points=" << s.points << ", trunks=" << s.trunks;
    for (const auto& [name, member] : kStatFields) os << ", " << name << "=" << s.*member;
    os << ")";
    return os.str();
  });

  m.def(
      "cloud_stats",
      [](const CloudArray& cloud, const std::vector<Eigen::Vector2d>& trunks,
         const CloudStatsConfig& config) {
        const auto view = cloud_view(cloud);
        py::gil_scoped_release release;
        return cloud_stats(Eigen::Ref<const PointCloud>(view), trunks, config);
      },
      py::arg("cloud"), py::arg("trunks"), py::arg("config") = CloudStatsConfig{},
      "CloudStats of an (N, 3) cloud around the trunk centres [(x, y), ...] [m]");
  m.def("lio_sam_apple_reference", &lio_sam_apple_reference,
        "The figures of a real LIO-SAM apple-orchard map (CloudStats; 0 where not given).");
}

}  // namespace agronav::py_bindings
