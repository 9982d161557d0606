// SPDX-License-Identifier: Apache-2.0
// `agronav_plan plan` (a route on a map directory) and `agronav_plan render` (a PNG of a map).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/orchard_map.hpp"
#include "agronav/planner.hpp"
#include "commands.hpp"

namespace agronav::cli {

/// Draws cost map, trunks, rows, graph, path, start and goal into a PNG (shared with `demo`).
void render_png(const OrchardMap& map, const std::vector<Pose2D>* path, const Pose2D* start,
                const Pose2D* goal, const std::string& out_png);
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

Pose2D parse_pose(const std::string& text, const std::string& name) {
  const auto v = parse_numbers(text, name, 2, 3, "X,Y,YAW");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

std::vector<Pose2D> read_path_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) bad_argument("--path", "cannot read '" + path + "'");
  std::string line;
  std::getline(in, line);
  if (line.rfind("x,y", 0) != 0) bad_argument("--path", "'" + path + "' has no x,y,... header");
  std::vector<Pose2D> poses;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto v = parse_numbers(line, "--path line " + std::to_string(n), 2, 4, "x,y,yaw,s");
    poses.push_back({v[0], v[1], v.size() > 2 ? v[2] : 0.0});
  }
  return poses;
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      o += buf;
    } else {
      o += c;
    }
  }
  return o;
}

void print_json(const PlanResult& r, PlanMethod method) {
  std::printf("{\"status\": \"%s\", \"message\": \"%s\", \"planner\": \"%s\", \"length_m\": %.4f,\n",
              to_string(r.status), json_escape(r.message).c_str(), to_string(method), r.length_m);
  std::printf(" \"times_ms\": {\"snap\": %.4f, \"graph_search\": %.4f, \"entry_exit\": %.4f, "
              "\"smoothing\": %.4f, \"grid_search\": %.4f, \"total\": %.4f},\n",
              r.times.snap_ms, r.times.graph_search_ms, r.times.entry_exit_ms, r.times.smoothing_ms,
              r.times.grid_search_ms, r.times.total_ms);
  std::printf(" \"fallback_legs\": [");
  for (std::size_t i = 0; i < r.fallback_legs.size(); ++i) {
    std::printf("%s%d", i ? ", " : "", r.fallback_legs[i]);
  }
  std::printf("],\n \"poses\": [");
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    std::printf("%s[%.4f, %.4f, %.5f]", i ? ", " : "", r.poses[i].x, r.poses[i].y,
                r.poses[i].yaw_rad);
  }
  std::printf("]}\n");
}

cv::Scalar bgr(int r, int g, int b) { return cv::Scalar(b, g, r); }

}  // namespace

void write_path_csv(const std::vector<Pose2D>& poses, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write path CSV '" + path + "'");
  out << "x,y,yaw,s\n";
  double s = 0.0;
  char buf[128];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) s += std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
    std::snprintf(buf, sizeof(buf), "%.4f,%.4f,%.5f,%.4f\n", poses[i].x, poses[i].y,
                  poses[i].yaw_rad, s);
    out << buf;
  }
  if (!out) throw std::runtime_error("failed writing path CSV '" + path + "'");
}

void render_png(const OrchardMap& map, const std::vector<Pose2D>* path, const Pose2D* start,
                const Pose2D* goal, const std::string& out_png) {
  const GridGeometry& g = map.cost.geometry;
  if (g.width <= 0 || g.height <= 0) throw std::invalid_argument("render: the map has no cost map");
  // Scale so that the longer side is about 2400 px (never below one pixel per cell).
  const double scale = std::max(1.0, 2400.0 / std::max(g.width, g.height));
  const int w = static_cast<int>(std::lround(g.width * scale));
  const int h = static_cast<int>(std::lround(g.height * scale));
  cv::Mat cells(g.height, g.width, CV_8UC3);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const std::uint8_t v = map.cost.at(c, r);
      cv::Vec3b px;
      if (v == cost::kUnknown) {
        px = cv::Vec3b(200, 190, 180);
      } else if (v >= cost::kInscribed) {
        px = cv::Vec3b(30, 30, 30);
      } else {
        const int k = 255 - v * 200 / 252;  // white (free) to dark orange-gray (high cost)
        px = cv::Vec3b(static_cast<uchar>(k * 0.75), static_cast<uchar>(k * 0.9),
                       static_cast<uchar>(k));
      }
      cells.at<cv::Vec3b>(g.height - 1 - r, c) = px;  // image row 0 = top = highest y
    }
  }
  cv::Mat img;
  cv::resize(cells, img, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
  auto px = [&](const Eigen::Vector2d& p) {
    const double u = (p.x() - g.origin_x_m) / g.resolution_m * scale;
    const double v = h - (p.y() - g.origin_y_m) / g.resolution_m * scale;
    return cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  };
  const int thick = std::max(1, static_cast<int>(scale / 2));
  const auto& graph = map.graph;
  for (const auto& e : graph.edges) {
    cv::line(img, px(graph.nodes[e.a]), px(graph.nodes[e.b]),
             e.lateral ? bgr(240, 150, 40) : bgr(60, 120, 230), thick, cv::LINE_AA);
  }
  for (const auto& row : map.rows) {
    for (std::size_t i = 1; i < row.line.size(); ++i) {
      cv::line(img, px(row.line[i - 1]), px(row.line[i]), bgr(40, 160, 60), thick, cv::LINE_AA);
    }
  }
  for (const auto& t : map.trunks) {
    const int rad = std::max(2, static_cast<int>(t.radius_m / g.resolution_m * scale));
    cv::circle(img, px(t.center_m), rad, bgr(150, 60, 20), cv::FILLED, cv::LINE_AA);
  }
  if (path && path->size() > 1) {
    std::vector<cv::Point> pts;
    pts.reserve(path->size());
    for (const auto& p : *path) pts.push_back(px({p.x, p.y}));
    cv::polylines(img, pts, false, bgr(220, 20, 160), 2 * thick + 1, cv::LINE_AA);
  }
  auto marker = [&](const Pose2D& p, const cv::Scalar& color) {
    const cv::Point c = px({p.x, p.y});
    const int rad = 6 * thick + 4;
    cv::circle(img, c, rad, color, cv::FILLED, cv::LINE_AA);
    const cv::Point tip(c.x + static_cast<int>(2 * rad * std::cos(p.yaw_rad)),
                        c.y - static_cast<int>(2 * rad * std::sin(p.yaw_rad)));
    cv::line(img, c, tip, color, thick + 1, cv::LINE_AA);
  };
  if (start) marker(*start, bgr(20, 170, 40));
  if (goal) marker(*goal, bgr(210, 30, 30));
  if (!cv::imwrite(out_png, img)) throw std::runtime_error("cannot write PNG '" + out_png + "'");
}

