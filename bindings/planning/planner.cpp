// SPDX-License-Identifier: Apache-2.0
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/mapping/orchard_map.hpp"
#include "agronav/core/grid_search.hpp"
#include "agronav/planning/planner.hpp"
#include "common.hpp"
#include "config.hpp"

namespace agronav::py_bindings {

Pose2D pose_from(const py::object& o, const char* name) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || a.ndim() != 1 || (a.shape(0) != 3 && a.shape(0) != 2)) {
    throw std::invalid_argument(std::string(name) + " must be (x, y, yaw) or (x, y)");
  }
  return {a.at(0), a.at(1), a.shape(0) == 3 ? a.at(2) : 0.0};
}

std::vector<Eigen::Vector2d> points_from(const py::object& o, const char* name) {
  std::vector<Eigen::Vector2d> out;
  if (o.is_none()) return out;
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a) throw std::invalid_argument(std::string(name) + " must be a sequence of (x, y)");
  if (a.size() == 0) return out;
  if (a.ndim() != 2 || a.shape(1) != 2) {
    throw std::invalid_argument(std::string(name) + " must have shape (N, 2)");
  }
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(a.at(i, 0), a.at(i, 1));
  return out;
}

namespace {

using RowMatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using RowMatrixX2i = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;

Eigen::Vector2i cell_from(const py::object& o, const char* name) {
  const auto a = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || a.ndim() != 1 || a.shape(0) != 2) {
    throw std::invalid_argument(std::string(name) + " must be a cell (col, row)");
  }
  return {a.at(0), a.at(1)};
}

py::object cells_to_numpy(const std::optional<CellPath>& path) {
  if (!path) return py::none();
  RowMatrixX2i m(static_cast<Eigen::Index>(path->size()), 2);
  for (std::size_t i = 0; i < path->size(); ++i) m.row(static_cast<Eigen::Index>(i)) = (*path)[i];
  return move_to_numpy(std::move(m));
}

/// Runs search(start_cell, goal_cell) without the GIL: (N, 2) int cells or None.
template <typename Search>
py::object grid_search_cells(const py::object& start, const py::object& goal, Search&& search) {
  const Eigen::Vector2i s = cell_from(start, "start"), g = cell_from(goal, "goal");
  std::optional<CellPath> path;
  {
    py::gil_scoped_release release;
    path = search(s, g);
  }
  return cells_to_numpy(path);
}

std::uint8_t checked_lethal(int v) {
  if (v < 1 || v > 255) throw std::invalid_argument("lethal_from must be in [1, 255]");
  return static_cast<std::uint8_t>(v);
}

}  // namespace

