// SPDX-License-Identifier: Apache-2.0
// The offline pipeline (cloud, tree positions, tree lines or a Nav2 map → OrchardMap) and the map
// directory: written to a temporary sibling and renamed into place, read back equal.
#include "agronav/mapping/orchard_map.hpp"

#include <fcntl.h>  // AT_FDCWD
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc 2.28)
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "agronav/core/csv.hpp"
#include "agronav/mapping/connectors.hpp"
#include "agronav/mapping/ground.hpp"
#include "agronav/core/io.hpp"
#include "agronav/core/version.hpp"
#include "agronav/core/util.hpp"
#include "map_config_yaml.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;
using detail::Clock;
using detail::format_double;
using detail::ms_since;

// Runs one stage: times it, reports progress, and prefixes its std::invalid_argument messages
// with the stage's name so that the user knows which step found nothing to build on.
class StageRunner {
 public:
  StageRunner(BuildReport* report, const ProgressCallback& progress, int stages)
      : report_(report), progress_(progress), stages_(stages) {}

  /// Runs f; `describe(result)` (or `describe()` for a void f) is the progress message.
  template <typename F, typename D>
  auto run(const std::string& key, const std::string& label, F&& f, D&& describe) {
    const auto t0 = Clock::now();
    try {
      if constexpr (std::is_void_v<decltype(f())>) {
        f();
        finish(key, t0, describe());
      } else {
        auto r = f();
        finish(key, t0, describe(r));
        return r;
      }
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind(label + ":", 0) == 0) throw;
      throw std::invalid_argument(label + ": " + what);
    }
  }

  /// A stage already run, `ms` long.
  void record(const std::string& key, double ms, std::string message) {
    report_->stage_ms.emplace_back(key, ms);
    ++done_;
    if (progress_) progress_({key, done_, stages_, std::move(message), ms / 1e3});
  }

  void done() { report_->total_ms = ms_since(start_); }

 private:
  void finish(const std::string& key, Clock::time_point t0, std::string message) {
    const double ms = ms_since(t0);
    report_->stage_ms.emplace_back(key, ms);
    ++done_;
    if (progress_) progress_({key, done_, stages_, std::move(message), ms / 1e3});
  }

  BuildReport* report_;
  ProgressCallback progress_;
  int stages_;
  int done_ = 0;
  Clock::time_point start_ = Clock::now();
};

