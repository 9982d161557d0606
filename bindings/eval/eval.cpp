// SPDX-License-Identifier: Apache-2.0
// Metrics of Table I and the RANSAC midline baseline.
#include <stdexcept>
#include <string>

#include "agronav/eval/metrics.hpp"
#include "agronav/eval/ransac.hpp"
#include "agronav/eval/baselines.hpp"
#include "config.hpp"
#include "common.hpp"

namespace agronav::py_bindings {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using PointsRef = Eigen::Ref<const Points>;

/// An (N, 2) or (N, 3) array (x, y[, yaw]) as a polyline; `name` goes into the error message.
Polyline2D to_polyline(const PointsRef& a, const char* name) {
  if (a.cols() != 2 && a.cols() != 3) {
    throw std::invalid_argument(std::string(name) + ": expected shape (N, 2) or (N, 3), got (" +
                                std::to_string(a.rows()) + ", " + std::to_string(a.cols()) + ")");
  }
  Polyline2D out;
  out.reserve(a.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i) out.emplace_back(a(i, 0), a(i, 1));
  return out;
}

std::vector<Polyline2D> to_polylines(const std::vector<Points>& lines, const char* name) {
  std::vector<Polyline2D> out;
  for (const auto& l : lines) out.push_back(to_polyline(l, name));
  return out;
}

py::array_t<double> points_to_numpy(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<double> flat;
  flat.reserve(2 * pts.size());
  for (const auto& p : pts) {
    flat.push_back(p.x());
    flat.push_back(p.y());
  }
  return move_to_numpy(std::move(flat), {static_cast<py::ssize_t>(pts.size()), 2});
}

py::array_t<double> vec_to_numpy(std::vector<double> v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return move_to_numpy(std::move(v), {n});
}

Pose2D to_pose(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

std::string summary_repr(const Summary& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "Summary(mean=%.4f, std=%.4f, min=%.4f, max=%.4f, count=%d)",
                s.mean, s.std, s.min, s.max, s.count);
  return buf;
}

}  // namespace

