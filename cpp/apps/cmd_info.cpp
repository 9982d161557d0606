// SPDX-License-Identifier: Apache-2.0
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "agronav/io.hpp"
#include "agronav/orchard_map.hpp"
#include "commands.hpp"

namespace agronav::cli {
namespace {

namespace fs = std::filesystem;

bool is_map_path(const fs::path& p) {
  std::error_code ec;
  if (fs::is_directory(p, ec)) return true;
  const std::string ext = p.extension().string();
  return ext == ".yaml" || ext == ".yml";
}

void print_cloud_info(const std::string& path) {
  const CloudInfo info = inspect_cloud(path);
  std::printf("cloud:      %s\n", path.c_str());
  std::printf("format:     %s\n", info.format.c_str());
  std::printf("points:     %zu (%zu finite)\n", info.points, info.finite_points);
  std::printf("fields:    ");
  for (const auto& f : info.fields) std::printf(" %s", f.c_str());
  std::printf("\n");
  std::printf("bounds:     x [%.3f, %.3f]  y [%.3f, %.3f]  z [%.3f, %.3f] m\n", info.min.x(),
              info.max.x(), info.min.y(), info.max.y(), info.min.z(), info.max.z());
}

void print_map_info(const std::string& path) {
  MapMetadata meta;
  const OccupancyGrid grid = read_nav2_map(path, &meta);
  const GridGeometry& g = grid.geometry;
  const OccupancyStats s = occupancy_stats(grid);
  std::printf("map:        %s\n", path.c_str());
  std::printf("image:      %s (mode %s, negate %d)\n", meta.image.c_str(), to_string(meta.mode),
              meta.negate ? 1 : 0);
  std::printf("size:       %d x %d cells (%.2f x %.2f m)\n", g.width, g.height,
              g.width * g.resolution_m, g.height * g.resolution_m);
  std::printf("resolution: %g m/cell\n", g.resolution_m);
  std::printf("origin:     [%g, %g, %g]\n", g.origin_x_m, g.origin_y_m, g.origin_yaw_rad);
  std::printf("cells:      %.2f %% occupied, %.2f %% free, %.2f %% unknown\n", 100.0 * s.occupied,
              100.0 * s.free, 100.0 * s.unknown);
}

// A map directory's contents beside its grid: trunks, rows, corridors, the graph, warnings.
void print_orchard_info(const std::string& dir) {
  const OrchardMap m = load_map(dir);
  const BuildReport& r = m.report;
  const auto comps = m.graph.components();
  std::size_t edges = m.graph.edges.size();
  std::printf("built from: %s (%zu in)\n", r.input_kind.c_str(), r.input_points);
  std::printf("trunks:     %zu\n", m.trunks.size());
  std::printf("rows:       %zu\n", m.rows.size());
  std::printf("corridors:  %zu\n", m.graph.corridors.size());
  std::printf("graph:      %zu nodes, %zu edges, %zu component%s", m.graph.nodes.size(), edges,
              comps.size(), comps.size() == 1 ? "" : "s");
  if (comps.size() > 1) {
    std::printf(" (nodes per component:");
    for (std::size_t i = 0; i < comps.size(); ++i) std::printf("%s %zu", i ? "," : "", comps[i].size());
    std::printf(")");
  }
  std::printf("\n");
  std::printf("orchard:    %.2f %% unknown inside\n", 100.0 * r.unknown_inside);
  std::printf("warnings:   %zu\n", r.warnings.size());
  for (const auto& w : r.warnings) std::printf("  - %s\n", w.c_str());
}

}  // namespace

void print_info(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw std::invalid_argument("PATH '" + path + "': no such file or directory");
  if (is_map_path(path)) {
    print_map_info(path);
    if (fs::is_directory(path, ec) && fs::exists(fs::path(path) / "agronav.yaml", ec)) {
      print_orchard_info(path);
    }
  } else {
    print_cloud_info(path);
  }
}

void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "info", "Describe a point cloud (.pcd, .ply), a map YAML or a map directory");
  auto path = std::make_shared<std::string>();
  cmd->add_option("PATH", *path, "cloud file, map_server YAML, or map directory")->required();
  cmd->callback([path] { print_info(*path); });
}

}  // namespace agronav::cli