std::string plural(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

std::string grid_message(const GridGeometry& g) {
  return std::to_string(g.width) + " x " + std::to_string(g.height) + " cells at " +
         format_double(g.resolution_m) + " m";
}

std::string rows_message(const std::vector<TreeRow>& rows) { return plural(rows.size(), "row"); }

std::string graph_message(const TopoGraph& g) {
  return plural(g.corridors.size(), "corridor") + ", " + plural(g.nodes.size(), "node") + ", " +
         plural(g.edges.size(), "edge");
}

std::string trunks_message(const std::vector<Trunk>& t) { return plural(t.size(), "trunk"); }

std::string cost_message(const CostMap& c) {
  const auto lethal = std::count(c.data.begin(), c.data.end(), cost::kLethal);
  return grid_message(c.geometry) + ", " + plural(static_cast<std::size_t>(lethal), "lethal cell");
}

// The points that span the orchard: the trunks of its rows and the graph's nodes (headlands,
// side lanes). Trunks in no row (a far structure's posts, a lone pole) do not stretch it; with
// no rows, every trunk counts.
std::vector<Eigen::Vector2d> orchard_points(const OrchardMap& m) {
  std::vector<Eigen::Vector2d> out;
  for (const TreeRow& row : m.rows) {
    for (int id : row.trunk_ids) {
      if (id >= 0 && id < static_cast<int>(m.trunks.size())) out.push_back(m.trunks[id].center_m);
    }
  }
  if (out.empty()) {
    for (const Trunk& t : m.trunks) out.push_back(t.center_m);
  }
  out.insert(out.end(), m.graph.nodes.begin(), m.graph.nodes.end());
  return out;
}

void fill_counts(OrchardMap* m) {
  BuildReport& r = m->report;
  r.trunks = m->trunks.size();
  r.rows = m->rows.size();
  r.corridors = m->graph.corridors.size();
  r.nodes = m->graph.nodes.size();
  r.edges = m->graph.edges.size();
  const auto comps = m->graph.components();
  r.components = comps.size();
  r.component_sizes.clear();
  for (const auto& c : comps) r.component_sizes.push_back(c.size());
  const GridGeometry& g = m->occupancy.geometry;
  r.grid_extent_m = {g.origin_x_m, g.origin_y_m, g.origin_x_m + g.width * g.resolution_m,
                     g.origin_y_m + g.height * g.resolution_m};
  r.unknown_inside = unknown_fraction_inside(m->occupancy, orchard_points(*m));
  r.warnings = map_warnings(*m);
}

// The last steps of every build: side lanes around each block and connectors between the graph's
// parts through the cost map, the counts and warnings of the report.
void finish(OrchardMap* m, StageRunner* s) {
  int lanes = 0;
  const ConnectorReport c = s->run(
      "connectors", "connectors",
      [&] {
        lanes = add_side_lanes(m->rows, m->cost, m->config.graph, &m->graph);
        return connect_components(m->rows, m->cost, m->config.graph, &m->graph);
      },
      [&](const ConnectorReport& r) {
        return plural(static_cast<std::size_t>(lanes), "side lane") + ", " +
               plural(static_cast<std::size_t>(r.connectors), "connector");
      });
  BuildReport& r = m->report;
  r.side_lanes = static_cast<std::size_t>(lanes);
  r.connectors = static_cast<std::size_t>(c.connectors);
  r.connector_length_m = c.length_m;
  r.connector_unknown_m = c.unknown_m;
  fill_counts(m);
  r.warnings.insert(r.warnings.end(), c.notes.begin(), c.notes.end());
  s->done();
}

// The region the grid of a cloud covers: the orchard's extent (orchard_points) grown by
// crop_margin_m, within the cloud's extent (none: the whole cloud).
std::optional<Extent2D> crop_extent(const OrchardMap& m, const PointCloud& cloud) {
  const double margin = m.config.grid.crop_margin_m;
  if (!(margin > 0.0) || m.trunks.empty()) return std::nullopt;
  Extent2D e;
  e.lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
  e.hi = -e.lo;
  for (const auto& p : orchard_points(m)) {
    e.lo = e.lo.cwiseMin(p);
    e.hi = e.hi.cwiseMax(p);
  }
  const Eigen::Vector2f clo = cloud.leftCols<2>().colwise().minCoeff().transpose();
  const Eigen::Vector2f chi = cloud.leftCols<2>().colwise().maxCoeff().transpose();
  e.lo = (e.lo.array() - margin).max(clo.cast<double>().array()).matrix();
  e.hi = (e.hi.array() + margin).min(chi.cast<double>().array()).matrix();
  if (!(e.lo.array() <= e.hi.array()).all()) return std::nullopt;
  return e;
}

// The trunk filters' rejections. TrunkStats counts the rejected clusters of all filters together;
// a detector that counts them per filter lists each here.
std::vector<std::pair<std::string, std::size_t>> trunk_rejections(const TrunkStats& st) {
  return {{"all filters", st.rejected}};
}

// An upper estimate of the graph's nodes, refused over InputLimits::max_graph_nodes before the
// graph is built: every row bounds at most two corridors, each grown by omega_margin_m at both
// ends, and bisection to l_max_m at most doubles the pieces a stretch needs.
void check_graph_size(const std::vector<TreeRow>& rows, const GraphConfig& c) {
  double length = 0.0;
  for (const TreeRow& r : rows) {
    for (std::size_t k = 1; k < r.line.size(); ++k) length += (r.line[k] - r.line[k - 1]).norm();
    length += 2.0 * (c.omega_margin_m + c.max_separation_m);
  }
  const double step = std::min(c.l_max_m, c.d_node_m);
  const double estimate = 2.0 * 2.0 * length / step;
  const auto limit = static_cast<double>(input_limits().max_graph_nodes);
  if (!(estimate <= limit)) {
    throw std::invalid_argument(
        "graph: " + std::to_string(rows.size()) + " rows of " + format_double(length) +
        " m with l_max_m " + format_double(c.l_max_m) + " would make up to " +
        format_double(std::ceil(estimate)) + " nodes, over the limit of " +
        std::to_string(input_limits().max_graph_nodes) +
        " (InputLimits::max_graph_nodes); use a larger graph.l_max_m");
  }
}

// The cells of a grid over [lo, hi] grown by the margin, refused over
// InputLimits::max_grid_cells before anything is allocated.
void check_grid_cells(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const GridConfig& g) {
  const Eigen::Vector2d span = (hi - lo).array() + 2.0 * g.margin_m;
  const double cells = (span.x() / g.resolution_m + 2.0) * (span.y() / g.resolution_m + 2.0);
  const auto limit = static_cast<double>(input_limits().max_grid_cells);
  if (!(cells <= limit)) {
    throw std::invalid_argument(
        "occupancy: an extent of " + format_double(span.x()) + " x " + format_double(span.y()) +
        " m at grid.resolution_m " + format_double(g.resolution_m) + " needs " +
        format_double(std::ceil(cells)) + " cells, over the limit of " +
        std::to_string(input_limits().max_grid_cells) +
        " (InputLimits::max_grid_cells); use a coarser resolution");
  }
}

// Rows and graph, shared by every input kind.
void rows_and_graph(OrchardMap* m, StageRunner* s) {
  if (m->trunks.empty()) {
    throw std::invalid_argument("row fitting: no tree rows found (no trunks were detected)");
  }
  m->rows = s->run(
      "rows", "row fitting", [&] { return fit_rows(m->trunks, m->config.rows); }, rows_message);
  if (m->rows.empty()) throw std::invalid_argument("row fitting: no tree rows found");
  check_graph_size(m->rows, m->config.graph);
  m->graph = s->run(
      "graph", "graph", [&] { return build_graph(m->rows, m->config.graph); }, graph_message);
}

// The extent a grid from trees or lines covers: trees, rows, graph nodes and the side lanes.
std::pair<Eigen::Vector2d, Eigen::Vector2d> extent_of(const OrchardMap& m) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector2d hi = -lo;
  auto add = [&](const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Trunk& t : m.trunks) add(t.center_m);
  for (const TreeRow& r : m.rows) {
    for (const auto& p : r.line) add(p);
  }
  for (const auto& p : m.graph.nodes) add(p);
  // Room for the side lanes (add_side_lanes) half a spacing beyond the outer rows, in the middle
  // of a free band a spacing wide: a map from trees or lines is free wherever no tree stands.
  double pad = 0.0;
  for (const Corridor& c : m.graph.corridors) pad = std::max(pad, c.spacing_m);
  return {lo.array() - pad, hi.array() + pad};
}

void rasterized_grids(OrchardMap* m, StageRunner* s) {
  std::vector<Polyline2D> lines;
  if (m->report.input_kind == "lines") {
    for (const TreeRow& r : m->rows) lines.push_back(r.line);
  }
  const auto extent = extent_of(*m);  // captured below: no structured binding (C++17)
  const Eigen::Vector2d lo = extent.first, hi = extent.second;
  check_grid_cells(lo, hi, m->config.grid);
  m->occupancy = s->run(
      "occupancy", "occupancy",
      [&] { return rasterize_occupancy(m->trunks, lines, lo, hi, m->config.grid); },
      [](const OccupancyGrid& g) { return grid_message(g.geometry); });
  m->cost = s->run(
      "cost", "cost map", [&] { return build_costmap(m->occupancy, m->config.grid.d_max_m); },
      cost_message);
}

