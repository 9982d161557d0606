// SPDX-License-Identifier: Apache-2.0
// `agronav_plan plan` (a route on a map directory), `agronav_plan cover` (a coverage route) and
// `agronav_plan render` (a PNG of a map, drawn by agronav::render_map).
#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agronav/core/csv.hpp"
#include "agronav/eval/baselines.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/mapping/render.hpp"
#include "agronav/planning/planner.hpp"
#include "commands.hpp"

namespace agronav::cli {

/// Writes a path as CSV with the header x,y,yaw,s (s = arc length from the start [m]).
void write_path_csv(const std::vector<Pose2D>& poses, const std::string& path);

namespace {

[[noreturn]] void bad_argument(const std::string& name, const std::string& what) {
  std::cerr << "agronav_plan: error: " << name << ": " << what << "\n";
  throw ExitRequest{kExitBadInput};
}

std::vector<double> parse_numbers(const std::string& text, const std::string& name,
                                  std::size_t min_n, std::size_t max_n, const char* form) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double d = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(d)) throw std::invalid_argument(item);
      v.push_back(d);
    } catch (const std::exception&) {
      bad_argument(name, std::string("expected ") + form + ", got '" + text + "'");
    }
  }
  if (v.size() < min_n || v.size() > max_n) {
    bad_argument(name, std::string("expected ") + form + ", got '" + text + "'");
  }
  return v;
}

/// The name a map directory goes by: its last path component ("." and a trailing "/" aside).
std::string map_name(const std::string& dir) {
  std::filesystem::path p = std::filesystem::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

Pose2D parse_pose(const std::string& text, const std::string& name) {
  const auto v = parse_numbers(text, name, 2, 3, "X,Y,YAW");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

/// A path CSV's poses; a coverage route's `kind` column (row, turn, transit) into *kinds.
std::vector<Pose2D> read_path_csv(const std::string& path, std::vector<std::uint8_t>* kinds) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad_argument("--path", "cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<Pose2D> poses;
  try {
    const csv::Table table = csv::parse(text.str(), path);
    if (table.header.size() < 2 || table.column({"x"}) != 0 || table.column({"y"}) != 1) {
      bad_argument("--path", "'" + path + "' has no x,y,... header");
    }
    const int yaw = table.column({"yaw"});
    const int kind = table.column({"kind"});
    for (const csv::Row& row : table.rows) {
      poses.push_back({csv::number(row, 0, "x", path), csv::number(row, 1, "y", path),
                       yaw < 0 ? 0.0 : csv::number(row, yaw, "yaw", path)});
      if (kind < 0) continue;
      const std::size_t at = static_cast<std::size_t>(kind);
      const std::string k = at < row.fields.size() ? row.fields[at] : "";
      if (k != "row" && k != "turn" && k != "transit") {
        bad_argument("--path", "'" + path + "' line " + std::to_string(row.line) + ": kind '" +
                                   k + "' is not row, turn or transit");
      }
      kinds->push_back(k == "row" ? 0 : (k == "turn" ? 1 : 2));
    }
  } catch (const std::invalid_argument& e) {
    bad_argument("--path", e.what());
  }
  return poses;
}

// Rounded so that the JSON carries the figures a reader needs, not 17 digits of noise.
double rounded(double v, double scale) { return std::round(v * scale) / scale; }

void print_json(const PlanResult& r, PlanMethod method) {
  nlohmann::ordered_json poses = nlohmann::ordered_json::array();
  for (const Pose2D& p : r.poses) {
    poses.push_back({rounded(p.x, 1e4), rounded(p.y, 1e4), rounded(p.yaw_rad, 1e5)});
  }
  const auto ms = [](double v) { return rounded(v, 1e4); };
  const nlohmann::ordered_json j = {
      {"status", to_string(r.status)},
      {"message", r.message},
      {"planner", to_string(method)},
      {"length_m", rounded(r.length_m, 1e4)},
      {"times_ms",
       {{"snap", ms(r.times.snap_ms)},
        {"graph_search", ms(r.times.graph_search_ms)},
        {"entry_exit", ms(r.times.entry_exit_ms)},
        {"smoothing", ms(r.times.smoothing_ms)},
        {"grid_search", ms(r.times.grid_search_ms)},
        {"total", ms(r.times.total_ms)}}},
      {"cusps", r.cusps},
      {"warnings", r.warnings},
      {"fallback_legs", r.fallback_legs},
      {"poses", std::move(poses)}};
  std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
}

}  // namespace

void write_path_csv(const std::vector<Pose2D>& poses, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write path CSV '" + path + "'");
  out << csv::line({"x", "y", "yaw", "s"});
  const auto fixed = [](double v, int digits) {
    char buf[48];
    std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
    return std::string(buf);
  };
  double s = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) s += std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
    out << csv::line({fixed(poses[i].x, 4), fixed(poses[i].y, 4), fixed(poses[i].yaw_rad, 5),
                      fixed(s, 4)});
  }
  if (!out) throw std::runtime_error("failed writing path CSV '" + path + "'");
}

