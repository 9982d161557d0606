// SPDX-License-Identifier: Apache-2.0
// Where a query's time goes: random three-corridor serpentines (as benchmarks/query.py draws
// them) on a preset's map, each planned once after a warm-up; prints the percentiles of the total
// (wall time, and the thread's CPU time: where the wall time is far above it, the query was
// preempted) and of every stage, and the slowest queries with what they needed (grid legs,
// smoothing repairs, the route's length). With --only K --repeat R it plans query K R times (for perf or
// callgrind). Built with -DAGRONAV_BUILD_BENCHMARKS=ON:
//   build/agronav_bench_query [--preset default] [--queries 300] [--allow-unknown]
//                             [--map-cache DIR] [--only K --repeat R] [--seed 1]
//                             [--dump FILE]
// --dump writes every result (status, counters, poses) as text, to compare two builds' answers.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/planning/planner.hpp"

namespace {

using agronav::Pose2D;

struct Route {
  Pose2D start, goal;
  std::vector<Eigen::Vector2d> via;
};

/// Two jittered via points per corridor first .. first + 2 of a straight block along +x from the
/// origin, alternating direction; the start 2.5-4.5 m before the first corridor's entry, the goal
/// as far beyond the last one's exit.
Route serpentine(std::mt19937_64& rng, const agronav::OrchardBlockSpec& block, int first) {
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const double row_sp = block.row_spacing_m;
  const double length = (block.trees_per_row - 1) * block.tree_spacing_m;
  Route r;
  for (int k = 0; k < 3; ++k) {
    const double y = (first + k + 0.5) * row_sp;
    double a = u(0.1, 0.3), b = u(0.7, 0.9);
    if (k % 2 == 1) std::swap(a, b);
    r.via.emplace_back(a * length, y + u(-0.4, 0.4));
    r.via.emplace_back(b * length, y + u(-0.4, 0.4));
  }
  r.start = {-u(2.5, 4.5), (first + 0.5) * row_sp + u(-0.8, 0.8), 0.0};
  r.goal = {length + u(2.5, 4.5), (first + 2.5) * row_sp + u(-0.8, 0.8), 0.0};
  return r;
}

/// This thread's CPU time [ms].
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q / 100.0 * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  std::string preset = "default", cache, dump;
  int queries = 300, only = -1, repeat = 1;
  unsigned seed = 1;
  bool allow_unknown = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--preset") preset = next();
    else if (a == "--queries") queries = std::stoi(next());
    else if (a == "--allow-unknown") allow_unknown = true;
    else if (a == "--map-cache") cache = next();
    else if (a == "--only") only = std::stoi(next());
    else if (a == "--repeat") repeat = std::stoi(next());
    else if (a == "--seed") seed = static_cast<unsigned>(std::stoul(next()));
    else if (a == "--dump") dump = next();
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const agronav::OrchardSpec spec = agronav::orchard_preset(preset);
  std::shared_ptr<const agronav::OrchardMap> map;
  const std::string dir = cache.empty() ? "" : cache + "/" + preset;
  if (!dir.empty() && std::filesystem::exists(dir)) {
    map = std::make_shared<const agronav::OrchardMap>(agronav::load_map(dir));
  } else {
    const auto orchard = agronav::simulate_orchard(spec);
    map = std::make_shared<const agronav::OrchardMap>(agronav::build_map(orchard.cloud));
    if (!dir.empty()) agronav::save_map(*map, dir);
  }
  agronav::PlannerConfig config;
  config.obstacles.allow_unknown = allow_unknown;
  const agronav::Planner planner(map, config);
  std::mt19937_64 rng(seed);
  std::vector<Route> routes;
  for (int i = 0; i < queries; ++i) {
    const int last_first = spec.blocks[0].rows - 4;  // three corridors from `first`
    routes.push_back(serpentine(rng, spec.blocks[0],
                                std::uniform_int_distribution<int>(0, last_first)(rng)));
  }
  for (int i = 0; i < 5 && i < queries; ++i) {
    planner.plan(routes[i].start, routes[i].goal, routes[i].via);
  }
  if (only >= 0) {
    const Route& r = routes[static_cast<std::size_t>(only)];
    double total = 0.0;
    for (int k = 0; k < repeat; ++k) total += planner.plan(r.start, r.goal, r.via).times.total_ms;
    std::printf("query %d: %.4f ms mean of %d\n", only, total / repeat, repeat);
    return 0;
  }
  if (!dump.empty()) {
    std::FILE* f = std::fopen(dump.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", dump.c_str());
      return 2;
    }
    for (int i = 0; i < queries; ++i) {
      const auto r = planner.plan(routes[i].start, routes[i].goal, routes[i].via);
      std::fprintf(f, "query %d: %s, %zu poses, %.17g m, %zu fallback legs, %d repairs, %d local "
                   "fallbacks, %d cusps, %zu warnings\n", i, agronav::to_string(r.status),
                   r.poses.size(), r.length_m, r.fallback_legs.size(), r.repair_iterations,
                   r.local_fallbacks, r.cusps, r.warnings.size());
      for (const auto& w : r.warnings) std::fprintf(f, "  %s\n", w.c_str());
      for (const auto& p : r.poses) std::fprintf(f, "%.17g %.17g %.17g\n", p.x, p.y, p.yaw_rad);
    }
    std::fclose(f);
  }
  struct Row {
    int index;
    agronav::PlanResult r;
  };
  std::vector<Row> rows;
  std::vector<double> total, cpu, snap, graph, entry, smooth, grid, rest;
  int failed = 0, preempted = 0;
  for (int i = 0; i < queries; ++i) {
    const double cpu0 = thread_cpu_ms();
    agronav::PlanResult r = planner.plan(routes[i].start, routes[i].goal, routes[i].via);
    const double cpu_ms = thread_cpu_ms() - cpu0;
    if (!r.ok()) {
      ++failed;
      std::printf("query %d: %s: %s\n", i, agronav::to_string(r.status), r.message.c_str());
      continue;
    }
    const auto& t = r.times;
    total.push_back(t.total_ms);
    cpu.push_back(cpu_ms);
    preempted += t.total_ms > cpu_ms + 1.0;
    snap.push_back(t.snap_ms);
    graph.push_back(t.graph_search_ms);
    entry.push_back(t.entry_exit_ms);
    smooth.push_back(t.smoothing_ms);
    grid.push_back(t.grid_search_ms);
    rest.push_back(t.total_ms - t.snap_ms - t.graph_search_ms - t.entry_exit_ms - t.smoothing_ms -
                   t.grid_search_ms);
    // Only the figures are kept: results held on would make every query fault in fresh pages
    // for its poses, which a robot that uses a path and drops it does not see.
    std::vector<Pose2D>().swap(r.poses);
    agronav::Polyline2D().swap(r.route);
    rows.push_back({i, std::move(r)});
  }
  std::printf("%s (allow_unknown=%d): %zu ok, %d failed; %d queries took over 1 ms more wall "
              "than CPU time (preempted)\n", preset.c_str(), allow_unknown, total.size(), failed,
              preempted);
  std::printf("| stage | p50 [ms] | p90 [ms] | p99 [ms] | max [ms] |\n|---|---|---|---|---|\n");
  for (const auto& [name, v] : {std::pair{"total", &total}, std::pair{"CPU time", &cpu},
                                std::pair{"snap", &snap},
                                std::pair{"graph", &graph}, std::pair{"entry/exit", &entry},
                                std::pair{"smoothing", &smooth}, std::pair{"grid legs", &grid},
                                std::pair{"rest", &rest}}) {
    std::printf("| %s | %.4f | %.4f | %.4f | %.4f |\n", name, pct(*v, 50), pct(*v, 90),
                pct(*v, 99), pct(*v, 100));
  }
  std::sort(rows.begin(), rows.end(),
            [](const Row& a, const Row& b) { return a.r.times.total_ms > b.r.times.total_ms; });
  std::printf("slowest:\n");
  for (std::size_t k = 0; k < rows.size() && k < 12; ++k) {
    const auto& r = rows[k].r;
    std::printf(
        "  #%d %.3f ms: snap %.3f graph %.3f entry/exit %.3f smoothing %.3f grid %.3f; "
        "%zu fallback legs, %d repairs, %d local fallbacks, %.1f m, %zu warnings\n",
        rows[k].index, r.times.total_ms, r.times.snap_ms, r.times.graph_search_ms,
        r.times.entry_exit_ms, r.times.smoothing_ms, r.times.grid_search_ms,
        r.fallback_legs.size(), r.repair_iterations, r.local_fallbacks, r.length_m,
        r.warnings.size());
    for (const auto& w : r.warnings) std::printf("      %s\n", w.c_str());
  }
  return 0;
}