OrchardMap build_from_finite(const PointCloud& cloud, std::size_t input_points, std::size_t dropped,
                             double filter_ms, const MapConfig& config,
                             const ProgressCallback& progress) {
  OrchardMap m;
  m.config = config;
  m.report.input_kind = "cloud";
  m.report.input_points = input_points;
  m.report.dropped_points = dropped;
  StageRunner s(&m.report, progress, 8);
  s.record("filter", filter_ms,
           std::to_string(cloud.rows()) + " points kept, " + std::to_string(dropped) +
               " non-finite dropped");
  if (cloud.rows() == 0) {
    throw std::invalid_argument(
        "cloud: the cloud is empty" +
        (dropped ? " (all " + std::to_string(dropped) + " points are NaN or infinite)"
                 : std::string()));
  }
  check_grid_cells(cloud.leftCols<2>().colwise().minCoeff().transpose().cast<double>(),
                   cloud.leftCols<2>().colwise().maxCoeff().transpose().cast<double>(),
                   config.grid);
  const GroundModel ground = s.run(
      "ground", "ground", [&] { return estimate_ground(cloud, config.trunks.ground); },
      [](const GroundModel& g) {
        return std::to_string(g.width) + " x " + std::to_string(g.height) + " cells of " +
               format_double(g.cell_m) + " m";
      });
  TrunkStats stats;
  m.trunks = s.run(
      "trunks", "trunk detection",
      [&] { return detect_trunks(cloud, ground, config.trunks, &stats); },
      [&](const std::vector<Trunk>& t) {
        return trunks_message(t) + " (of " + plural(stats.clusters, "cluster") + ")";
      });
  m.report.trunk_clusters = stats.clusters;
  m.report.trunk_rejected = stats.rejected;
  m.report.trunk_rejections = trunk_rejections(stats);
  rows_and_graph(&m, &s);
  m.occupancy = s.run("occupancy", "occupancy", [&] {
    const auto crop = crop_extent(m, cloud);
    OccupancyBuildStats st;
    OccupancyGrid grid = build_occupancy(cloud, ground, config.grid, crop ? &*crop : nullptr, &st);
    mark_trunks(&grid, m.trunks, config.grid.trunk_radius_m);  // solid, not hollow rings
    BuildReport& r = m.report;
    r.cropped_points = st.cropped_points;
    r.cloud_extent_m = {st.cloud_extent.lo.x(), st.cloud_extent.lo.y(), st.cloud_extent.hi.x(),
                        st.cloud_extent.hi.y()};
    r.ground_spacing_m = st.ground_spacing_m;
    r.seen_radius_m = st.seen_radius_m;
    r.holes_filled = st.holes_filled;
    return grid;
  }, [](const OccupancyGrid& g) { return grid_message(g.geometry); });
  m.cost = s.run(
      "cost", "cost map", [&] { return build_costmap(m.occupancy, config.grid.d_max_m); },
      cost_message);
  finish(&m, &s);
  return m;
}

bool all_finite(const float* p, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n * 3; ++i) {
    if (!std::isfinite(p[i])) return false;
  }
  return true;
}

PointCloud finite_points(const float* p, Eigen::Index n, std::size_t* dropped) {
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const float* q = p + 3 * i;
    kept += std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
  }
  PointCloud out(kept, 3);
  float* o = out.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const float* q = p + 3 * i;
    if (std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2])) {
      o[0] = q[0];
      o[1] = q[1];
      o[2] = q[2];
      o += 3;
    }
  }
  *dropped = static_cast<std::size_t>(n - kept);
  return out;
}

// ---- map directory -----------------------------------------------------------------------------

constexpr const char* kOccupancyYaml = "map.yaml";
constexpr const char* kCostImage = "costmap.pgm";
constexpr const char* kCostYaml = "costmap.yaml";
constexpr const char* kTrunksCsv = "trunks.csv";
constexpr const char* kRowsGeojson = "rows.geojson";
constexpr const char* kGraphGeojson = "graph.geojson";
constexpr const char* kPlanningGraphGeojson = "planning_graph.geojson";
constexpr const char* kAgronavYaml = "agronav.yaml";
constexpr const char* kGraphWgs84 = "graph_wgs84.geojson";
constexpr const char* kRowsWgs84 = "rows_wgs84.geojson";

std::string random_suffix() {
  std::random_device rd;
  std::ostringstream s;
  s << std::hex << rd() << rd();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

constexpr const char* kTrunksHeader = "x,y,radius,points";

std::string trunks_csv(const std::vector<Trunk>& trunks) {
  std::string s = csv::line({kTrunksHeader});
  for (const Trunk& t : trunks) {
    s += csv::line({format_double(t.center_m.x()), format_double(t.center_m.y()),
                    format_double(t.radius_m), std::to_string(t.points)});
  }
  return s;
}

std::vector<Trunk> parse_trunks_csv(const std::string& text) {
  const csv::Table table = csv::parse(text, "");
  if (table.header_line == 0) throw std::invalid_argument("empty file (no header)");
  if (table.header_text != kTrunksHeader) {
    throw std::invalid_argument(std::string("header must be '") + kTrunksHeader + "', got '" +
                                table.header_text + "'");
  }
  std::vector<Trunk> out;
  for (const csv::Row& row : table.rows) {
    Trunk t;
    t.center_m = {csv::number(row, 0, "x", ""), csv::number(row, 1, "y", "")};
    t.radius_m = csv::number(row, 2, "radius", "");
    t.points = csv::count(row, 3, "points", "");
    if (t.center_m.cwiseAbs().maxCoeff() > 1e9 || t.radius_m < 0.0) {
      throw std::invalid_argument("line " + std::to_string(row.line) +
                                  ": holds a position beyond 1e9 m or a negative radius");
    }
    out.push_back(t);
  }
  return out;
}

// A key and its value in the current map of `out`.
template <typename T>
void emit(YAML::Emitter& out, const char* key, const T& value) {
  out << YAML::Key << key << YAML::Value << value;
}

void emit_m(YAML::Emitter& out, const char* key, double value) {
  emit(out, key, format_double(value));
}

void emit_doubles(YAML::Emitter& out, const char* key, const std::vector<double>& values) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const double v : values) out << format_double(v);
  out << YAML::EndSeq;
}