/// A coverage route as CSV: x,y,yaw,s,corridor,kind (corridor -1 outside one; kind row, turn or
/// transit).
void write_coverage_csv(const CoverageResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write route CSV '" + path + "'");
  out << csv::line({"x", "y", "yaw", "s", "corridor", "kind"});
  const auto fixed = [](double v, int digits) {
    char buf[48];
    std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
    return std::string(buf);
  };
  double s = 0.0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const Pose2D& p = r.poses[i];
    if (i > 0) s += std::hypot(p.x - r.poses[i - 1].x, p.y - r.poses[i - 1].y);
    out << csv::line({fixed(p.x, 4), fixed(p.y, 4), fixed(p.yaw_rad, 5), fixed(s, 4),
                      std::to_string(r.pose_corridor[i]), to_string(r.pose_kind[i])});
  }
  if (!out) throw std::runtime_error("failed writing route CSV '" + path + "'");
}

namespace {

struct PlanArgs {
  std::string map_dir, start, goal, out, planner = "agronav";
  std::vector<std::string> via;
  bool json = false;
  std::string planner_config, footprint;
  std::optional<double> robot_radius, min_turning_radius;
  bool allow_unknown = false;
};

/// --planner-config, then the single settings over it; a bad value exits 2 naming the option.
PlannerConfig planner_config(const PlanArgs& a) {
  PlannerConfig c;
  try {
    if (!a.planner_config.empty()) c = load_planner_config(a.planner_config);
  } catch (const std::invalid_argument& e) {
    bad_argument("--planner-config", e.what());
  }
  if (!a.footprint.empty()) {
    try {  // Nav2's footprint string is a YAML flow list
      c.footprint = parse_planner_config("footprint: " + a.footprint, "--footprint").footprint;
    } catch (const std::invalid_argument& e) {
      bad_argument("--footprint", e.what());
    }
    c.robot_radius_m = 0.0;  // the footprint's inscribed radius replaces a configured radius
  }
  if (a.robot_radius) c.robot_radius_m = *a.robot_radius;
  if (a.min_turning_radius) c.min_turning_radius_m = *a.min_turning_radius;
  if (a.allow_unknown) c.obstacles.allow_unknown = true;
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    bad_argument(a.robot_radius || a.min_turning_radius || !a.footprint.empty()
                     ? "--robot-radius/--footprint/--min-turning-radius"
                     : "--planner-config",
                 e.what());
  }
  return c;
}

/// The robot and planner settings `plan` and `cover` share, into *a (read by planner_config).
void add_robot_options(CLI::App* cmd, PlanArgs* a, const char* turning_radius_help) {
  cmd->add_option("--planner-config", a->planner_config,
                  "planner settings as YAML (see dump-config --planner)");
  cmd->add_option("--robot-radius", a->robot_radius,
                  "robot radius: cells this near an obstacle are inscribed [m]");
  cmd->add_option("--footprint", a->footprint,
                  "robot outline as Nav2's footprint, \"[[x, y], ...]\" in the robot frame; its "
                  "inscribed radius is the robot radius [m]");
  cmd->add_option("--min-turning-radius", a->min_turning_radius, turning_radius_help);
  cmd->add_flag("--allow-unknown", a->allow_unknown, "unknown (unseen) cells are passable");
}

std::vector<int> parse_ids(const std::string& text, const std::string& name) {
  std::vector<int> ids;
  for (const double v : parse_numbers(text, name, 1, 100000, "a list of ids as 1,3,5")) {
    if (v != std::floor(v) || v < 0 || v > 1e9) {
      bad_argument(name, "expected a list of ids as 1,3,5, got '" + text + "'");
    }
    ids.push_back(static_cast<int>(v));
  }
  return ids;
}

