// SPDX-License-Identifier: Apache-2.0
// agronav_plan map: build the map directory from a cloud, tree positions, tree lines or a Nav2
// map; agronav_plan dump-config: every map parameter as YAML.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "agronav/mapping/inputs.hpp"
#include "agronav/core/io.hpp"
#include "agronav/core/util.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/planning/planner.hpp"
#include "commands.hpp"

namespace agronav::cli {

using detail::Clock;
using detail::ms_since;
namespace {

namespace fs = std::filesystem;

struct MapArgs {
  std::string input;
  std::string output;
  std::string config;
  std::string kind;
  std::string geo_origin;
  std::string line_property;
  std::string nav2_map;
  bool json = false;
  bool quiet = false;
};

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The input kind from the option, or guessed from the file.
std::string input_kind(const MapArgs& a) {
  if (!a.kind.empty()) return a.kind;
  std::error_code ec;
  if (fs::is_directory(a.input, ec)) return "nav2";
  const std::string e = lower_ext(a.input);
  if (e == ".pcd" || e == ".ply") return "cloud";
  if (e == ".csv") return "trees";
  if (e == ".geojson" || e == ".json") return "lines";
  if (e == ".yaml" || e == ".yml") return "nav2";
  if (e == ".tmap" || e == ".tmap2") return "tmap";
  throw std::invalid_argument("INPUT '" + a.input + "': cannot tell its kind from the extension '" +
                              e + "'; give --input-kind cloud|trees|lines|nav2|tmap");
}

std::optional<GeoOrigin> parse_origin(const std::string& s) {
  if (s.empty()) return std::nullopt;
  GeoOrigin o;
  char extra = 0;
  if (std::sscanf(s.c_str(), "%lf,%lf%c", &o.lon_deg, &o.lat_deg, &extra) != 2) {
    throw std::invalid_argument("--geo-origin '" + s + "' must be LON,LAT in degrees");
  }
  validate_geo_origin(o, "--geo-origin '" + s + "'");
  return o;
}

// The quality section: trunk filters, free-space estimate, crop, unknown area, warnings.
void print_quality(const BuildReport& r, const std::string& kind) {
  if (kind == "cloud") {
    std::printf("filters:   ");
    for (std::size_t i = 0; i < r.trunk_rejections.size(); ++i) {
      std::printf("%s %s rejected %zu", i ? "," : "", r.trunk_rejections[i].first.c_str(),
                  r.trunk_rejections[i].second);
    }
    std::printf(" (of %zu clusters)\n", r.trunk_clusters);
    std::printf("ground:     points %.2f m apart; seen grown by %.2f m, %zu enclosed gaps free\n",
                r.ground_spacing_m, r.seen_radius_m, r.holes_filled);
    if (r.cloud_extent_m.size() == 4 && r.grid_extent_m.size() == 4) {
      std::printf("bounds:     cloud %.1f x %.1f m, grid %.1f x %.1f m; %zu points cropped\n",
                  r.cloud_extent_m[2] - r.cloud_extent_m[0],
                  r.cloud_extent_m[3] - r.cloud_extent_m[1], r.grid_extent_m[2] - r.grid_extent_m[0],
                  r.grid_extent_m[3] - r.grid_extent_m[1], r.cropped_points);
    }
  }
  std::printf("orchard:    %.2f %% unknown inside (the hull of the rows' trunks and the graph)\n",
              100.0 * r.unknown_inside);
  if (r.warnings.empty()) {
    std::printf("warnings:   none\n");
  } else {
    std::printf("warnings:   %zu\n", r.warnings.size());
    for (const auto& w : r.warnings) std::printf("  - %s\n", w.c_str());
  }
}

void print_summary(const OrchardMap& m, const MapArgs& a, const std::string& kind, double wall_s) {
  const BuildReport& r = m.report;
  const GridGeometry& g = m.occupancy.geometry;
  const OccupancyStats st = occupancy_stats(m.occupancy);
  std::printf("map:        %s\n", a.output.c_str());
  if (kind == "cloud") {
    std::printf("input:      cloud '%s': %zu points, %zu dropped (NaN/inf)\n", a.input.c_str(),
                r.input_points, r.dropped_points);
  } else if (kind == "trees") {
    std::printf("input:      tree positions '%s': %zu trees\n", a.input.c_str(), r.input_points);
  } else if (kind == "lines") {
    std::printf("input:      tree lines '%s': %zu lines\n", a.input.c_str(), r.input_points);
  } else if (kind == "tmap") {
    std::printf("input:      topological map '%s': %zu nodes\n", a.input.c_str(), r.input_points);
  } else {
    std::printf("input:      Nav2 map '%s': %zu cells\n", a.input.c_str(), r.input_points);
  }
  if (kind == "cloud") {
    std::printf("trunks:     %zu (of %zu clusters in the trunk band, %zu rejected)\n", r.trunks,
                r.trunk_clusters, r.trunk_rejected);
  } else {
    std::printf("trunks:     %zu\n", r.trunks);
  }
  std::printf("rows:       %zu\n", r.rows);
  if (m.geo_origin) {
    std::printf("geo:        map frame (0, 0) at longitude %.8f, latitude %.8f (WGS84)\n",
                m.geo_origin->lon_deg, m.geo_origin->lat_deg);
  }
  std::printf("corridors:  %zu, %zu side lane%s around the blocks\n", r.corridors, r.side_lanes,
              r.side_lanes == 1 ? "" : "s");
  std::printf("graph:      %zu nodes, %zu edges, %zu component%s", r.nodes, r.edges, r.components,
              r.components == 1 ? "" : "s");
  if (r.components > 1) {
    std::printf(" (NOT connected; nodes per component:");
    for (std::size_t i = 0; i < r.component_sizes.size(); ++i) {
      std::printf("%s %zu", i ? "," : "", r.component_sizes[i]);
    }
    std::printf(")");
  }
  if (r.connectors > 0) {
    std::printf("; %zu connector%s joining its parts, %.1f m (%.1f m over unseen ground)",
                r.connectors, r.connectors == 1 ? "" : "s", r.connector_length_m,
                r.connector_unknown_m);
  }
  std::printf("\n");
  std::printf(
      "grid:       %d x %d cells at %g m: %.1f %% occupied, %.1f %% free, %.1f %% unknown\n",
      g.width, g.height, g.resolution_m, 100.0 * st.occupied, 100.0 * st.free, 100.0 * st.unknown);
  print_quality(r, kind);
  std::printf("stages:    ");
  for (std::size_t i = 0; i < r.stage_ms.size(); ++i) {
    std::printf("%s %s %.1f ms", i ? "," : "", r.stage_ms[i].first.c_str(), r.stage_ms[i].second);
  }
  std::printf("\n");
  std::printf("total:      %.1f ms\n", wall_s * 1e3);
}

void run_map(const MapArgs& a) {
  const auto t0 = Clock::now();
  std::error_code ec;
  if (!fs::exists(a.input, ec)) {
    throw std::invalid_argument("INPUT '" + a.input + "': no such file or directory");
  }
  const std::string kind = input_kind(a);
  const MapConfig config = a.config.empty() ? MapConfig{} : load_map_config(a.config);
  const auto origin = parse_origin(a.geo_origin);
  if (!a.nav2_map.empty() && kind != "tmap") {
    throw std::invalid_argument("--nav2-map is for --input-kind tmap only (INPUT is " + kind + ")");
  }

  // A line on stderr per stage: read, the build's stages, save (and a file of it that is slow).
  // The read line waits for the build's first stage, which tells how many stages there are.
  const auto t_read = Clock::now();
  double read_s = 0.0;
  std::string read_line;
  int total = 0;
  auto line = [&](int index, const std::string& stage, const std::string& message, double s) {
    if (a.quiet) return;
    std::fprintf(stderr, "agronav_plan map: [%d/%d] %s: %s (%.2f s)\n", index, total,
                 stage.c_str(), message.c_str(), s);
  };
  auto progress = [&](const ProgressStep& step) {
    if (total == 0) {
      total = step.total + 2;
      if (!read_line.empty()) line(1, "read", read_line, read_s);
    }
    line(step.index + 1, step.stage, step.message, step.seconds);
  };
  auto read_done = [&](const std::string& message) {
    read_s = ms_since(t_read) / 1e3;
    read_line = message;
  };

  OrchardMap m;
  if (kind == "cloud") {
    std::size_t dropped = 0;
    const PointCloud cloud = read_cloud(a.input, &dropped);
    read_done(a.input + ": " + std::to_string(cloud.rows() + static_cast<Eigen::Index>(dropped)) +
              " points");
    m = build_map(cloud, config, progress);
    m.report.input_points += dropped;
    m.report.dropped_points += dropped;
  } else if (kind == "trees") {
    const auto trees = read_tree_csv(a.input);
    read_done(a.input + ": " + std::to_string(trees.size()) + " trees");
    m = build_map_from_trees(trees, config, progress);
  } else if (kind == "lines") {
    TreeLinesOptions line_options;
    line_options.origin = origin;
    line_options.required_property = a.line_property;
    line_options.label_property = a.line_property;  // the row ids of a farm GIS export
    std::optional<GeoOrigin> used;
    const auto rows = read_tree_lines_geojson(a.input, line_options, nullptr, &used);
    read_done(a.input + ": " + std::to_string(rows.size()) + " tree lines");
    m = build_map_from_rows(rows, config, progress);
    if (used) m.geo_origin = used;
  } else if (kind == "nav2") {
    const OccupancyGrid grid = read_nav2_map(a.input);
    read_done(a.input + ": " + std::to_string(grid.geometry.width) + " x " +
              std::to_string(grid.geometry.height) + " cells");
    m = build_map_from_occupancy(grid, config, progress);
  } else if (kind == "tmap") {
    const TopologicalMap tmap = read_tmap(a.input);
    std::optional<OccupancyGrid> grid;
    if (!a.nav2_map.empty()) grid = read_nav2_map(a.nav2_map);
    read_done(a.input + ": " + std::to_string(tmap.nodes.size()) + " nodes");
    m = build_map_from_tmap(tmap, config, grid ? &*grid : nullptr);
  } else {
    throw std::invalid_argument("--input-kind '" + kind +
                                "' is not cloud, trees, lines, nav2 or tmap");
  }
  if (origin && !m.geo_origin) m.geo_origin = origin;  // the map frame's (0, 0) on the Earth
  m.report.stage_ms.insert(m.report.stage_ms.begin(), {"read", read_s * 1e3});
  const auto t_save = Clock::now();
  save_map(m, a.output, [&](const ProgressStep& f) {  // a slow file gets a line of its own
    if (f.seconds >= 0.5) line(total, "save", f.stage + ", " + f.message, f.seconds);
  });
  const double save_ms = ms_since(t_save);
  m.report.stage_ms.emplace_back("save", save_ms);
  std::uintmax_t bytes = 0;
  for (const auto& f : fs::directory_iterator(a.output, ec)) bytes += f.file_size(ec);
  char size[32];
  std::snprintf(size, sizeof size, ", %.2f MB", static_cast<double>(bytes) / 1e6);
  line(total, "save", a.output + size, save_ms / 1e3);
  const double wall_s = ms_since(t0) / 1e3;
  if (a.json) {
    const nlohmann::ordered_json j = {
        {"map", a.output},
        {"input", a.input},
        {"geo_origin", m.geo_origin ? nlohmann::ordered_json::array(
                                          {m.geo_origin->lon_deg, m.geo_origin->lat_deg})
                                    : nlohmann::ordered_json()},
        {"wall_ms", std::round(wall_s * 1e6) / 1e3},
        {"report", nlohmann::ordered_json::parse(report_to_json(m.report))}};
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  } else {
    print_summary(m, a, kind, wall_s);
  }
}

struct TmapArgs {
  std::string map_dir;
  std::string output;
  std::string name;
  std::string action = "move_base";
  bool planning = false;
};

void run_export_tmap(const TmapArgs& a) {
  const OrchardMap m = load_map(a.map_dir);
  std::string name = a.name;
  if (name.empty()) {
    fs::path d = fs::path(a.map_dir).lexically_normal();
    if (d.filename().empty()) d = d.parent_path();
    name = d.filename().string();
  }
  const TopoGraph graph =
      a.planning ? m.graph : route_server_graph(m.graph, m.config.graph.route_spacing_m);
  const TopologicalMap tmap = graph_to_tmap(graph, name, a.action);
  write_tmap(a.output, tmap);
  std::printf("tmap:       %s: %zu nodes, %zu directed edges (%s graph of '%s')\n",
              a.output.c_str(), tmap.nodes.size(), tmap.edges.size(),
              a.planning ? "planning" : "Route Server", a.map_dir.c_str());
}

}  // namespace

void add_map_commands(CLI::App& app) {
  auto args = std::make_shared<MapArgs>();
  auto* cmd = app.add_subcommand(
      "map", "Build a map directory from a cloud, tree positions, tree lines or a Nav2 map");
  cmd->add_option("INPUT", args->input,
                  "cloud (.pcd, .ply), tree positions (.csv: x,y[,radius]), tree lines "
                  "(.geojson LineStrings), a Nav2 map (.yaml or its directory) or a STRANDS "
                  "topological map (.tmap)")
      ->required();
  cmd->add_option("-o,--output", args->output, "map directory to write (replaced if it is one)")
      ->required();
  cmd->add_option("--config", args->config, "map parameters as YAML (see dump-config)");
  cmd->add_option("--input-kind", args->kind, "what INPUT is (default: from its extension)")
      ->check(CLI::IsMember({"cloud", "trees", "lines", "nav2", "tmap"}));
  cmd->add_option("--nav2-map", args->nav2_map,
                  "tmap input: the Nav2 map YAML the topological map was drawn on (default: a "
                  "free grid over its nodes)");
  cmd->add_option("--geo-origin", args->geo_origin,
                  "LON,LAT (WGS84 degrees, longitude first) of the map frame's (0, 0): the "
                  "origin for WGS84 tree lines (default: their mean), and for any input the "
                  "geo-reference of the map (saved in agronav.yaml; adds *_wgs84.geojson)");
  cmd->add_option("--line-property", args->line_property,
                  "tree lines: only features whose properties hold this key are rows, and its "
                  "value is the row's source_id in rows.geojson (e.g. vine_row_id in a farm GIS "
                  "export; default: the feature's id)");
  cmd->add_flag("--json", args->json, "print the build report as one JSON object");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines on stderr");
  cmd->callback([args] { run_map(*args); });

  auto tmap = std::make_shared<TmapArgs>();
  auto* exp = app.add_subcommand(
      "export-tmap", "Write a map directory's Route Server graph as a STRANDS .tmap");
  exp->add_option("MAPDIR", tmap->map_dir, "map directory (agronav_plan map)")->required();
  exp->add_option("-o,--output", tmap->output, "the .tmap file to write")->required();
  exp->add_option("--name", tmap->name,
                  "the topological map's name (pointset, map, map_2d; default: MAPDIR's name)");
  exp->add_option("--action", tmap->action, "every edge's action")->capture_default_str();
  exp->add_flag("--planning-graph", tmap->planning,
                "export the dense planning graph instead of graph.geojson's");
  exp->callback([tmap] { run_export_tmap(*tmap); });

  auto config = std::make_shared<std::string>();
  auto* dump = app.add_subcommand("dump-config",
                                  "Print every map parameter as YAML (the defaults, "
                                  "or the values of --config)");
  auto planner = std::make_shared<bool>(false);
  dump->add_option("--config", *config, "a config YAML to read and print in full");
  dump->add_flag("--planner", *planner,
                 "the planner's settings (PlannerConfig) instead of the map's");
  dump->callback([config, planner] {
    if (*planner) {
      const PlannerConfig c = config->empty() ? PlannerConfig{} : load_planner_config(*config);
      std::cout << dump_planner_config(c);
      return;
    }
    const MapConfig c = config->empty() ? MapConfig{} : load_map_config(*config);
    std::cout << dump_map_config(c);
  });
}

}  // namespace agronav::cli