// The report's quality section: bounds and crop, free-space estimate, trunk filters, warnings.
void emit_report_quality(YAML::Emitter& out, const BuildReport& r) {
  out << YAML::Key << "trunk_rejections" << YAML::Value;
  if (r.trunk_rejections.empty()) out << YAML::Flow;
  out << YAML::BeginMap;
  for (const auto& [filter, n] : r.trunk_rejections) {
    out << YAML::Key << YAML::DoubleQuoted << filter << YAML::Value << n;
  }
  out << YAML::EndMap;
  emit(out, "cropped_points", r.cropped_points);
  emit_doubles(out, "cloud_extent_m", r.cloud_extent_m);
  emit_doubles(out, "grid_extent_m", r.grid_extent_m);
  emit_m(out, "ground_spacing_m", r.ground_spacing_m);
  emit_m(out, "seen_radius_m", r.seen_radius_m);
  emit(out, "holes_filled", r.holes_filled);
  emit_m(out, "unknown_inside", r.unknown_inside);
  out << YAML::Key << "warnings" << YAML::Value;
  if (r.warnings.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const auto& w : r.warnings) out << YAML::DoubleQuoted << w;
  out << YAML::EndSeq;
}

void parse_report_quality(const YAML::Node& r, BuildReport* rep) {
  if (r["trunk_rejections"] && r["trunk_rejections"].IsMap()) {
    for (const auto& kv : r["trunk_rejections"]) {
      rep->trunk_rejections.emplace_back(kv.first.as<std::string>(), kv.second.as<std::size_t>());
    }
  }
  rep->cropped_points = r["cropped_points"].as<std::size_t>(0);
  if (r["cloud_extent_m"]) rep->cloud_extent_m = r["cloud_extent_m"].as<std::vector<double>>();
  if (r["grid_extent_m"]) rep->grid_extent_m = r["grid_extent_m"].as<std::vector<double>>();
  rep->ground_spacing_m = r["ground_spacing_m"].as<double>(0.0);
  rep->seen_radius_m = r["seen_radius_m"].as<double>(0.0);
  rep->holes_filled = r["holes_filled"].as<std::size_t>(0);
  rep->unknown_inside = r["unknown_inside"].as<double>(0.0);
  if (r["warnings"]) rep->warnings = r["warnings"].as<std::vector<std::string>>();
}