void add_plan_commands(CLI::App& app) {
  struct PlanArgs {
    std::string map_dir, start, goal, out, planner = "agronav";
    std::vector<std::string> via;
    bool json = false;
  };
  auto a = std::make_shared<PlanArgs>();
  auto* plan = app.add_subcommand("plan", "Plan a row-centered route on a map directory");
  plan->add_option("MAPDIR", a->map_dir, "map directory written by `agronav_plan map`")->required();
  plan->add_option("--start", a->start, "start pose X,Y,YAW [m, m, rad]")->required();
  plan->add_option("--goal", a->goal, "goal pose X,Y,YAW [m, m, rad]")->required();
  plan->add_option("--via", a->via, "via point X,Y [m], repeatable, visited in order");
  plan->add_option("-o,--output", a->out, "write the path as CSV (x,y,yaw,s)");
  plan->add_flag("--json", a->json, "print the result as JSON");
  plan->add_option("--planner", a->planner, "agronav | astar | thetastar | ransac");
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
    auto map = std::make_shared<const OrchardMap>(load_map(a->map_dir));
    const Planner planner(map);
    const PlanResult r = planner.plan(start, goal, via, method);
    if (a->json) {
      print_json(r, method);
    } else if (r.ok()) {
      std::printf("status:   OK (%s)\n", to_string(method));
      std::printf("path:     %zu poses, %.2f m\n", r.poses.size(), r.length_m);
      std::printf("time:     %.3f ms (snap %.3f, graph %.3f, entry/exit %.3f, smoothing %.3f, "
                  "grid %.3f)\n",
                  r.times.total_ms, r.times.snap_ms, r.times.graph_search_ms,
                  r.times.entry_exit_ms, r.times.smoothing_ms, r.times.grid_search_ms);
      std::printf("message:  %s\n", r.message.c_str());
    }
    if (!r.ok()) {
      if (!a->json) std::printf("%s: %s\n", to_string(r.status), r.message.c_str());
      throw ExitRequest{kExitNoPath};
    }
    if (!a->out.empty()) write_path_csv(r.poses, a->out);
  });

  struct RenderArgs {
    std::string map_dir, path, start, goal, out;
  };
  auto ra = std::make_shared<RenderArgs>();
  auto* render = app.add_subcommand("render", "Draw a map directory (and a path) as a PNG");
  render->add_option("MAPDIR", ra->map_dir, "map directory")->required();
  render->add_option("--path", ra->path, "path CSV (x,y,yaw,s) to draw");
  render->add_option("--start", ra->start, "start pose X,Y,YAW to mark");
  render->add_option("--goal", ra->goal, "goal pose X,Y,YAW to mark");
  render->add_option("-o,--output", ra->out, "output PNG")->required();
  render->callback([ra] {
    std::vector<Pose2D> path;
    if (!ra->path.empty()) path = read_path_csv(ra->path);
    Pose2D start, goal;
    if (!ra->start.empty()) start = parse_pose(ra->start, "--start");
    if (!ra->goal.empty()) goal = parse_pose(ra->goal, "--goal");
    const OrchardMap map = load_map(ra->map_dir);
    render_png(map, ra->path.empty() ? nullptr : &path, ra->start.empty() ? nullptr : &start,
               ra->goal.empty() ? nullptr : &goal, ra->out);
    std::printf("wrote %s\n", ra->out.c_str());
  });
}

}  // namespace agronav::cli
