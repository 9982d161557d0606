// SPDX-License-Identifier: Apache-2.0
// `agronav_plan demo`: the whole job on the default synthetic orchard: simulate, build the map,
// plan a serpentine route through three corridors, write everything, report the row error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/core/util.hpp"
#include "agronav/eval/metrics.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/mapping/render.hpp"
#include "agronav/planning/planner.hpp"
#include "agronav/eval/synthetic.hpp"
#include "commands.hpp"

namespace agronav::cli {

using detail::Clock;
using detail::ms_since;

void write_path_csv(const std::vector<Pose2D>& poses, const std::string& path);

namespace fs = std::filesystem;

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo",
      "The whole job: synthesize the default orchard, build its map, plan a serpentine "
      "route through three corridors, write map, path and PNG");
  auto out_dir = std::make_shared<std::string>("agronav-demo");
  cmd->add_option("-o,--output", *out_dir, "output directory (default ./agronav-demo)");
  cmd->callback([out_dir] {
    const fs::path dir(*out_dir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::invalid_argument("-o: cannot create directory '" + dir.string() + "'");

    std::printf("agronav demo: the \"default\" synthetic orchard\n");
    auto t0 = Clock::now();
    const SyntheticOrchard orchard = simulate_orchard(orchard_preset("default"));
    std::printf("  simulate:  %zu points, %zu trees, %zu rows (%.0f ms)\n",
                static_cast<std::size_t>(orchard.cloud.rows()), orchard.truth.trees.size(),
                orchard.truth.rows.size(), ms_since(t0));
    t0 = Clock::now();
    auto map = std::make_shared<const OrchardMap>(build_map(orchard.cloud));
    std::printf(
        "  map:       %zu trunks, %zu rows, %zu corridors, %zu nodes, %zu edges (%.0f ms)\n",
        map->trunks.size(), map->rows.size(), map->graph.corridors.size(), map->graph.nodes.size(),
        map->graph.edges.size(), ms_since(t0));
    const fs::path map_dir = dir / "map";
    save_map(*map, map_dir.string());
    {
      std::ofstream truth(dir / "truth.json");
      truth << truth_to_json(orchard.truth);
    }

    // A serpentine through three corridors of the middle of the block: two via points per
    // corridor (at 20 % and 80 % of its length) choose it and its direction.
    const auto& corridors = orchard.truth.corridors;
    if (corridors.size() < 3)
      throw std::runtime_error("demo: the orchard has fewer than 3 corridors");
    const int first = static_cast<int>(corridors.size()) / 2 - 1;
    std::vector<Eigen::Vector2d> via;
    std::vector<int> traversed;
    for (int k = 0; k < 3; ++k) {
      const Polyline2D& c = corridors[first + k].centerline;
      const bool forward = k % 2 == 0;
      via.push_back(point_at_fraction(c, forward ? 0.2 : 0.8));
      via.push_back(point_at_fraction(c, forward ? 0.8 : 0.2));
      traversed.push_back(first + k);
    }
    auto beyond = [](const Polyline2D& c, bool at_end, double d) {
      const Eigen::Vector2d p = at_end ? c.back() : c.front();
      const Eigen::Vector2d q = at_end ? c[c.size() - 2] : c[1];
      return Eigen::Vector2d(p + (p - q).normalized() * d);
    };
    const Eigen::Vector2d s = beyond(corridors[first].centerline, false, 3.5);
    const Eigen::Vector2d g = beyond(corridors[first + 2].centerline, true, 3.5);
    const Eigen::Vector2d dir0 = corridors[first].centerline[1] - corridors[first].centerline[0];
    const Pose2D start{s.x(), s.y(), std::atan2(dir0.y(), dir0.x())};
    const Pose2D goal{g.x(), g.y(), std::atan2(dir0.y(), dir0.x())};

    const Planner planner(map);
    PlanResult r = planner.plan(start, goal, via);
    if (!r.ok()) {
      std::printf("  plan:      %s: %s\n", to_string(r.status), r.message.c_str());
      throw ExitRequest{kExitNoPath};
    }
    std::vector<double> times;
    for (int i = 0; i < 50; ++i) times.push_back(planner.plan(start, goal, via).times.total_ms);
    std::sort(times.begin(), times.end());

    // Row-center error (the paper's metric, agronav/eval/metrics.hpp): 11 reference points per
    // traversed corridor, distance to the path; clearance and row crossings at the same time.
    const PathMetrics m = evaluate_path(path_points(r.poses), orchard.truth, traversed);
    const fs::path csv = dir / "path.csv", png = dir / "demo.png";
    write_path_csv(r.poses, csv.string());
    RenderOverlay overlay;
    overlay.path = r.poses;
    overlay.start = start;
    overlay.goal = goal;
    overlay.via = via;
    overlay.title = "demo: default synthetic orchard";
    write_png(render_map(*map, overlay), png.string());
    std::printf(
        "  route:     start (%.2f, %.2f) -> 6 via points in corridors %d-%d -> goal "
        "(%.2f, %.2f)\n",
        start.x, start.y, first, first + 2, goal.x, goal.y);
    std::printf("  path:      %zu poses every 0.05 m, length %.2f m\n", r.poses.size(), r.length_m);
    std::printf(
        "  query:     %.3f ms median of 50 (snap %.3f, graph %.3f, entry/exit %.3f, "
        "smoothing %.3f)\n",
        times[times.size() / 2], r.times.snap_ms, r.times.graph_search_ms, r.times.entry_exit_ms,
        r.times.smoothing_ms);
    std::printf(
        "  row error: mean %.3f m, max %.3f m over %d reference points (3 corridors); "
        "clearance min %.2f m; %d row crossings\n",
        m.error.mean, m.error.max, m.error.count, m.clearance.min, m.row_crossings);
    std::printf("  wrote:     %s/, %s, %s\n", map_dir.string().c_str(), csv.string().c_str(),
                png.string().c_str());
  });
}

}  // namespace agronav::cli
