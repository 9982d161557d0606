// SPDX-License-Identifier: Apache-2.0
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "agronav/mapping/cloud_stats.hpp"
#include "agronav/core/io.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/trunks.hpp"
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

/// The figures of cloud_stats beside those of the real LIO-SAM apple block, around the true
/// trunks of a truth.json or, without one, the trunks detect_trunks finds.
void print_cloud_stats(const std::string& path, const std::string& truth_path) {
  const PointCloud cloud = read_cloud(path);
  std::vector<Eigen::Vector2d> trunks;
  std::string source;
  if (!truth_path.empty()) {
    std::ifstream in(truth_path);
    if (!in) throw std::invalid_argument("--truth '" + truth_path + "': cannot read the file");
    std::stringstream text;
    text << in.rdbuf();
    trunks = truth_trunks_from_json(text.str(), "--truth '" + truth_path + "'");
    source = "from " + truth_path;
  } else {
    for (const Trunk& t : detect_trunks(cloud)) trunks.push_back(t.center_m);
    source = "detected";
  }
  const CloudStats s = cloud_stats(cloud, trunks);
  const CloudStats r = lio_sam_apple_reference();
  std::printf("stats:      %s, %zu trunks (%s)\n", path.c_str(), s.trunks, source.c_str());
  std::printf("%-44s %10s %10s\n", "figure", "cloud", "real map");
  auto row = [](const char* name, double v, double ref, const char* fmt) {
    char a[32], b[32];
    std::snprintf(a, sizeof a, fmt, v);
    if (ref > 0.0) {
      std::snprintf(b, sizeof b, fmt, ref);
    } else {
      std::snprintf(b, sizeof b, "-");
    }
    std::printf("%-44s %10s %10s\n", name, a, b);
  };
  row("points per m2 (block + 5 m)", s.points_per_m2, r.points_per_m2, "%.1f");
  row("ground points per m2", s.ground_points_per_m2, r.ground_points_per_m2, "%.1f");
  row("block cells without ground", s.ground_empty_cell_fraction, r.ground_empty_cell_fraction,
      "%.2f");
  row("ground NN spacing, median [m]", s.ground_nn_median_m, r.ground_nn_median_m, "%.3f");
  row("ground NN spacing, p90 [m]", s.ground_nn_p90_m, r.ground_nn_p90_m, "%.3f");
  row("band points within 0.3 m of a trunk, median", s.band_points_median, r.band_points_median,
      "%.0f");
  row("band points within 0.3 m of a trunk, min", s.band_points_min, r.band_points_min, "%.0f");
  row("band spread around centroid, rms [m]", s.band_spread_rms_median_m,
      r.band_spread_rms_median_m, "%.3f");
  row("centroid offset, median [m]", s.centroid_offset_median_m, r.centroid_offset_median_m,
      "%.3f");
  row("centroid offset, p90 [m]", s.centroid_offset_p90_m, r.centroid_offset_p90_m, "%.3f");
  row("band points not trunk", s.band_non_trunk_fraction, r.band_non_trunk_fraction, "%.2f");
  row("0.8-2.0 m points within 1 m of a tree", s.canopy_points_median, r.canopy_points_median,
      "%.0f");
  row("bbox area / block area", s.bbox_to_block, r.bbox_to_block, "%.1f");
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
  if (m.geo_origin) {
    std::printf("geo:        map frame (0, 0) at longitude %.8f, latitude %.8f (WGS84; "
                "graph_wgs84.geojson, rows_wgs84.geojson)\n",
                m.geo_origin->lon_deg, m.geo_origin->lat_deg);
  }
  std::printf("corridors:  %zu, %zu side lane%s around the blocks\n", m.graph.corridors.size(),
              r.side_lanes, r.side_lanes == 1 ? "" : "s");
  std::printf("graph:      %zu nodes, %zu edges, %zu component%s", m.graph.nodes.size(), edges,
              comps.size(), comps.size() == 1 ? "" : "s");
  if (comps.size() > 1) {
    std::printf(" (nodes per component:");
    for (std::size_t i = 0; i < comps.size(); ++i) std::printf("%s %zu", i ? "," : "", comps[i].size());
    std::printf(")");
  }
  if (r.connectors > 0) {
    std::printf("; %zu connector%s joining its parts, %.1f m", r.connectors,
                r.connectors == 1 ? "" : "s", r.connector_length_m);
  }
  std::printf("\n");
  const TopoGraph route = route_server_graph(m.graph, m.config.graph.route_spacing_m);
  std::printf("route graph: %zu nodes, %zu edges (graph.geojson, for Nav2's Route Server)\n",
              route.nodes.size(), route.edges.size());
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
  auto stats = std::make_shared<bool>(false);
  auto truth = std::make_shared<std::string>();
  cmd->add_option("PATH", *path, "cloud file, map_server YAML, or map directory")->required();
  cmd->add_flag("--stats", *stats,
                "for a cloud: density, ground cover, trunk blobs, clutter and bounds, beside "
                "the figures of a real LIO-SAM orchard map");
  cmd->add_option("--truth", *truth,
                  "with --stats: truth.json whose trunks the figures use (default: the trunks "
                  "detected in the cloud)")
      ->check(CLI::ExistingFile);
  cmd->callback([path, stats, truth] {
    if (!*stats) {
      if (!truth->empty()) throw std::invalid_argument("--truth: needs --stats");
      print_info(*path);
      return;
    }
    std::error_code ec;
    if (!fs::exists(*path, ec)) {
      throw std::invalid_argument("PATH '" + *path + "': no such file or directory");
    }
    if (is_map_path(*path)) throw std::invalid_argument("--stats: PATH must be a cloud file");
    print_cloud_info(*path);
    print_cloud_stats(*path, *truth);
  });
}

}  // namespace agronav::cli