void emit_report(YAML::Emitter& out, const BuildReport& r) {
  out << YAML::BeginMap;
  emit(out, "input_kind", r.input_kind);
  emit(out, "input_points", r.input_points);
  emit(out, "dropped_points", r.dropped_points);
  emit(out, "trunks", r.trunks);
  emit(out, "trunk_clusters", r.trunk_clusters);
  emit(out, "trunk_rejected", r.trunk_rejected);
  emit(out, "rows", r.rows);
  emit(out, "corridors", r.corridors);
  emit(out, "nodes", r.nodes);
  emit(out, "edges", r.edges);
  emit(out, "components", r.components);
  out << YAML::Key << "component_sizes" << YAML::Value << YAML::Flow << r.component_sizes;
  emit(out, "side_lanes", r.side_lanes);
  emit(out, "connectors", r.connectors);
  emit_m(out, "connector_length_m", r.connector_length_m);
  emit_m(out, "connector_unknown_m", r.connector_unknown_m);
  emit_report_quality(out, r);
  emit_m(out, "total_ms", r.total_ms);
  out << YAML::Key << "stage_ms" << YAML::Value << YAML::BeginSeq;
  for (const auto& [name, ms] : r.stage_ms) {
    out << YAML::Flow << YAML::BeginSeq << name << format_double(ms) << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

// The Route Server graph's section: its file, counts and connected components. Nav2 fails the
// routes between components without a word of why, so each is listed with its corridors, and
// every component but the largest with its node ids in graph.geojson.
void emit_route_graph(YAML::Emitter& out, const TopoGraph& route) {
  out << YAML::Key << "route_graph" << YAML::Value << YAML::BeginMap;
  emit(out, "file", kGraphGeojson);
  emit(out, "nodes", route.nodes.size());
  emit(out, "edges", route.edges.size());
  out << YAML::Comment("undirected; the file has two directed edge features per edge");
  const auto comps = route.components();
  out << YAML::Key << "components" << YAML::Value << YAML::BeginSeq;
  for (std::size_t k = 0; k < comps.size(); ++k) {
    std::set<int> corridors;
    for (int v : comps[k]) {
      if (route.node_corridor[v] >= 0) corridors.insert(route.node_corridor[v]);
    }
    out << YAML::BeginMap;
    emit(out, "nodes", comps[k].size());
    out << YAML::Key << "corridors" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int c : corridors) out << c;
    out << YAML::EndSeq;
    if (k > 0) out << YAML::Key << "node_ids" << YAML::Value << YAML::Flow << comps[k];
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

std::string agronav_yaml(const OrchardMap& m, const TopoGraph& route) {
  YAML::Emitter out;
  out << YAML::Comment(
             "agronav map directory (open map.yaml and costmap.yaml in Nav2's map_server, "
             "graph.geojson in its Route Server)")
      << YAML::BeginMap;
  emit(out, "format", "agronav-map");
  emit(out, "format_version", kMapFormatVersion);
  emit(out, "agronav_version", version());
  out << YAML::Key << "files" << YAML::Value << YAML::BeginMap;
  emit(out, "occupancy", kOccupancyYaml);
  out << YAML::Comment("Nav2 map_server YAML + map.pgm");
  emit(out, "costmap", kCostImage);
  emit(out, "costmap_yaml", kCostYaml);
  out << YAML::Comment("Nav2 map_server YAML of costmap.pgm (scale mode)");
  emit(out, "trunks", kTrunksCsv);
  emit(out, "rows", kRowsGeojson);
  emit(out, "graph", kGraphGeojson);
  out << YAML::Comment("Nav2 Route Server GeoJSON, nodes every graph.route_spacing_m");
  emit(out, "planning_graph", kPlanningGraphGeojson);
  out << YAML::Comment("agronav's own planning graph (edges <= graph.l_max_m), same format");
  if (m.geo_origin) {
    emit(out, "graph_wgs84", kGraphWgs84);
    emit(out, "rows_wgs84", kRowsWgs84);
    out << YAML::Comment("graph.geojson and rows.geojson in WGS84 lon/lat (RFC 7946)");
  }
  out << YAML::EndMap;
  if (m.geo_origin) {
    out << YAML::Key << "geo_origin" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "lon_deg" << YAML::Value << format_double(m.geo_origin->lon_deg);
    out << YAML::Key << "lat_deg" << YAML::Value << format_double(m.geo_origin->lat_deg);
    out << YAML::Comment("WGS84 position of the map frame's (0, 0); x east, y north [m]");
    out << YAML::Key << "projection" << YAML::Value << YAML::DoubleQuoted
        << geo_proj_string(*m.geo_origin);
    out << YAML::EndMap;
  }
  emit_route_graph(out, route);
  out << YAML::Key << "costmap" << YAML::Value << YAML::BeginMap;
  emit(out, "image", kCostImage);
  out << YAML::Comment("8-bit, top row first, the geometry of map.yaml");
  emit(out, "values", "nav2");
  out << YAML::Comment("0 free .. 252 graded, 254 lethal (occupied), 255 unknown");
  out << YAML::Key << "formula" << YAML::Value << YAML::SingleQuoted
      << "round(254 * (1 - d / d_max_m)) capped at 252 for 0 < d < d_max_m, 0 beyond";
  emit_m(out, "d_max_m", m.config.grid.d_max_m);
  emit(out, "nav2_yaml", kCostYaml);
  out << YAML::Comment("scale mode: cost c reads round(100 c / 254), lethal and unknown read 100");
  out << YAML::EndMap;
  out << YAML::Key << "config" << YAML::Value << YAML::Load(dump_map_config(m.config));
  out << YAML::Key << "report" << YAML::Value;
  emit_report(out, m.report);
  out << YAML::EndMap;
  if (!out.good()) throw std::logic_error("agronav.yaml: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

// Reads agronav.yaml into *m and returns its format_version.
int parse_agronav_yaml(const std::string& path, OrchardMap* m) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("not valid YAML: ") + e.what());
  }
  if (!doc.IsMap() || !doc["format"] || doc["format"].Scalar() != "agronav-map") {
    throw std::invalid_argument("not an agronav map file (no 'format: agronav-map')");
  }
  const int version = doc["format_version"] ? doc["format_version"].as<int>() : -1;
  if (version < 1 || version > kMapFormatVersion) {
    throw std::invalid_argument("format_version " + std::to_string(version) +
                                " is not supported (this agronav reads 1.." +
                                std::to_string(kMapFormatVersion) + ")");
  }
  m->config = detail::parse_map_config_yaml(doc, path);  // the document read above, once
  if (const YAML::Node g = doc["geo_origin"]) {
    GeoOrigin o;
    try {
      o = {g["lon_deg"].as<double>(), g["lat_deg"].as<double>()};
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(
          std::string("geo_origin must hold the numbers lon_deg and lat_deg (") + e.what() + ")");
    }
    validate_geo_origin(o, "geo_origin");
    m->geo_origin = o;
  }
  try {
    const YAML::Node r = doc["report"];
    BuildReport& rep = m->report;
    if (r) {
      rep.input_kind = r["input_kind"].as<std::string>(rep.input_kind);
      rep.input_points = r["input_points"].as<std::size_t>(0);
      rep.dropped_points = r["dropped_points"].as<std::size_t>(0);
      rep.trunks = r["trunks"].as<std::size_t>(0);
      rep.trunk_clusters = r["trunk_clusters"].as<std::size_t>(0);
      rep.trunk_rejected = r["trunk_rejected"].as<std::size_t>(0);
      rep.rows = r["rows"].as<std::size_t>(0);
      rep.corridors = r["corridors"].as<std::size_t>(0);
      rep.nodes = r["nodes"].as<std::size_t>(0);
      rep.edges = r["edges"].as<std::size_t>(0);
      rep.components = r["components"].as<std::size_t>(0);
      if (r["component_sizes"]) {
        rep.component_sizes = r["component_sizes"].as<std::vector<std::size_t>>();
      }
      rep.side_lanes = r["side_lanes"].as<std::size_t>(0);
      rep.connectors = r["connectors"].as<std::size_t>(0);
      rep.connector_length_m = r["connector_length_m"].as<double>(0.0);
      rep.connector_unknown_m = r["connector_unknown_m"].as<double>(0.0);
      parse_report_quality(r, &rep);
      rep.total_ms = r["total_ms"].as<double>(0.0);
      if (r["stage_ms"]) {
        if (!r["stage_ms"].IsSequence()) {
          throw std::invalid_argument("malformed report: stage_ms must be a list of [stage, ms]");
        }
        for (const auto& st : r["stage_ms"]) {
          if (!st.IsSequence() || st.size() != 2) {
            throw std::invalid_argument("malformed report: stage_ms must be a list of [stage, ms]");
          }
          rep.stage_ms.emplace_back(st[0].as<std::string>(), st[1].as<double>());
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("malformed report: ") + e.what());
  }
  return version;
}

// map.yaml and agronav.yaml describe one map: the grid's resolution is the config's, and the graph
// lies on the grid (its nodes within the grid's extent, grown by what corridors may reach past
// the data).
void check_agreement(const OrchardMap& m) {
  const GridGeometry& g = m.occupancy.geometry;
  const double res = m.config.grid.resolution_m;
  if (!(std::abs(g.resolution_m - res) <= 1e-9 * res)) {
    throw std::invalid_argument("resolution " + format_double(g.resolution_m) +
                                " differs from agronav.yaml's grid.resolution_m " +
                                format_double(res));
  }
  const double grow = m.config.grid.margin_m + m.config.graph.omega_margin_m +
                      m.config.graph.max_separation_m + m.config.graph.d_node_m;
  const Eigen::Vector2d lo(g.origin_x_m - grow, g.origin_y_m - grow);
  const Eigen::Vector2d hi(g.origin_x_m + g.width * g.resolution_m + grow,
                           g.origin_y_m + g.height * g.resolution_m + grow);
  for (const Eigen::Vector2d& p : m.graph.nodes) {
    if (!(p.x() >= lo.x() && p.y() >= lo.y() && p.x() <= hi.x() && p.y() <= hi.y())) {
      throw std::invalid_argument("the grid (origin " + format_double(g.origin_x_m) + ", " +
                                  format_double(g.origin_y_m) + ", " + std::to_string(g.width) +
                                  " x " + std::to_string(g.height) + " cells) does not hold " +
                                  "graph.geojson's node at (" + format_double(p.x()) + ", " +
                                  format_double(p.y()) + ")");
    }
  }
}

// ---- atomic replacement -----------------------------------------------------------------------
//
// A new map is written to the hidden sibling `.NAME.tmp-<random>`. A first save renames it to
// NAME. A replacement swaps it with NAME in one renameat2(RENAME_EXCHANGE) and then removes the
// old map (now under the temporary name): a kill at any point leaves the old or the new map at
// NAME. Where the file system cannot exchange, the old map is renamed to `.NAME.old-<random>` just
// before the new one takes its place; a kill between those two renames is repaired by the next
// save_map or load_map, which rename the old map back. Every save removes the temporaries that
// killed saves left behind (one writer per map directory at a time).

constexpr const char* kTmpTag = ".tmp-";
constexpr const char* kOldTag = ".old-";

fs::path sibling(const fs::path& target, const char* tag) {
  return target.parent_path() / ("." + target.filename().string() + tag + random_suffix());
}

// Siblings of `target` named `.NAME<tag>*`.
std::vector<fs::path> siblings(const fs::path& target, const char* tag) {
  const std::string prefix = "." + target.filename().string() + tag;
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end;
       it.increment(ec)) {
    if (it->path().filename().string().rfind(prefix, 0) == 0) out.push_back(it->path());
  }
  return out;
}

// A map directory missing after a kill between the two renames of the fallback: its old map is
// renamed back.
void recover_map_dir(const fs::path& target) {
  std::error_code ec;
  if (fs::symlink_status(target, ec).type() != fs::file_type::not_found) return;
  for (const fs::path& old : siblings(target, kOldTag)) {
    if (fs::is_regular_file(old / kAgronavYaml, ec)) {
      fs::rename(old, target, ec);
      if (!ec) return;
    }
  }
}

void remove_stale_temporaries(const fs::path& target) {
  std::error_code ec;
  for (const char* tag : {kTmpTag, kOldTag}) {
    for (const fs::path& p : siblings(target, tag)) fs::remove_all(p, ec);
  }
}

void replace_dir(const fs::path& target, const fs::path& tmp) {
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    std::error_code ec;
    fs::remove_all(tmp, ec);  // the old map; a leftover is removed by the next save
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) {
    throw std::runtime_error("cannot swap '" + tmp.string() + "' into place: " +
                             std::strerror(errno));
  }
  const fs::path old = sibling(target, kOldTag);
  fs::rename(target, old);
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::rename(old, target, ec);
    throw std::runtime_error("cannot rename '" + tmp.string() + "' into place");
  }
  fs::remove_all(old, ec);
}

// The files of a map directory, written into `tmp`, each reported to `progress` as it is done.
void write_map_files(const OrchardMap& map, const fs::path& tmp, const ProgressCallback& progress) {
  if (map.geo_origin) validate_geo_origin(*map.geo_origin, "geo_origin");
  if (!(map.cost.geometry == map.occupancy.geometry)) {
    throw std::invalid_argument("the cost map's geometry differs from the occupancy grid's");
  }
  const GraphConfig& gc = map.config.graph;
  const TopoGraph route = route_server_graph(map.graph, gc.route_spacing_m);
  const RouteGraphMetadata meta{gc.route_headland_speed_limit, gc.route_headland_penalty};
  const GeoJsonFrame metres{map.geo_origin, false};
  const GeoJsonFrame wgs84{map.geo_origin, true};
  std::vector<std::pair<const char*, std::function<void(const fs::path&)>>> files = {
      {kOccupancyYaml, [&](const fs::path& p) { write_nav2_map(p.string(), map.occupancy); }},
      {kCostImage, [&](const fs::path& p) { write_cost_image(p.string(), map.cost); }},
      {kCostYaml,
       [&](const fs::path& p) { write_cost_yaml(p.string(), kCostImage, map.cost.geometry); }},
      {kTrunksCsv, [&](const fs::path& p) { write_text(p, trunks_csv(map.trunks)); }},
      {kRowsGeojson, [&](const fs::path& p) { write_rows_geojson(p.string(), map.rows, metres); }},
      {kPlanningGraphGeojson,
       [&](const fs::path& p) { write_route_graph_geojson(p.string(), map.graph, {}, metres); }},
      {kGraphGeojson,
       [&](const fs::path& p) { write_route_graph_geojson(p.string(), route, meta, metres); }},
  };
  if (map.geo_origin) {  // copies for GIS tools; the dense planning graph stays in metres only
    files.push_back(
        {kRowsWgs84, [&](const fs::path& p) { write_rows_geojson(p.string(), map.rows, wgs84); }});
    files.push_back({kGraphWgs84, [&](const fs::path& p) {
                       write_route_graph_geojson(p.string(), route, meta, wgs84);
                     }});
  }
  // last: it marks a complete map
  files.push_back({kAgronavYaml, [&](const fs::path& p) { write_text(p, agronav_yaml(map, route)); }});
  auto bytes_in = [&] {  // map.yaml brings map.pgm: count what each step adds
    std::uintmax_t n = 0;
    std::error_code ec;
    for (const auto& f : fs::directory_iterator(tmp, ec)) n += f.file_size(ec);
    return n;
  };
  const int total = static_cast<int>(files.size());
  std::uintmax_t before = 0;
  for (int i = 0; i < total; ++i) {
    const auto& [name, write] = files[static_cast<std::size_t>(i)];
    const auto t0 = Clock::now();
    write(tmp / name);
    if (!progress) continue;
    const double s = ms_since(t0) / 1e3;
    const std::uintmax_t after = bytes_in();
    char size[32];
    std::snprintf(size, sizeof size, "%.2f MB", static_cast<double>(after - before) / 1e6);
    before = after;
    progress({name, i + 1, total, size, s});
  }
}

}  // namespace