/// `cover`: the planner settings of `plan` (shared PlanArgs), and what to cover.
void add_cover_command(CLI::App& app) {
  struct CoverArgs {
    std::string map_dir, start, goal, out, corridors, blocks, order = "snake";
    bool allow_reverse = false, json = false;
    int exact_max = 10;
  };
  auto c = std::make_shared<CoverArgs>();
  auto a = std::make_shared<PlanArgs>();
  auto* cover = app.add_subcommand(
      "cover", "Plan a coverage route: every corridor (or a chosen set) driven once");
  cover->add_option("MAPDIR", c->map_dir, "map directory written by `agronav_plan map`")->required();
  cover->add_option("--start", c->start, "start pose X,Y,YAW [m, m, rad]")->required();
  cover->add_option("--goal", c->goal, "pose X,Y,YAW to end at after the last corridor");
  cover->add_option("--corridors", c->corridors, "corridor ids to drive, as 1,3,5 (default: all)");
  cover->add_option("--blocks", c->blocks, "or every corridor of these blocks, as 0,1");
  cover->add_option("--order", c->order,
                    "snake | skip:N | shortest | given (the --corridors order)");
  cover->add_flag("--allow-reverse", c->allow_reverse,
                  "turns may reverse (Reeds-Shepp: three-point turns in short headlands)");
  cover->add_option("--exact-max", c->exact_max,
                    "--order shortest is exact up to this many corridors (at most 16)");
  cover->add_option("-o,--output", c->out, "write the route as CSV (x,y,yaw,s,corridor,kind)");
  cover->add_flag("--json", c->json, "print the result as JSON (without the poses)");
  add_robot_options(cover, a.get(),
                    "the robot's turning radius; turns are Dubins curves of it (default: the "
                    "planner config's) [m]");
  cover->callback([a, c] {
    CoverageRequest req;
    try {
      req.order = parse_coverage_order(c->order, &req.skip);
    } catch (const std::invalid_argument& e) {
      bad_argument("--order", e.what());
    }
    const Pose2D start = parse_pose(c->start, "--start");
    if (!c->goal.empty()) req.goal = parse_pose(c->goal, "--goal");
    if (!c->corridors.empty()) req.corridors = parse_ids(c->corridors, "--corridors");
    if (!c->blocks.empty()) req.blocks = parse_ids(c->blocks, "--blocks");
    if (c->exact_max < 0) bad_argument("--exact-max", "must be >= 0");
    req.exact_max_corridors = c->exact_max;
    req.allow_reverse = c->allow_reverse;
    // The transits over the graph (from the start, to the goal) round their corners by the
    // same radius.
    const PlannerConfig config = planner_config(*a);
    req.min_turning_radius_m = config.min_turning_radius_m;
    auto map = std::make_shared<const OrchardMap>(load_map(c->map_dir));
    const Planner planner(map, config);
    CoverageResult r;
    try {
      r = planner.cover(start, req);
    } catch (const std::invalid_argument& e) {
      bad_argument(!req.corridors.empty() ? "--corridors" : (!req.blocks.empty() ? "--blocks" : "cover"),
                   e.what());
    }
    const CoverageMetrics& m = r.metrics;
    if (c->json) {
      const nlohmann::ordered_json j = {
          {"status", to_string(r.status)},
          {"message", r.message},
          {"order", r.order},
          {"directions", r.directions},
          {"length_m", rounded(r.length_m, 1e3)},
          {"row_length_m", rounded(m.row_length_m, 1e3)},
          {"turn_length_m", rounded(m.turn_length_m, 1e3)},
          {"transit_length_m", rounded(m.transit_length_m, 1e3)},
          {"row_share", rounded(m.row_share, 1e4)},
          {"turns", m.turns},
          {"transits", m.transits},
          {"min_turn_radius_m", std::isfinite(m.min_turn_radius_m) ? rounded(m.min_turn_radius_m, 1e3) : -1.0},
          {"cusps", r.cusps},
          {"time_ms", rounded(r.times.total_ms, 1e3)},
          {"warnings", r.warnings}};
      std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    } else if (r.ok()) {
      std::string order;
      for (std::size_t k = 0; k < r.order.size(); ++k) {
        order += (k ? " " : "") + std::to_string(r.order[k]) + (r.directions[k] > 0 ? "+" : "-");
      }
      std::printf("status:   OK (cover, %s)\n", c->order.c_str());
      std::printf("route:    %zu poses, %.2f m, %.1f %% in rows, %d turns, %d transits\n",
                  r.poses.size(), r.length_m, 100.0 * m.row_share, m.turns, m.transits);
      std::printf("order:    %s\n", order.c_str());
      std::printf("tightest: %.2f m radius\n", m.min_turn_radius_m);
      std::printf("time:     %.3f ms\n", r.times.total_ms);
      for (const auto& w : r.warnings) std::printf("warning:  %s\n", w.c_str());
    }
    if (!r.ok()) {
      if (!c->json) std::printf("%s: %s\n", to_string(r.status), r.message.c_str());
      throw ExitRequest{kExitNoPath};
    }
    if (!c->out.empty()) write_coverage_csv(r, c->out);
  });
}

}  // namespace