void bind_planner(py::module_& m) {
  py::enum_<PlanStatus>(m, "PlanStatus", "Outcome of a query (Nav2 ComputePathToPose style)")
      .value("OK", PlanStatus::kOk)
      .value("START_OUTSIDE_MAP", PlanStatus::kStartOutsideMap)
      .value("GOAL_OUTSIDE_MAP", PlanStatus::kGoalOutsideMap)
      .value("START_OCCUPIED", PlanStatus::kStartOccupied)
      .value("GOAL_OCCUPIED", PlanStatus::kGoalOccupied)
      .value("INVALID_VIA", PlanStatus::kInvalidVia)
      .value("NO_VALID_PATH", PlanStatus::kNoValidPath)
      .value("LIMIT_EXCEEDED", PlanStatus::kLimitExceeded);

  bind_config<SmoothingConfig>(m, "B-spline smoothing, resampling and the safety check");
  bind_config<ThetaStarConfig>(m, "Theta*'s cost weights (nav2_theta_star_planner)");
  bind_config<PlannerConfig>(m, "Settings of the online stage (defaults in C++)");
  m.def("parse_planner_config", &parse_planner_config, py::arg("text"),
        py::arg("source") = "<string>");
  m.def("load_planner_config", &load_planner_config, py::arg("path"));
  m.def("dump_planner_config", &dump_planner_config, py::arg("config") = PlannerConfig{});
  m.def("inscribed_radius_m", &inscribed_radius_m, py::arg("config"),
        "the radius the planner inflates by: the footprint's inscribed radius, else "
        "robot_radius_m [m]");

  py::class_<StageTimes>(m, "StageTimes", "Wall time of each stage of one query [ms]")
      .def_readonly("snap_ms", &StageTimes::snap_ms)
      .def_readonly("graph_search_ms", &StageTimes::graph_search_ms)
      .def_readonly("entry_exit_ms", &StageTimes::entry_exit_ms)
      .def_readonly("smoothing_ms", &StageTimes::smoothing_ms)
      .def_readonly("grid_search_ms", &StageTimes::grid_search_ms)
      .def_readonly("total_ms", &StageTimes::total_ms);

  py::class_<PlanResult>(m, "PlanResult")
      .def_readonly("status", &PlanResult::status)
      .def_readonly("message", &PlanResult::message)
      .def_property_readonly("ok", &PlanResult::ok)
      .def_property_readonly(
          "poses",
          [](const PlanResult& r) {
            RowMatrixX3d p(static_cast<Eigen::Index>(r.poses.size()), 3);
            for (std::size_t i = 0; i < r.poses.size(); ++i) {
              p.row(static_cast<Eigen::Index>(i)) << r.poses[i].x, r.poses[i].y, r.poses[i].yaw_rad;
            }
            return move_to_numpy(std::move(p));
          },
          "(M, 3) x [m], y [m], yaw [rad] every resample_step_m")
      .def_property_readonly(
          "route",
          [](const PlanResult& r) {
            RowMatrixX2d p(static_cast<Eigen::Index>(r.route.size()), 2);
            for (std::size_t i = 0; i < r.route.size(); ++i) {
              p.row(static_cast<Eigen::Index>(i)) = r.route[i];
            }
            return move_to_numpy(std::move(p));
          },
          "(N, 2) joined waypoints before smoothing [m]")
      .def_readonly("length_m", &PlanResult::length_m)
      .def_readonly("times", &PlanResult::times)
      .def_readonly("fallback_legs", &PlanResult::fallback_legs)
      .def_readonly("unknown_legs", &PlanResult::unknown_legs)
      .def_readonly("repair_iterations", &PlanResult::repair_iterations)
      .def_readonly("local_fallbacks", &PlanResult::local_fallbacks)
      .def_readonly("cusps", &PlanResult::cusps)
      .def_readonly("warnings", &PlanResult::warnings);

  py::enum_<SegmentKind>(m, "SegmentKind", "What a pose of a coverage route is part of")
      .value("ROW", SegmentKind::kRow)
      .value("TURN", SegmentKind::kTurn)
      .value("TRANSIT", SegmentKind::kTransit);

  py::class_<CoverageMetrics>(m, "CoverageMetrics", "The figures of a coverage route")
      .def_readonly("row_length_m", &CoverageMetrics::row_length_m)
      .def_readonly("turn_length_m", &CoverageMetrics::turn_length_m)
      .def_readonly("transit_length_m", &CoverageMetrics::transit_length_m)
      .def_readonly("row_share", &CoverageMetrics::row_share)
      .def_readonly("turns", &CoverageMetrics::turns)
      .def_readonly("transits", &CoverageMetrics::transits)
      .def_readonly("min_turn_radius_m", &CoverageMetrics::min_turn_radius_m)
      .def_readonly("order_cost_m", &CoverageMetrics::order_cost_m,
                    "the order's estimated headland travel, what order='shortest' minimises [m]");

  py::class_<CoverageResult, PlanResult>(m, "CoverageResult",
                                         "A coverage route: a PlanResult with the corridor and "
                                         "segment kind of every pose")
      .def_property_readonly(
          "pose_corridor",
          [](const CoverageResult& r) {
            std::vector<int> v = r.pose_corridor;
            const auto n = static_cast<py::ssize_t>(v.size());
            return move_to_numpy(std::move(v), {n});
          },
          "(M,) int: the corridor each pose drives, -1 in turns and transits")
      .def_property_readonly(
          "pose_kind",
          [](const CoverageResult& r) {
            std::vector<std::uint8_t> v;
            v.reserve(r.pose_kind.size());
            for (const SegmentKind k : r.pose_kind) v.push_back(static_cast<std::uint8_t>(k));
            const auto n = static_cast<py::ssize_t>(v.size());
            return move_to_numpy(std::move(v), {n});
          },
          "(M,) uint8: each pose's SegmentKind (0 row, 1 turn, 2 transit)")
      .def_readonly("order", &CoverageResult::order, "the corridors in the order driven")
      .def_readonly("directions", &CoverageResult::directions,
                    "+1: along the corridor's node order, -1 against it")
      .def_readonly("metrics", &CoverageResult::metrics);

  m.def("corridor_blocks", &corridor_blocks, py::arg("graph"),
        "the corridors as blocks: runs side by side (each shares a row with the next), in order "
        "across the rows");
  m.def(
      "parse_coverage_order",
      [](const std::string& text) {
        int skip = 0;
        const CoverageOrder o = parse_coverage_order(text, &skip);
        return py::make_tuple(std::string(to_string(o)), skip);
      },
      py::arg("text"), "('snake'|'skip'|'shortest'|'given', skip) from 'snake', 'skip:N', ...");

  py::class_<Planner, std::shared_ptr<Planner>>(m, "Planner",
                                                "The row-centered planner over an OrchardMap")
      .def(py::init([](std::shared_ptr<OrchardMap> map, const py::object& config) {
             PlannerConfig c = config.is_none() ? PlannerConfig{} : config.cast<PlannerConfig>();
             py::gil_scoped_release release;
             return std::make_shared<Planner>(std::shared_ptr<const OrchardMap>(std::move(map)), c);
           }),
           py::arg("map"), py::arg("config") = py::none())
      .def(
          "plan",
          [](const Planner& p, const py::object& start, const py::object& goal,
             const py::object& via) {
            const Pose2D s = pose_from(start, "start");
            const Pose2D g = pose_from(goal, "goal");
            const std::vector<Eigen::Vector2d> v = points_from(via, "via");
            py::gil_scoped_release release;
            return p.plan(s, g, v);
          },
          py::arg("start"), py::arg("goal"), py::arg("via") = py::none())
      .def(
          "plan_through",
          [](const Planner& p, const py::object& start, const py::object& goal,
             const py::list& via) {
            const Pose2D s = pose_from(start, "start");
            const Pose2D g = pose_from(goal, "goal");
            std::vector<Pose2D> v;
            for (std::size_t i = 0; i < via.size(); ++i) {
              const std::string name = "via[" + std::to_string(i) + "]";
              const py::object item = via[i];
              v.push_back(pose_from(item, name.c_str()));
            }
            py::gil_scoped_release release;
            return p.plan_through(s, g, v);
          },
          py::arg("start"), py::arg("goal"), py::arg("via"),
          "through via poses (x, y, yaw): each yaw fixes the direction of travel there")
      .def(
          "cover",
          [](const Planner& p, const py::object& start, const py::object& corridors,
             const std::string& order, const py::object& goal, const py::object& blocks,
             const py::object& region, const py::object& min_turning_radius_m,
             bool allow_reverse, int exact_max_corridors) {
            const Pose2D s = pose_from(start, "start");
            CoverageRequest req;
            req.order = parse_coverage_order(order, &req.skip);
            if (!corridors.is_none()) req.corridors = corridors.cast<std::vector<int>>();
            if (!blocks.is_none()) req.blocks = blocks.cast<std::vector<int>>();
            req.region = points_from(region, "region");
            if (!goal.is_none()) req.goal = pose_from(goal, "goal");
            if (!min_turning_radius_m.is_none()) {
              req.min_turning_radius_m = min_turning_radius_m.cast<double>();
              if (!(req.min_turning_radius_m >= 0.0)) {
                throw std::invalid_argument("min_turning_radius_m must be >= 0");
              }
            }
            req.allow_reverse = allow_reverse;
            req.exact_max_corridors = exact_max_corridors;
            py::gil_scoped_release release;
            return p.cover(s, req);
          },
          py::arg("start"), py::arg("corridors") = py::none(), py::arg("order") = "snake",
          py::arg("goal") = py::none(), py::arg("blocks") = py::none(),
          py::arg("region") = py::none(), py::arg("min_turning_radius_m") = py::none(),
          py::arg("allow_reverse") = false, py::arg("exact_max_corridors") = 10,
          "a coverage route from start (x, y, yaw): every selected corridor (all by default; or "
          "by id, by block, or those whose midpoint lies in a (K, 2) region) driven once end to "
          "end in order 'snake', 'skip:N', 'shortest' or 'given' (the corridors' order), joined "
          "by headland turns of min_turning_radius_m (default: the config's; Dubins, or "
          "Reeds-Shepp with allow_reverse), then to the goal when given")
      .def_property_readonly("config", &Planner::config)
      .def_property_readonly("notes", &Planner::notes)
      .def("planning_cost", &Planner::planning_cost,
           "the cost map the planner plans on (a copy): the map's, with the robot's inscribed "
           "radius (253) and, with rows_are_walls, the tree-row lines (254) drawn in")
      .def_property_readonly("usable_edges", &Planner::usable_edges)
      .def_property_readonly("blocked_edges", &Planner::blocked_edges);

  m.def(
      "astar",
      [](const CostMap& cost, const py::object& start, const py::object& goal, bool allow_unknown,
         int lethal_from) {
        const ObstacleModel obstacles{checked_lethal(lethal_from), allow_unknown};
        return grid_search_cells(start, goal,
                                 [&](const Eigen::Vector2i& s, const Eigen::Vector2i& g) {
                                   return astar(cost, s, g, obstacles);
                                 });
      },
      py::arg("cost"), py::arg("start"), py::arg("goal"),
      py::arg("allow_unknown") = ObstacleModel{}.allow_unknown,
      py::arg("lethal_from") = static_cast<int>(ObstacleModel{}.lethal_from),
      "8-connected grid A* (NavFn cost model) between cells (col, row): (N, 2) int cells or None");
  m.def(
      "theta_star",
      [](const CostMap& cost, const py::object& start, const py::object& goal, double w_euc_cost,
         double w_traversal_cost, bool allow_unknown, int lethal_from) {
        const ThetaStarConfig c{w_euc_cost, w_traversal_cost};
        const ObstacleModel obstacles{checked_lethal(lethal_from), allow_unknown};
        return grid_search_cells(start, goal,
                                 [&](const Eigen::Vector2i& s, const Eigen::Vector2i& g) {
                                   return theta_star(cost, s, g, c, obstacles);
                                 });
      },
      py::arg("cost"), py::arg("start"), py::arg("goal"),
      py::arg("w_euc_cost") = ThetaStarConfig{}.w_euc_cost,
      py::arg("w_traversal_cost") = ThetaStarConfig{}.w_traversal_cost,
      py::arg("allow_unknown") = ObstacleModel{}.allow_unknown,
      py::arg("lethal_from") = static_cast<int>(ObstacleModel{}.lethal_from),
      "Theta* (Nav2 semantics) between cells (col, row): (N, 2) int any-angle vertices or None");
}

}  // namespace agronav::py_bindings