// ---- builds ------------------------------------------------------------------------------------

OrchardMap build_map(const PointCloud& cloud, const MapConfig& config,
                     const ProgressCallback& progress) {
  validate_map_config(config);
  const auto t0 = Clock::now();
  if (all_finite(cloud.data(), cloud.rows())) {
    return build_from_finite(cloud, cloud.rows(), 0, ms_since(t0), config, progress);
  }
  std::size_t dropped = 0;
  const PointCloud finite = finite_points(cloud.data(), cloud.rows(), &dropped);
  return build_from_finite(finite, cloud.rows(), dropped, ms_since(t0), config, progress);
}

OrchardMap build_map_from_trees(const std::vector<Trunk>& trees, const MapConfig& config,
                                const ProgressCallback& progress) {
  validate_map_config(config);
  OrchardMap m;
  m.config = config;
  m.report.input_kind = "trees";
  m.report.input_points = trees.size();
  StageRunner s(&m.report, progress, 5);
  if (trees.empty()) throw std::invalid_argument("trees: the tree list is empty");
  m.trunks = trees;
  rows_and_graph(&m, &s);
  rasterized_grids(&m, &s);
  finish(&m, &s);
  return m;
}

OrchardMap build_map_from_rows(const std::vector<TreeRow>& rows, const MapConfig& config,
                               const ProgressCallback& progress) {
  validate_map_config(config);
  OrchardMap m;
  m.config = config;
  m.report.input_kind = "lines";
  m.report.input_points = rows.size();
  StageRunner s(&m.report, progress, 4);
  if (rows.empty()) throw std::invalid_argument("tree lines: the list of tree lines is empty");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].line.size() < 2) {
      throw std::invalid_argument("tree lines: line " + std::to_string(i) +
                                  " has fewer than two points");
    }
  }
  m.rows = rows;
  for (TreeRow& r : m.rows) r.trunk_ids.clear();  // no trunks exist in this map
  m.graph = s.run(
      "graph", "graph", [&] { return build_graph(m.rows, m.config.graph); }, graph_message);
  rasterized_grids(&m, &s);
  finish(&m, &s);
  return m;
}