void add_plan_commands(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  auto* plan = app.add_subcommand("plan", "Plan a row-centered route on a map directory");
  plan->add_option("MAPDIR", a->map_dir, "map directory written by `agronav_plan map`")->required();
  plan->add_option("--start", a->start, "start pose X,Y,YAW [m, m, rad]")->required();
  plan->add_option("--goal", a->goal, "goal pose X,Y,YAW [m, m, rad]")->required();
  plan->add_option("--via", a->via, "via point X,Y [m], repeatable, visited in order");
  plan->add_option("-o,--output", a->out, "write the path as CSV (x,y,yaw,s)");
  plan->add_flag("--json", a->json, "print the result as JSON");
  plan->add_option("--planner", a->planner, "agronav | astar | thetastar | ransac");
  add_robot_options(plan, a.get(), "tightest turn the robot drives, 0 turns in place [m]");
  plan->callback([a] {
    const Pose2D start = parse_pose(a->start, "--start");
    const Pose2D goal = parse_pose(a->goal, "--goal");
    std::vector<Eigen::Vector2d> via;
    for (const auto& v : a->via) {
      const auto xy = parse_numbers(v, "--via", 2, 2, "X,Y");
      via.emplace_back(xy[0], xy[1]);
    }
    PlanMethod method;
    try {
      method = plan_method_from_string(a->planner);
    } catch (const std::invalid_argument& e) {
      bad_argument("--planner", e.what());
    }
    const PlannerConfig config = planner_config(*a);
    auto map = std::make_shared<const OrchardMap>(load_map(a->map_dir));
    const Planner planner(map, config);
    const PlanResult r = plan_with(planner, method, start, goal, via);
    if (a->json) {
      print_json(r, method);
    } else if (r.ok()) {
      std::printf("status:   OK (%s)\n", to_string(method));
      std::printf("path:     %zu poses, %.2f m\n", r.poses.size(), r.length_m);
      std::printf(
          "time:     %.3f ms (snap %.3f, graph %.3f, entry/exit %.3f, smoothing %.3f, "
          "grid %.3f)\n",
          r.times.total_ms, r.times.snap_ms, r.times.graph_search_ms, r.times.entry_exit_ms,
          r.times.smoothing_ms, r.times.grid_search_ms);
      std::printf("message:  %s\n", r.message.c_str());
      if (r.cusps > 0) std::printf("cusps:    %d\n", r.cusps);
    }
    if (!r.ok()) {
      if (!a->json) std::printf("%s: %s\n", to_string(r.status), r.message.c_str());
      throw ExitRequest{kExitNoPath};
    }
    if (!a->out.empty()) write_path_csv(r.poses, a->out);
  });

  add_cover_command(app);

  struct RenderArgs {
    std::string map_dir, path, start, goal, out, title;
    std::vector<std::string> via;
    bool plain = false;
    int size_px = RenderOverlay{}.max_side_px;
  };
  auto ra = std::make_shared<RenderArgs>();
  auto* render = app.add_subcommand("render", "Draw a map directory (and a path) as a PNG");
  render->add_option("MAPDIR", ra->map_dir, "map directory")->required();
  render->add_option("--path", ra->path,
                     "path CSV (x,y,yaw,s) to draw; a `cover` route's kind column colours its "
                     "rows, turns and transits");
  render->add_option("--start", ra->start, "start pose X,Y,YAW to mark");
  render->add_option("--goal", ra->goal, "goal pose X,Y,YAW to mark");
  render->add_option("--via", ra->via, "via point X,Y to mark (repeat in order)");
  render->add_option("--title", ra->title, "the title's name (default: the map directory's)");
  render->add_option("--size", ra->size_px, "the map's longer side [px]")
      ->check(CLI::Range(16, 20000));
  render->add_flag("--plain", ra->plain, "the map alone: no title, grid, legend or scale bar");
  render->add_option("-o,--output", ra->out, "output PNG (must end in .png)")->required();
  render->callback([ra] {
    RenderOverlay overlay;
    if (!ra->path.empty()) overlay.path = read_path_csv(ra->path, &overlay.path_kind);
    if (!ra->start.empty()) overlay.start = parse_pose(ra->start, "--start");
    if (!ra->goal.empty()) overlay.goal = parse_pose(ra->goal, "--goal");
    for (const auto& v : ra->via) {
      const auto xy = parse_numbers(v, "--via", 2, 2, "X,Y");
      overlay.via.emplace_back(xy[0], xy[1]);
    }
    overlay.max_side_px = ra->size_px;
    if (ra->plain) {
      overlay.legend = overlay.scale_bar = overlay.grid = false;
    } else {
      overlay.title = !ra->title.empty() ? ra->title : map_name(ra->map_dir);
    }
    const OrchardMap map = load_map(ra->map_dir);
    RgbImage image;
    try {
      image = render_map(map, overlay);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      const std::string path = "render: the path";  // "... lies off the map, up to ..."
      if (!ra->path.empty() && what.rfind(path + " lies off", 0) == 0) {
        bad_argument("--path", "'" + ra->path + "'" + what.substr(path.size()));
      }
      throw;
    }
    write_png(image, ra->out);
    std::printf("wrote %s\n", ra->out.c_str());
  });
}

}  // namespace agronav::cli