void bind_eval(py::module_& m) {
  py::class_<PathMetricsConfig> metrics_config(m, "PathMetricsConfig",
                                               "Settings of the path metrics");
  metrics_config.def_readwrite("points_per_corridor", &PathMetricsConfig::points_per_corridor,
                     "reference points per traversed corridor, first to last tree")
      .def_readwrite("min_coverage", &PathMetricsConfig::min_coverage,
                     "fraction of a centerline the path must follow within half the spacing")
      .def_readwrite("coverage_step_m", &PathMetricsConfig::coverage_step_m,
                     "sampling of a centerline for the coverage test [m]");
  def_attribute_config(metrics_config);

  py::class_<Summary>(m, "Summary", "mean, population std (ddof=0), min, max and count")
      .def(py::init<>())
      .def_readonly("mean", &Summary::mean)
      .def_readonly("std", &Summary::std)
      .def_readonly("min", &Summary::min)
      .def_readonly("max", &Summary::max)
      .def_readonly("count", &Summary::count)
      .def("__repr__", &summary_repr);

  py::class_<PathMetrics>(m, "PathMetrics", "Metrics of one path against ground truth")
      .def_readonly("corridors", &PathMetrics::corridors)
      .def_property_readonly(
          "reference_points",
          [](const PathMetrics& pm) { return points_to_numpy(pm.reference_points); },
          "(K, 2) reference points on the traversed centerlines [m]")
      .def_property_readonly(
          "errors_m", [](const PathMetrics& pm) { return vec_to_numpy(pm.errors_m); },
          "(K,) row-center error per reference point [m]")
      .def_property_readonly(
          "clearances_m", [](const PathMetrics& pm) { return vec_to_numpy(pm.clearances_m); },
          "(K,) trunk clearance per reference point [m]")
      .def_readonly("error", &PathMetrics::error)
      .def_readonly("clearance", &PathMetrics::clearance)
      .def_readonly("length_m", &PathMetrics::length_m)
      .def_readonly("min_trunk_distance_m", &PathMetrics::min_trunk_distance_m)
      .def_readonly("min_trunk_surface_m", &PathMetrics::min_trunk_surface_m)
      .def_readonly("row_crossings", &PathMetrics::row_crossings)
      .def("__repr__", [](const PathMetrics& pm) {
        char buf[256];
        std::snprintf(
            buf, sizeof buf,
            "<agronav.PathMetrics %zu corridors, error %.3f (±%.3f) / %.3f m, length %.2f m, "
            "clearance %.3f (±%.3f) / %.3f m, %d crossings>",
            pm.corridors.size(), pm.error.mean, pm.error.std, pm.error.max, pm.length_m,
            pm.clearance.mean, pm.clearance.std, pm.clearance.min, pm.row_crossings);
        return std::string(buf);
      });

  m.def("summarize", &summarize, py::arg("values"));
  m.def(
      "polyline_length",
      [](const PointsRef& path) { return polyline_length(to_polyline(path, "path")); },
      py::arg("path"));
  m.def(
      "reference_points",
      [](const PointsRef& centerline, int count) {
        return points_to_numpy(reference_points(to_polyline(centerline, "centerline"), count));
      },
      py::arg("centerline"), py::arg("count") = PathMetricsConfig{}.points_per_corridor);
  m.def(
      "corridor_coverage",
      [](const PointsRef& path, const PointsRef& centerline, double radius_m, double step_m) {
        return corridor_coverage(to_polyline(path, "path"), to_polyline(centerline, "centerline"),
                                 radius_m, step_m);
      },
      py::arg("path"), py::arg("centerline"), py::arg("radius_m"),
      py::arg("step_m") = PathMetricsConfig{}.coverage_step_m);
  m.def(
      "traversed_corridors_of",
      [](const PointsRef& path, const std::vector<Points>& centerlines,
         const std::vector<double>& spacings_m, const PathMetricsConfig& config) {
        if (centerlines.size() != spacings_m.size()) {
          throw std::invalid_argument("spacings_m: one spacing per centerline is needed");
        }
        std::vector<OrchardTruth::Corridor> cs;
        for (std::size_t i = 0; i < centerlines.size(); ++i) {
          OrchardTruth::Corridor c{};
          c.centerline = to_polyline(centerlines[i], "centerlines");
          c.spacing_m = spacings_m[i];
          cs.push_back(std::move(c));
        }
        return traversed_corridors(to_polyline(path, "path"), cs, config);
      },
      py::arg("path"), py::arg("centerlines"), py::arg("spacings_m"),
      py::arg("config") = PathMetricsConfig{});
  m.def(
      "count_crossings",
      [](const PointsRef& path, const std::vector<Points>& lines) {
        return count_crossings(to_polyline(path, "path"), to_polylines(lines, "lines"));
      },
      py::arg("path"), py::arg("lines"));
  m.def(
      "row_extent",
      [](const PointsRef& line, const PointsRef& trees) {
        return points_to_numpy(row_extent(to_polyline(line, "line"), to_polyline(trees, "trees")));
      },
      py::arg("line"), py::arg("trees"),
      "(M, 2) part of a row line between its first and last standing tree");
  m.def(
      "clearance_profile",
      [](const PointsRef& path, const PointsRef& trunks) {
        return vec_to_numpy(
            clearance_profile(to_polyline(path, "path"), to_polyline(trunks, "trunks")));
      },
      py::arg("path"), py::arg("trunks"));
  m.def(
      "evaluate_path_arrays",
      [](const PointsRef& path, const std::vector<Points>& centerlines, const PointsRef& trunks,
         const std::vector<double>& trunk_radii, const std::vector<Points>& rows,
         const PathMetricsConfig& config, const std::vector<int>& corridor_ids) {
        const Polyline2D p = to_polyline(path, "path");
        const auto cl = to_polylines(centerlines, "centerlines");
        const Polyline2D t = to_polyline(trunks, "trunks");
        const auto rl = to_polylines(rows, "rows");
        py::gil_scoped_release release;
        return evaluate_path(p, cl, t, trunk_radii, rl, config, corridor_ids);
      },
      py::arg("path"), py::arg("centerlines"), py::arg("trunks"), py::arg("trunk_radii"),
      py::arg("rows"), py::arg("config") = PathMetricsConfig{},
      py::arg("corridor_ids") = std::vector<int>{});
  bind_config<RansacConfig>(m, "Settings of the RANSAC midline baseline");

  py::class_<RowLineFit>(m, "RowLineFit")
      .def_readonly("ok", &RowLineFit::ok)
      .def_readonly("point", &RowLineFit::point)
      .def_readonly("direction", &RowLineFit::direction)
      .def_readonly("inliers", &RowLineFit::inliers);
  py::class_<MidlineEstimate>(m, "MidlineEstimate")
      .def_readonly("ok", &MidlineEstimate::ok)
      .def_readonly("left", &MidlineEstimate::left)
      .def_readonly("right", &MidlineEstimate::right)
      .def_readonly("point", &MidlineEstimate::point)
      .def_readonly("direction", &MidlineEstimate::direction)
      .def_readonly("half_width_m", &MidlineEstimate::half_width_m)
      .def("__repr__", [](const MidlineEstimate& e) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "<agronav.MidlineEstimate ok=%d point=(%.3f, %.3f) direction=(%.3f, %.3f) "
                      "half_width=%.3f m>",
                      e.ok ? 1 : 0, e.point.x(), e.point.y(), e.direction.x(), e.direction.y(),
                      e.half_width_m);
        return std::string(buf);
      });

  m.def(
      "estimate_midline",
      [](const PointsRef& trunks, const std::array<double, 3>& pose, const RansacConfig& config,
         std::uint64_t seed) {
        const Polyline2D t = to_polyline(trunks, "trunks");
        return estimate_midline(t, to_pose(pose), config, seed);
      },
      py::arg("trunks"), py::arg("pose"), py::arg("config") = RansacConfig{},
      py::arg("seed") = RansacConfig{}.seed);
  m.def(
      "ransac_midline_plan",
      [](const OrchardMap& map, const std::array<double, 3>& start,
         const std::array<double, 3>& goal, const PointsRef& via, const RansacConfig& config,
         const ObstacleModel& obstacles, double resample_step_m) {
        Polyline2D v;
        if (via.size() > 0) v = to_polyline(via, "via");
        py::gil_scoped_release release;
        return ransac_midline_plan(map, to_pose(start), to_pose(goal), v, config, obstacles,
                                   resample_step_m);
      },
      py::arg("map"), py::arg("start"), py::arg("goal"), py::arg("via"),
      py::arg("config") = RansacConfig{}, py::arg("obstacles") = ObstacleModel{},
      py::arg("resample_step_m") = SmoothingConfig{}.resample_step_m);
  m.def(
      "plan_with",
      [](const Planner& planner, const std::string& method, const py::object& start,
         const py::object& goal, const py::object& via) {
        const PlanMethod mth = plan_method_from_string(method);
        const Pose2D s = pose_from(start, "start");
        const Pose2D g = pose_from(goal, "goal");
        const std::vector<Eigen::Vector2d> v = points_from(via, "via");
        py::gil_scoped_release release;
        return plan_with(planner, mth, s, g, v);
      },
      py::arg("planner"), py::arg("method"), py::arg("start"), py::arg("goal"),
      py::arg("via") = py::none(),
      "A path by 'agronav', 'astar', 'thetastar' or 'ransac' on the planner's map and settings");
}

}  // namespace agronav::py_bindings