OrchardMap build_map_from_occupancy(const OccupancyGrid& occupancy, const MapConfig& config,
                                    const ProgressCallback& progress) {
  validate_map_config(config);
  OrchardMap m;
  m.config = config;
  // The map's grid is the given one: its resolution is the one the map directory records.
  m.config.grid.resolution_m = occupancy.geometry.resolution_m;
  validate_map_config(m.config, "the occupancy grid's resolution");
  m.report.input_kind = "nav2";
  m.report.input_points = occupancy.data.size();
  StageRunner s(&m.report, progress, 5);
  if (occupancy.geometry.size() == 0 || occupancy.data.size() != occupancy.geometry.size()) {
    throw std::invalid_argument("occupancy map: the grid is empty or inconsistent");
  }
  m.trunks = s.run(
      "trunks", "pole extraction", [&] { return extract_poles(occupancy, config.poles); },
      trunks_message);
  rows_and_graph(&m, &s);
  m.occupancy = occupancy;
  m.cost = s.run(
      "cost", "cost map", [&] { return build_costmap(m.occupancy, config.grid.d_max_m); },
      cost_message);
  finish(&m, &s);
  return m;
}

OrchardMap build_map_from_tmap(const TopologicalMap& tmap, const MapConfig& config,
                               const OccupancyGrid* occupancy) {
  validate_map_config(config);
  OrchardMap m;
  m.config = config;
  if (occupancy) {
    if (occupancy->geometry.size() == 0 || occupancy->data.size() != occupancy->geometry.size()) {
      throw std::invalid_argument("occupancy map: the grid is empty or inconsistent");
    }
    m.config.grid.resolution_m = occupancy->geometry.resolution_m;
    validate_map_config(m.config, "the occupancy grid's resolution");
  }
  m.report.input_kind = "tmap";
  m.report.input_points = tmap.nodes.size();
  StageRunner s(&m.report, {}, 3);
  m.graph = s.run(
      "graph", "graph", [&] { return tmap_to_graph(tmap); }, graph_message);
  if (occupancy) {
    m.occupancy = *occupancy;
    m.cost = s.run(
        "cost", "cost map", [&] { return build_costmap(m.occupancy, config.grid.d_max_m); },
        cost_message);
  } else {
    rasterized_grids(&m, &s);
  }
  fill_counts(&m);
  s.done();
  return m;
}

// ---- map directory -----------------------------------------------------------------------------

void save_map(const OrchardMap& map, const std::string& dir, const ProgressCallback& progress) {
  if (dir.empty()) throw std::invalid_argument("map directory: the path is empty");
  fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // a trailing slash
  const fs::path parent = target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw std::invalid_argument("map directory '" + dir + "': its parent '" + parent.string() +
                                "' is not an existing directory");
  }
  recover_map_dir(target);
  const bool replace = fs::exists(target, ec);
  if (replace) {
    if (!fs::is_directory(target, ec)) {
      throw std::invalid_argument("map directory '" + dir + "' exists and is not a directory");
    }
    if (!fs::is_empty(target, ec) && !fs::exists(target / kAgronavYaml, ec)) {
      throw std::invalid_argument("map directory '" + dir +
                                  "' exists and is not an agronav map directory (no " +
                                  kAgronavYaml + "); refusing to replace it");
    }
  }
  remove_stale_temporaries(target);
  const fs::path tmp = sibling(target, kTmpTag);
  if (!fs::create_directory(tmp, ec)) {
    throw std::runtime_error("map directory '" + dir + "': cannot create '" + tmp.string() +
                             "': " + ec.message());
  }
  try {
    write_map_files(map, tmp, progress);
    if (replace) {
      replace_dir(target, tmp);
    } else {
      fs::rename(tmp, target);
    }
  } catch (const std::invalid_argument& e) {
    fs::remove_all(tmp, ec);
    throw std::invalid_argument("map directory '" + dir + "': " + e.what());
  } catch (const std::runtime_error& e) {
    fs::remove_all(tmp, ec);
    throw std::runtime_error("map directory '" + dir + "': " + e.what());
  } catch (...) {  // the progress callback's own (a Python exception): as it is
    fs::remove_all(tmp, ec);
    throw;
  }
}

OrchardMap load_map(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  if (!dir.empty()) recover_map_dir(fs::absolute(d, ec).lexically_normal());
  if (!fs::is_directory(d, ec)) {
    throw std::invalid_argument("map directory '" + dir + "': no such directory");
  }
  for (const char* f :
       {kAgronavYaml, kOccupancyYaml, kCostImage, kTrunksCsv, kRowsGeojson, kGraphGeojson}) {
    if (!fs::is_regular_file(d / f, ec)) {
      throw std::invalid_argument("map directory '" + dir + "': missing file '" + f + "'");
    }
  }
  OrchardMap m;
  auto step = [&](const char* file, auto&& f) {
    try {
      f((d / file).string());
    } catch (const std::exception& e) {
      throw std::invalid_argument("map directory '" + dir + "': file '" + file + "': " + e.what());
    }
  };
  int version = 0;
  step(kAgronavYaml, [&](const std::string& p) { version = parse_agronav_yaml(p, &m); });
  step(kOccupancyYaml, [&](const std::string& p) { m.occupancy = read_nav2_map(p); });
  step(kCostImage,
       [&](const std::string& p) { m.cost = read_cost_image(p, m.occupancy.geometry); });
  step(kTrunksCsv, [&](const std::string& p) { m.trunks = parse_trunks_csv(read_text(p)); });
  step(kRowsGeojson, [&](const std::string& p) { m.rows = read_rows_geojson(p); });
  // Format 1 kept the planning graph in graph.geojson; from format 2 that file is the Route Server
  // graph (read here only to check it) and the planning graph has a file of its own.
  if (version >= 2) {
    if (!fs::is_regular_file(d / kPlanningGraphGeojson, ec)) {
      throw std::invalid_argument("map directory '" + dir + "': missing file '" +
                                  kPlanningGraphGeojson + "'");
    }
    step(kGraphGeojson, [&](const std::string& p) { read_route_graph_geojson(p); });
    step(kPlanningGraphGeojson,
         [&](const std::string& p) { m.graph = read_route_graph_geojson(p); });
  } else {
    step(kGraphGeojson, [&](const std::string& p) { m.graph = read_route_graph_geojson(p); });
  }
  step(kOccupancyYaml, [&](const std::string&) { check_agreement(m); });
  for (const TreeRow& r : m.rows) {
    for (int id : r.trunk_ids) {
      if (id < 0 || static_cast<std::size_t>(id) >= m.trunks.size()) {
        throw std::invalid_argument("map directory '" + dir + "': file '" + kRowsGeojson +
                                    "': a row names trunk " + std::to_string(id) + ", but " +
                                    kTrunksCsv + " holds " + std::to_string(m.trunks.size()));
      }
    }
  }
  return m;
}

std::string report_to_json(const BuildReport& r) {
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [name, ms] : r.stage_ms) stages[name] = ms;
  nlohmann::ordered_json rejections = nlohmann::ordered_json::object();
  for (const auto& [filter, n] : r.trunk_rejections) rejections[filter] = n;
  const nlohmann::ordered_json j = {{"input_kind", r.input_kind},
                                    {"input_points", r.input_points},
                                    {"dropped_points", r.dropped_points},
                                    {"trunks", r.trunks},
                                    {"trunk_clusters", r.trunk_clusters},
                                    {"trunk_rejected", r.trunk_rejected},
                                    {"rows", r.rows},
                                    {"corridors", r.corridors},
                                    {"nodes", r.nodes},
                                    {"edges", r.edges},
                                    {"components", r.components},
                                    {"component_sizes", r.component_sizes},
                                    {"side_lanes", r.side_lanes},
                                    {"connectors", r.connectors},
                                    {"connector_length_m", r.connector_length_m},
                                    {"connector_unknown_m", r.connector_unknown_m},
                                    {"trunk_rejections", rejections},
                                    {"cropped_points", r.cropped_points},
                                    {"cloud_extent_m", r.cloud_extent_m},
                                    {"grid_extent_m", r.grid_extent_m},
                                    {"ground_spacing_m", r.ground_spacing_m},
                                    {"seen_radius_m", r.seen_radius_m},
                                    {"holes_filled", r.holes_filled},
                                    {"unknown_inside", r.unknown_inside},
                                    {"warnings", r.warnings},
                                    {"stage_ms", stages},
                                    {"total_ms", r.total_ms}};
  return j.dump();
}

}  // namespace agronav
