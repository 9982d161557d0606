// SPDX-License-Identifier: Apache-2.0
// The map pipeline, its bad inputs, the map directory (round trip and atomicity) and the config
// YAML.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/mapping/connectors.hpp"
#include "agronav/mapping/inputs.hpp"
#include "agronav/core/io.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/eval/synthetic.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;
using test::invalid_argument_message;
using test::ScratchDir;

#define EXPECT_MESSAGE_HAS(msg, part) \
  EXPECT_NE((msg).find(part), std::string::npos) << "message: '" << (msg) << "'"

// A hand-made orchard cloud: flat ground every 10 cm and trunks as point cylinders (radius
// 0.1 m, 0 .. 1.6 m) in `rows` rows along +x (spacing 4 m, trees every 2.5 m).
PointCloud cylinder_orchard(int rows, int trees, std::vector<Eigen::Vector2d>* centres = nullptr) {
  std::vector<Eigen::Vector3f> pts;
  const double x_len = (trees - 1) * 2.5, y_len = (rows - 1) * 4.0;
  for (double x = -4.0; x <= x_len + 4.0; x += 0.1) {
    for (double y = -4.0; y <= y_len + 4.0; y += 0.1) {
      pts.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
    }
  }
  for (int r = 0; r < rows; ++r) {
    for (int t = 0; t < trees; ++t) {
      const Eigen::Vector2d c(t * 2.5, r * 4.0);
      if (centres) centres->push_back(c);
      for (int k = 0; k < 24; ++k) {
        const double a = 2.0 * M_PI * k / 24.0;
        for (double z = 0.05; z < 1.6; z += 0.04) {
          pts.emplace_back(static_cast<float>(c.x() + 0.1 * std::cos(a)),
                           static_cast<float>(c.y() + 0.1 * std::sin(a)), static_cast<float>(z));
        }
      }
    }
  }
  PointCloud cloud(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) cloud.row(static_cast<Eigen::Index>(i)) = pts[i];
  return cloud;
}

// A map built by hand: a drawn occupancy, its cost, trunks, rows and a two-corridor graph.
OrchardMap hand_made_map() {
  OrchardMap m;
  m.config.grid.d_max_m = 0.8;
  m.config.graph.d_node_m = 1.7;
  m.config.graph.driving_region = {{-1.0, -1.0}, {12.0, -1.0}, {12.0, 9.0}};
  GridGeometry g;
  g.width = 230;
  g.height = 170;
  g.resolution_m = 0.05;
  g.origin_x_m = -1.55;
  g.origin_y_m = -2.05;
  m.occupancy = OccupancyGrid(g, occupancy::kFree);
  std::mt19937 rng(7);
  auto random_cell = [&] {  // braces: the two draws in order with every compiler
    return Eigen::Vector2i{static_cast<int>(rng() % 230), static_cast<int>(rng() % 170)};
  };
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2i a = random_cell();
    m.occupancy.at(a.x(), a.y()) = occupancy::kOccupied;
    const Eigen::Vector2i b = random_cell();
    m.occupancy.at(b.x(), b.y()) = occupancy::kUnknown;
  }
  m.cost = build_costmap(m.occupancy, m.config.grid.d_max_m);
  for (int r = 0; r < 3; ++r) {
    for (int t = 0; t < 5; ++t) {
      Trunk tr;
      tr.center_m = {t * 2.5 + 0.1 / 3.0 + r * 1e-7, r * 4.0 + std::sqrt(2.0) * 1e-3};
      tr.radius_m = 0.08 + t / 300.0;
      tr.points = 10 + 3 * t + r;
      m.trunks.push_back(tr);
    }
  }
  for (int r = 0; r < 3; ++r) {
    TreeRow row;
    row.line = {{0.0 + 1.0 / 7.0, r * 4.0}, {5.0, r * 4.0 + 0.01}, {10.0, r * 4.0 + 1.0 / 3.0}};
    for (int t = 0; t < 5; ++t) row.trunk_ids.push_back(r * 5 + t);
    m.rows.push_back(row);
  }
  TopoGraph& gr = m.graph;
  for (int c = 0; c < 2; ++c) {
    Corridor cor;
    cor.row_a = c;
    cor.row_b = c + 1;
    cor.spacing_m = 4.0 + c / 3.0;
    cor.centerline = {{-2.0, 2.0 + 4.0 * c}, {12.0 + 1.0 / 3.0, 2.0 + 4.0 * c}};
    for (int k = 0; k < 6; ++k) {
      gr.nodes.emplace_back(-2.0 + k * 2.8 + 1.0 / 9.0, 2.0 + 4.0 * c);
      gr.node_corridor.push_back(c);
      cor.nodes.push_back(static_cast<int>(gr.nodes.size()) - 1);
      if (k > 0) {
        gr.edges.push_back({cor.nodes[k - 1], cor.nodes[k], 2.8, false});
      }
    }
    gr.corridors.push_back(cor);
  }
  gr.nodes.emplace_back(-2.0 + 1.0 / 9.0, 4.0);  // a lateral node between the corridors
  gr.node_corridor.push_back(-1);
  const int mid = static_cast<int>(gr.nodes.size()) - 1;
  gr.edges.push_back({0, mid, 2.0, true});
  gr.edges.push_back({mid, 6, 2.0, true});
  m.report.input_kind = "cloud";
  m.report.input_points = 123456;
  m.report.dropped_points = 7;
  m.report.trunks = m.trunks.size();
  m.report.rows = 3;
  m.report.corridors = 2;
  m.report.nodes = gr.nodes.size();
  m.report.edges = gr.edges.size();
  m.report.components = 1;
  m.report.component_sizes = {gr.nodes.size()};
  m.report.stage_ms = {{"ground", 1.5}, {"trunks", 20.25}};
  m.report.total_ms = 21.75;
  return m;
}

// Names of the entries of a directory.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// ---- config YAML -------------------------------------------------------------------------------

TEST(MapConfigYaml, DumpThenLoadIsIdentity) {
  const MapConfig defaults;
  const std::string text = dump_map_config(defaults);
  const MapConfig back = parse_map_config(text, "dump");
  EXPECT_EQ(dump_map_config(back), text);
  EXPECT_EQ(back.grid.resolution_m, defaults.grid.resolution_m);
  EXPECT_EQ(back.trunks.ground.cell_m, defaults.trunks.ground.cell_m);
  EXPECT_EQ(back.graph.d_node_m, defaults.graph.d_node_m);
  EXPECT_EQ(back.rows.min_trunks, defaults.rows.min_trunks);

  MapConfig odd;  // values that print badly with few digits survive exactly
  odd.grid.resolution_m = 0.1 / 3.0;
  odd.trunks.band_min_m = 1e-7;
  odd.trunks.max_cluster_points = 123457;
  odd.graph.tau_row_m = 4.000000000000001;
  odd.graph.driving_region = {{0.1, 0.2}, {1.0 / 3.0, -5.5}, {7.0, 8.0}};
  odd.poles.max_radius_m = 0.45;
  const MapConfig odd_back = parse_map_config(dump_map_config(odd), "odd");
  EXPECT_EQ(odd_back.grid.resolution_m, odd.grid.resolution_m);
  EXPECT_EQ(odd_back.trunks.band_min_m, odd.trunks.band_min_m);
  EXPECT_EQ(odd_back.trunks.max_cluster_points, 123457);
  EXPECT_EQ(odd_back.graph.tau_row_m, odd.graph.tau_row_m);
  ASSERT_EQ(odd_back.graph.driving_region.size(), 3u);
  EXPECT_EQ(odd_back.graph.driving_region[1], odd.graph.driving_region[1]);
  EXPECT_EQ(odd_back.poles.max_radius_m, 0.45);
  EXPECT_EQ(dump_map_config(odd_back), dump_map_config(odd));
}

TEST(MapConfigYaml, EveryKeySetsItsOwnMember) {
  // Each key, set alone to a new value, changes exactly its own line of the dump.
  const std::string defaults = dump_map_config(MapConfig{});
  std::vector<std::string> lines;
  std::istringstream in(defaults);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string section;
  int keys = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.empty() || l[0] == '#') continue;
    if (l[0] != ' ') {
      section = l.substr(0, l.size() - 1);
      continue;
    }
    const std::size_t colon = l.find(':');
    const std::string key = l.substr(2, colon - 2), value = l.substr(colon + 2);
    const std::string changed = value == "[]" ? "[[1.5, 2.5], [3.5, 4.5], [5.5, 0.5]]"
                                : value.find('.') == std::string::npos
                                    ? std::to_string(std::stoi(value) + 7)
                                    : std::to_string(std::stod(value) + 0.125);
    const std::string dump =
        dump_map_config(parse_map_config(section + ":\n  " + key + ": " + changed + "\n", key));
    std::istringstream out(dump);
    std::size_t k = 0, differing = 0;
    for (std::string o; std::getline(out, o); ++k) {
      ASSERT_LT(k, lines.size());
      if (o != lines[k]) {
        ++differing;
        EXPECT_EQ(k, i) << section << "." << key << " changed line '" << o << "'";
      }
    }
    EXPECT_EQ(differing, 1u) << section << "." << key;
    ++keys;
  }
  EXPECT_GE(keys, 50);
}

TEST(MapConfigYaml, PartialFilesKeepTheDefaults) {
  ScratchDir dir;
  std::ofstream(dir / "c.yaml") << "grid:\n  resolution_m: 0.1\ngraph:\n  d_node_m: 3\n";
  const MapConfig c = load_map_config(dir / "c.yaml");
  EXPECT_EQ(c.grid.resolution_m, 0.1);
  EXPECT_EQ(c.graph.d_node_m, 3.0);
  EXPECT_EQ(c.grid.d_max_m, MapConfig{}.grid.d_max_m);
  EXPECT_EQ(c.trunks.band_min_m, MapConfig{}.trunks.band_min_m);
  std::ofstream(dir / "empty.yaml") << "";
  EXPECT_EQ(dump_map_config(load_map_config(dir / "empty.yaml")), dump_map_config(MapConfig{}));
}

TEST(MapConfigYaml, UnknownKeysAreNamedWithTheFile) {
  ScratchDir dir;
  const std::string path = dir / "x.yaml";
  std::ofstream(path) << "graph:\n  d_nod: 2.0\n";
  const std::string msg = invalid_argument_message([&] { load_map_config(path); });
  EXPECT_MESSAGE_HAS(msg, "'graph.d_nod'");
  EXPECT_MESSAGE_HAS(msg, path);
  EXPECT_MESSAGE_HAS(msg, "did you mean 'graph.d_node_m'");

  std::ofstream(path) << "gird:\n  resolution_m: 0.1\n";
  const std::string sec = invalid_argument_message([&] { load_map_config(path); });
  EXPECT_MESSAGE_HAS(sec, "unknown key 'gird'");
  EXPECT_MESSAGE_HAS(sec, "did you mean 'grid'");

  std::ofstream(path) << "grid:\n  colour: red\n";
  EXPECT_MESSAGE_HAS(invalid_argument_message([&] { load_map_config(path); }), "'grid.colour'");
}

TEST(MapConfigYaml, ValuesOutsideTheirRangeAreNamed) {
  const std::pair<const char*, const char*> cases[] = {
      {"graph:\n  l_max_m: 1e-6\n", "'graph.l_max_m' must lie in [0.01, 1000"},
      {"graph:\n  omega_margin_m: 1e6\n", "'graph.omega_margin_m'"},
      {"graph:\n  d_node_m: -1\n", "'graph.d_node_m'"},
      {"grid:\n  resolution_m: .nan\n", "'grid.resolution_m'"},
      {"grid:\n  margin_m: .inf\n", "'grid.margin_m'"},
      {"trunks:\n  band_min_m: 2.0\n", "'trunks.band_min_m' (2.0) must be below"},
      {"graph:\n  driving_region: [[1e300, 0], [1, 2], [3, 4]]\n", "'graph.driving_region'"},
  };
  for (const auto& c : cases) {
    const std::string text = c.first;  // captured below: not a structured binding
    const std::string msg = invalid_argument_message([&] { parse_map_config(text, "r.yaml"); });
    EXPECT_MESSAGE_HAS(msg, "r.yaml");
    EXPECT_MESSAGE_HAS(msg, c.second);
  }
  MapConfig bad;
  bad.graph.l_max_m = 1e-6;
  EXPECT_MESSAGE_HAS(invalid_argument_message([&] {
                       build_map_from_trees(hand_made_map().trunks, bad);
                     }),
                     "'graph.l_max_m'");
}

TEST(MapConfigYaml, WrongTypesAreNamed) {
  const std::string num =
      invalid_argument_message([] { parse_map_config("grid:\n  resolution_m: fine\n", "a.yaml"); });
  EXPECT_MESSAGE_HAS(num, "'grid.resolution_m'");
  EXPECT_MESSAGE_HAS(num, "number");
  EXPECT_MESSAGE_HAS(num, "'fine'");
  EXPECT_MESSAGE_HAS(num, "a.yaml");
  const std::string integer =
      invalid_argument_message([] { parse_map_config("rows:\n  min_trunks: 2.5\n", "b.yaml"); });
  EXPECT_MESSAGE_HAS(integer, "'rows.min_trunks'");
  EXPECT_MESSAGE_HAS(integer, "integer");
  const std::string list = invalid_argument_message(
      [] { parse_map_config("graph:\n  driving_region: [[1, 2], [3]]\n", "c.yaml"); });
  EXPECT_MESSAGE_HAS(list, "'graph.driving_region'");
  const std::string section =
      invalid_argument_message([] { parse_map_config("grid: 3\n", "d.yaml"); });
  EXPECT_MESSAGE_HAS(section, "section 'grid'");
  EXPECT_MESSAGE_HAS(invalid_argument_message([] { parse_map_config("grid: [\n", "e.yaml"); }),
                     "e.yaml");
  EXPECT_MESSAGE_HAS(invalid_argument_message([] { load_map_config("/nonexistent/c.yaml"); }),
                     "/nonexistent/c.yaml");
}

// ---- map directory -----------------------------------------------------------------------------

void expect_maps_equal(const OrchardMap& a, const OrchardMap& b) {
  EXPECT_EQ(a.occupancy.geometry, b.occupancy.geometry);
  EXPECT_EQ(a.occupancy.data, b.occupancy.data);
  EXPECT_EQ(a.cost.geometry, b.cost.geometry);
  EXPECT_EQ(a.cost.data, b.cost.data);
  ASSERT_EQ(a.trunks.size(), b.trunks.size());
  for (std::size_t i = 0; i < a.trunks.size(); ++i) {
    EXPECT_EQ(a.trunks[i].center_m, b.trunks[i].center_m) << "trunk " << i;
    EXPECT_EQ(a.trunks[i].radius_m, b.trunks[i].radius_m) << "trunk " << i;
    EXPECT_EQ(a.trunks[i].points, b.trunks[i].points) << "trunk " << i;
  }
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_EQ(a.rows[i].line.size(), b.rows[i].line.size());
    for (std::size_t k = 0; k < a.rows[i].line.size(); ++k) {
      EXPECT_NEAR((a.rows[i].line[k] - b.rows[i].line[k]).norm(), 0.0, 1e-9);
    }
    EXPECT_EQ(a.rows[i].trunk_ids, b.rows[i].trunk_ids);
  }
  const TopoGraph &ga = a.graph, &gb = b.graph;
  ASSERT_EQ(ga.nodes.size(), gb.nodes.size());
  for (std::size_t i = 0; i < ga.nodes.size(); ++i) {
    EXPECT_NEAR((ga.nodes[i] - gb.nodes[i]).norm(), 0.0, 1e-5) << "node " << i;
  }
  EXPECT_EQ(ga.node_corridor, gb.node_corridor);
  ASSERT_EQ(ga.edges.size(), gb.edges.size());
  for (std::size_t i = 0; i < ga.edges.size(); ++i) {
    const bool same = ga.edges[i].a == gb.edges[i].a && ga.edges[i].b == gb.edges[i].b;
    const bool flipped = ga.edges[i].a == gb.edges[i].b && ga.edges[i].b == gb.edges[i].a;
    EXPECT_TRUE(same || flipped) << "edge " << i;
    EXPECT_NEAR(ga.edges[i].length_m, gb.edges[i].length_m, 1e-5) << "edge " << i;
    EXPECT_EQ(ga.edges[i].lateral, gb.edges[i].lateral) << "edge " << i;
  }
  ASSERT_EQ(ga.corridors.size(), gb.corridors.size());
  for (std::size_t i = 0; i < ga.corridors.size(); ++i) {
    EXPECT_EQ(ga.corridors[i].row_a, gb.corridors[i].row_a);
    EXPECT_EQ(ga.corridors[i].row_b, gb.corridors[i].row_b);
    EXPECT_EQ(ga.corridors[i].spacing_m, gb.corridors[i].spacing_m);
    EXPECT_EQ(ga.corridors[i].centerline, gb.corridors[i].centerline);
    EXPECT_EQ(ga.corridors[i].nodes, gb.corridors[i].nodes);
  }
  EXPECT_EQ(dump_map_config(a.config), dump_map_config(b.config));
  EXPECT_EQ(a.report.input_points, b.report.input_points);
  EXPECT_EQ(a.report.dropped_points, b.report.dropped_points);
  EXPECT_EQ(a.report.components, b.report.components);
  EXPECT_EQ(a.report.component_sizes, b.report.component_sizes);
  EXPECT_EQ(a.report.stage_ms, b.report.stage_ms);
}

TEST(MapDirectory, SaveThenLoadGivesTheSameMap) {
  ScratchDir dir;
  const OrchardMap m = hand_made_map();
  const std::string out = dir / "orchard";
  save_map(m, out);
  EXPECT_EQ(entries(out),
            (std::vector<std::string>{"agronav.yaml", "costmap.pgm", "costmap.yaml",
                                      "graph.geojson", "map.pgm", "map.yaml",
                                      "planning_graph.geojson", "rows.geojson", "trunks.csv"}));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"orchard"});  // no temporaries left
  const OrchardMap back = load_map(out);
  expect_maps_equal(m, back);

  // The occupancy is a plain Nav2 map, and trunks.csv has the documented header.
  EXPECT_EQ(read_nav2_map(out).data, m.occupancy.data);
  std::ifstream csv(dir / "orchard/trunks.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "x,y,radius,points");
  std::ifstream yaml(dir / "orchard/agronav.yaml");
  const std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
  EXPECT_MESSAGE_HAS(text, "format_version: 2");
  EXPECT_MESSAGE_HAS(text, "planning_graph: planning_graph.geojson");
  // graph.geojson is the Route Server graph, listed with its components in agronav.yaml.
  const TopoGraph route = route_server_graph(m.graph, m.config.graph.route_spacing_m);
  EXPECT_TRUE(read_route_graph_geojson(dir / "orchard/graph.geojson") == route);
  ASSERT_EQ(route.components().size(), 1u);
  ASSERT_EQ(m.graph.corridors.size(), 2u);
  const std::string listed = text.substr(text.find("route_graph:"));
  EXPECT_MESSAGE_HAS(listed, "nodes: " + std::to_string(route.nodes.size()));
  EXPECT_MESSAGE_HAS(listed, "edges: " + std::to_string(route.edges.size()));
  EXPECT_MESSAGE_HAS(listed, "corridors: [0, 1]");
  EXPECT_MESSAGE_HAS(text, "costmap: costmap.pgm");
  EXPECT_MESSAGE_HAS(text, "costmap_yaml: costmap.yaml");
  // The cost YAML loads in Nav2's scale mode onto the occupancy's geometry, cell for cell.
  const OccupancyGrid cost_occ = read_nav2_map(dir / "orchard/costmap.yaml");
  ASSERT_EQ(cost_occ.geometry, m.cost.geometry);
  for (std::size_t i = 0; i < m.cost.data.size(); ++i) {
    const int c = m.cost.data[i];
    const int want = c >= 254 ? 100 : static_cast<int>(std::lround(100.0 * c / 254.0));
    ASSERT_EQ(cost_occ.data[i], want) << "cell " << i;
  }

  // Saving again over the map replaces it, and a config can be read from its agronav.yaml.
  OrchardMap changed = m;
  changed.trunks.back().radius_m = 0.5;
  save_map(changed, out);
  EXPECT_EQ(load_map(out).trunks.back().radius_m, 0.5);
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"orchard"});
  EXPECT_EQ(load_map_config(dir / "orchard/agronav.yaml").graph.d_node_m, 1.7);
}

TEST(MapDirectory, AFormatOneMapLoadsItsPlanningGraphFromGraphGeojson) {
  // Maps of format_version 1 had no planning_graph.geojson: their graph.geojson was the planning
  // graph.
  ScratchDir dir;
  const OrchardMap m = hand_made_map();
  const std::string out = dir / "orchard";
  save_map(m, out);
  fs::rename(dir / "orchard/planning_graph.geojson", dir / "orchard/graph.geojson");
  std::ifstream in(dir / "orchard/agronav.yaml");
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string v2 = "format_version: 2";
  ASSERT_NE(yaml.find(v2), std::string::npos);
  yaml.replace(yaml.find(v2), v2.size(), "format_version: 1");
  std::ofstream(dir / "orchard/agronav.yaml", std::ios::trunc) << yaml;
  expect_maps_equal(m, load_map(out));
}

TEST(MapDirectory, AFailingSaveLeavesNothingBehind) {
  ScratchDir dir;
  const OrchardMap good = hand_made_map();
  const std::string out = dir / "orchard";

  // A failure half-way (the cost map does not fit the occupancy: map.yaml and map.pgm are
  // already written when it is found) into a new directory.
  OrchardMap bad = good;
  bad.cost.geometry.width += 1;
  EXPECT_THROW(save_map(bad, out), std::invalid_argument);
  EXPECT_TRUE(entries(dir.path()).empty());

  // ... and over an existing map: the old one stays as it was.
  save_map(good, out);
  EXPECT_THROW(save_map(bad, out), std::invalid_argument);
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"orchard"});
  expect_maps_equal(good, load_map(out));

  // A parent that is not a directory, and a directory that is not a map, are refused untouched.
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(save_map(good, dir / "file/orchard"), std::invalid_argument);
  fs::create_directory(dir / "photos");
  std::ofstream(dir / "photos/keep.jpg") << "x";
  const std::string msg = invalid_argument_message([&] { save_map(good, dir / "photos"); });
  EXPECT_MESSAGE_HAS(msg, "not an agronav map directory");
  EXPECT_EQ(entries(dir / "photos"), std::vector<std::string>{"keep.jpg"});
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"file", "orchard", "photos"}));
}

TEST(MapDirectory, MapYamlMustAgreeWithAgronavYaml) {
  ScratchDir dir;
  const std::string out = dir / "orchard";
  save_map(hand_made_map(), out);
  std::ifstream in(dir / "orchard/map.yaml");
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string resolution = "resolution: ";
  const std::size_t at = yaml.find(resolution) + resolution.size();
  std::ofstream(dir / "orchard/map.yaml")
      << yaml.substr(0, at) + "0.5" + yaml.substr(yaml.find('\n', at));
  const std::string msg = invalid_argument_message([&] { load_map(out); });
  EXPECT_MESSAGE_HAS(msg, "map.yaml");
  EXPECT_MESSAGE_HAS(msg, "grid.resolution_m");
}

TEST(MapDirectory, BadOrMissingFilesAreNamed) {
  ScratchDir dir;
  const std::string out = dir / "orchard";
  save_map(hand_made_map(), out);
  EXPECT_MESSAGE_HAS(invalid_argument_message([&] { load_map(dir / "nothing"); }),
                     "no such directory");

  auto corrupt = [&](const std::string& file, const std::string& content) {
    ScratchDir copy;
    const fs::path d = copy.path() / "m";
    fs::copy(out, d);
    if (content.empty()) {
      fs::remove(d / file);
    } else {
      std::ofstream(d / file, std::ios::trunc) << content;
    }
    return invalid_argument_message([&] { load_map(d.string()); });
  };
  for (const char* f : {"agronav.yaml", "map.yaml", "map.pgm", "costmap.pgm", "trunks.csv",
                        "rows.geojson", "graph.geojson", "planning_graph.geojson"}) {
    const std::string missing = corrupt(f, "");
    EXPECT_MESSAGE_HAS(missing, f);
    const std::string garbage = corrupt(f, "{{{ not this file's format \x01\x02");
    EXPECT_MESSAGE_HAS(garbage, f);
  }
  EXPECT_MESSAGE_HAS(corrupt("trunks.csv", "x,y,radius,points\n1.0,2.0,zero,4\n"), "line 2");
  EXPECT_MESSAGE_HAS(corrupt("agronav.yaml", "format: agronav-map\nformat_version: 99\n"),
                     "format_version 99");
}

// ---- the pipeline: bad input --------------------------------------------------------------------

TEST(BuildMap, EmptyCloudIsRejected) {
  const std::string msg = invalid_argument_message([] { build_map(PointCloud(0, 3)); });
  EXPECT_MESSAGE_HAS(msg, "cloud");
  EXPECT_MESSAGE_HAS(msg, "empty");
  PointCloud nans(5, 3);
  nans.setConstant(std::numeric_limits<float>::quiet_NaN());
  const std::string all_nan = invalid_argument_message([&] { build_map(nans); });
  EXPECT_MESSAGE_HAS(all_nan, "empty");
  EXPECT_MESSAGE_HAS(all_nan, "5 points");
}

TEST(BuildMap, CloudWithoutTreesNamesTheRowFittingStage) {
  PointCloud ground(40000, 3);
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) ground.row(i * 200 + j) << i * 0.1f, j * 0.1f, 0.0f;
  }
  const std::string msg = invalid_argument_message([&] { build_map(ground); });
  EXPECT_EQ(msg.rfind("row fitting: ", 0), 0u) << msg;
  EXPECT_MESSAGE_HAS(msg, "no tree rows found");
}

TEST(BuildMap, SingleRowNamesTheGraphStage) {
  const std::string msg = invalid_argument_message([] { build_map(cylinder_orchard(1, 10)); });
  EXPECT_EQ(msg.rfind("graph: ", 0), 0u) << msg;
  EXPECT_MESSAGE_HAS(msg, "no corridor");
}

TEST(BuildMap, NonFinitePointsAreDroppedAndCounted) {
  std::vector<Eigen::Vector2d> centres;
  const PointCloud clean = cylinder_orchard(3, 8, &centres);
  PointCloud dirty(clean.rows() + 4, 3);
  dirty.topRows(clean.rows()) = clean;
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  dirty.bottomRows(4) << nan, 0.f, 0.f, 1.f, inf, 0.f, 1.f, 2.f, -inf, nan, nan, nan;
  const OrchardMap m = build_map(dirty);
  EXPECT_EQ(m.report.input_points, static_cast<std::size_t>(dirty.rows()));
  EXPECT_EQ(m.report.dropped_points, 4u);
  EXPECT_EQ(m.trunks.size(), centres.size());
  EXPECT_EQ(m.rows.size(), 3u);
  EXPECT_EQ(m.graph.corridors.size(), 2u);
  EXPECT_EQ(m.report.components, 1u);
  std::vector<std::string> stages;
  for (const auto& s : m.report.stage_ms) stages.push_back(s.first);
  EXPECT_EQ(stages, (std::vector<std::string>{"filter", "ground", "trunks", "rows", "graph",
                                              "occupancy", "cost", "connectors"}));
  EXPECT_EQ(m.report.connectors, 0u);  // one block: nothing to join
  // The trunks are occupied, the corridors between them are not.
  for (const auto& c : centres) {
    // The cylinder's point at 45°, well inside its 5 cm cell.
    const auto cell = m.occupancy.geometry.world_to_cell(c.x() + 0.0707, c.y() + 0.0707);
    ASSERT_TRUE(cell);
    EXPECT_EQ(m.cost.at(cell->x(), cell->y()), cost::kLethal);
  }
  const auto mid = m.occupancy.geometry.world_to_cell(5.0, 2.0);
  ASSERT_TRUE(mid);
  EXPECT_EQ(m.occupancy.at(mid->x(), mid->y()), occupancy::kFree);
  EXPECT_EQ(m.cost.at(mid->x(), mid->y()), cost::kFree);
}

TEST(BuildMap, ProgressReportsEveryStageInOrderWithWhatItFound) {
  std::vector<ProgressStep> seen;
  const OrchardMap m =
      build_map(cylinder_orchard(3, 6), MapConfig{}, [&](const ProgressStep& p) { seen.push_back(p); });
  std::vector<std::string> stages;
  for (const auto& p : seen) stages.push_back(p.stage);
  EXPECT_EQ(stages, (std::vector<std::string>{"filter", "ground", "trunks", "rows", "graph",
                                              "occupancy", "cost", "connectors"}));
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].index, static_cast<int>(i) + 1);
    EXPECT_EQ(seen[i].total, 8);
    EXPECT_GE(seen[i].seconds, 0.0);
  }
  EXPECT_EQ(seen.back().fraction(), 1.0);
  EXPECT_EQ(seen[3].message, std::to_string(m.rows.size()) + " rows");
  EXPECT_EQ(seen[2].message.rfind(std::to_string(m.trunks.size()) + " trunks", 0), 0u);
}

TEST(MapDirectory, SaveReportsEveryFileAndAThrowingCallbackLeavesNothing) {
  const OrchardMap m = build_map(cylinder_orchard(3, 6));
  const fs::path dir = fs::temp_directory_path() / "agronav_save_progress";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> files;
  save_map(m, (dir / "a").string(), [&](const ProgressStep& p) { files.push_back(p.stage); });
  EXPECT_EQ(files.size(), 8u);
  EXPECT_EQ(files.back(), "agronav.yaml");
  struct Stop {};
  EXPECT_THROW(save_map(m, (dir / "b").string(),
                        [](const ProgressStep& p) {
                          if (p.index == 3) throw Stop{};
                        }),
               Stop);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"a"});
  fs::remove_all(dir);
}

// ---- other inputs -------------------------------------------------------------------------------

TEST(BuildMapFrom, TreePositionsGiveRowsGraphAndARasterisedGrid) {
  std::vector<Trunk> trees;
  for (int r = 0; r < 3; ++r) {
    for (int t = 0; t < 8; ++t) {
      Trunk tr;
      tr.center_m = {t * 2.5, r * 4.0};
      trees.push_back(tr);
    }
  }
  const OrchardMap m = build_map_from_trees(trees);
  EXPECT_EQ(m.report.input_kind, "trees");
  EXPECT_EQ(m.rows.size(), 3u);
  EXPECT_EQ(m.graph.corridors.size(), 2u);
  const auto at = [&](double x, double y) {
    const auto c = m.occupancy.geometry.world_to_cell(x, y);
    EXPECT_TRUE(c);
    return c ? m.occupancy.at(c->x(), c->y()) : occupancy::kUnknown;
  };
  EXPECT_EQ(at(5.0, 4.0), occupancy::kOccupied);
  EXPECT_EQ(at(5.0, 2.0), occupancy::kFree);
  for (const auto& n : m.graph.nodes) {
    EXPECT_TRUE(m.occupancy.geometry.world_to_cell(n.x(), n.y())) << "a node lies off the grid";
  }
}

TEST(BuildMapFrom, TreeLinesGiveAGraph) {
  std::vector<TreeRow> rows(4);
  for (int r = 0; r < 4; ++r) rows[r].line = {{0.0, r * 3.5}, {30.0, r * 3.5}};
  const OrchardMap m = build_map_from_rows(rows);
  EXPECT_EQ(m.report.input_kind, "lines");
  EXPECT_TRUE(m.trunks.empty());
  EXPECT_EQ(m.graph.corridors.size(), 3u);
  const auto c = m.occupancy.geometry.world_to_cell(15.0, 3.5);
  ASSERT_TRUE(c);
  EXPECT_EQ(m.cost.at(c->x(), c->y()), cost::kLethal);
  EXPECT_THROW(build_map_from_rows({}), std::invalid_argument);
}

std::vector<TreeRow> two_blocks_apart(double gap_m) {
  std::vector<TreeRow> rows;
  for (const double x0 : {0.0, 30.0 + gap_m}) {
    for (int r = 0; r < 3; ++r) {
      TreeRow row;
      row.line = {{x0, r * 4.0}, {x0 + 30.0, r * 4.0}};
      rows.push_back(row);
    }
  }
  return rows;
}

TEST(BuildMapFrom, BlocksApartAreJoinedByAConnector) {
  const OrchardMap m = build_map_from_rows(two_blocks_apart(170.0));
  EXPECT_EQ(m.graph.corridors.size(), 4u);
  EXPECT_EQ(m.report.components, 1u);
  EXPECT_EQ(m.report.connectors, 1u);
  // The nearest headland nodes lie 170 m less twice the 2 m omega margin apart, in line.
  EXPECT_NEAR(m.report.connector_length_m, 166.0, 0.5);
  EXPECT_TRUE(m.report.warnings.empty()) << m.report.warnings.front();
}

TEST(BuildMapFrom, ADisconnectedGraphIsReportedNotHidden) {
  MapConfig config;
  config.graph.connector_max_m = 100.0;  // the blocks lie 166 m apart
  const OrchardMap m = build_map_from_rows(two_blocks_apart(170.0), config);
  EXPECT_EQ(m.graph.corridors.size(), 4u);
  EXPECT_EQ(m.report.components, 2u);
  EXPECT_EQ(m.report.connectors, 0u);
  ASSERT_EQ(m.report.component_sizes.size(), 2u);
  EXPECT_EQ(m.report.component_sizes[0] + m.report.component_sizes[1], m.graph.nodes.size());
  std::string all;
  for (const auto& w : m.report.warnings) all += w + "\n";
  EXPECT_NE(all.find("2 components"), std::string::npos) << all;
  EXPECT_NE(all.find("graph.connector_max_m = 100"), std::string::npos) << all;
}

}  // namespace
}  // namespace agronav

// ---- end to end on a synthetic orchard
// -----------------------------------------------------------

namespace agronav {
namespace {

TEST(BuildMapSynthetic, DefaultOrchardMatchesTheTruth) {
  OrchardSpec spec = orchard_preset("default");
  spec.point_spacing_m = 0.14;  // coarse: a test, not a benchmark
  const SyntheticOrchard orchard = simulate_orchard(spec);
  const OrchardMap m = build_map(orchard.cloud);
  const OrchardTruth& truth = orchard.truth;

  // Every true tree found once within 0.3 m, and no false trunks.
  std::size_t matched = 0;
  for (const auto& tree : truth.trees) {
    int near = 0;
    for (const Trunk& t : m.trunks) near += (t.center_m - tree.center_m).norm() < 0.3;
    matched += near == 1;
  }
  EXPECT_GE(matched, static_cast<std::size_t>(0.98 * truth.trees.size()));
  EXPECT_LE(m.trunks.size(), truth.trees.size() + truth.trees.size() / 50);
  EXPECT_EQ(m.rows.size(), truth.rows.size());
  EXPECT_EQ(m.graph.corridors.size(), truth.corridors.size());
  EXPECT_EQ(m.report.components, 1u);
  EXPECT_EQ(m.report.trunks, m.trunks.size());
  EXPECT_EQ(m.report.nodes, m.graph.nodes.size());

  // The occupancy sees the trunks and leaves the corridor centres free and cheap: along the
  // middle 80 % of every true centre line, no lethal cell and at least 90 % of the samples cheap
  // (a coarse cloud leaves the odd ground-sampling gap unknown; one cell decides nothing).
  for (const auto& c : truth.corridors) {
    const Eigen::Vector2d a = c.centerline.front(), b = c.centerline.back();
    const int samples = std::max(10, static_cast<int>((b - a).norm() / 0.5));
    int cheap = 0;
    for (int k = 0; k < samples; ++k) {
      const Eigen::Vector2d p = a + (0.1 + 0.8 * k / (samples - 1.0)) * (b - a);
      const auto cell = m.cost.geometry.world_to_cell(p.x(), p.y());
      ASSERT_TRUE(cell);
      const std::uint8_t v = m.cost.at(cell->x(), cell->y());
      EXPECT_NE(v, cost::kLethal) << "corridor centre at " << p.transpose();
      cheap += v < 128;
    }
    EXPECT_GE(cheap, 0.9 * samples) << "corridor from " << a.transpose() << " to "
                                    << b.transpose();
  }
  std::size_t lethal_trunks = 0;
  for (const auto& tree : truth.trees) {
    const auto cell = m.cost.geometry.world_to_cell(tree.center_m.x(), tree.center_m.y());
    lethal_trunks += cell && m.cost.at(cell->x(), cell->y()) == cost::kLethal;  // solid trunks
  }
  EXPECT_GE(lethal_trunks, static_cast<std::size_t>(0.98 * truth.trees.size()));

  // The whole map survives the map directory.
  ScratchDir dir;
  save_map(m, dir / "orchard");
  expect_maps_equal(m, load_map(dir / "orchard"));
}

}  // namespace
}  // namespace agronav

// ---- real data through the other inputs ---------------------------------------------------------

namespace agronav {
namespace {

TEST(BuildMapReal, PolytunnelNav2MapKeepsItsGridAndGetsPolesRowsAndAGraph) {
  const fs::path yaml = test::data_root() / "polytunnel_maps/riseholme.yaml";
  AGRONAV_REQUIRE_DATA_FILE(yaml);
  const OccupancyGrid grid = read_nav2_map(yaml.string());
  const OrchardMap m = build_map_from_occupancy(grid);
  EXPECT_EQ(m.report.input_kind, "nav2");
  EXPECT_EQ(m.occupancy.geometry, grid.geometry);
  EXPECT_EQ(m.occupancy.data, grid.data);
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    if (grid.data[i] >= kOccupiedMin) {
      ASSERT_EQ(m.cost.data[i], cost::kLethal);
    } else if (grid.data[i] < 0) {
      ASSERT_EQ(m.cost.data[i], cost::kUnknown);
    } else {
      ASSERT_LT(m.cost.data[i], cost::kLethal);
    }
  }
  EXPECT_GE(m.trunks.size(), 50u);
  EXPECT_GE(m.rows.size(), 4u);
  EXPECT_GE(m.graph.corridors.size(), 1u);
  EXPECT_EQ(m.report.components, m.graph.components().size());
  ScratchDir dir;
  save_map(m, dir / "riseholme");
  expect_maps_equal(m, load_map(dir / "riseholme"));
}

TEST(BuildMapReal, VineyardLinesWithSpacingFromConfig) {
  const fs::path lines = test::data_root() / "jojo_vineyard/jojo.geojson";
  AGRONAV_REQUIRE_DATA_FILE(lines);
  // Vines 2.4 m apart: the corridor pairing comes from the config, not from constants.
  const MapConfig config = parse_map_config(
      "graph:\n  min_separation_m: 2.0\n  max_separation_m: 3.0\ngrid:\n  resolution_m: 0.1\n",
      "jojo.yaml");
  const OrchardMap m = build_map_from_rows(read_tree_lines_geojson(lines.string()), config);
  EXPECT_EQ(m.report.input_kind, "lines");
  EXPECT_GE(m.graph.corridors.size(), 80u);
  for (const Corridor& c : m.graph.corridors) EXPECT_NEAR(c.spacing_m, 2.4, 0.3);
  EXPECT_EQ(m.report.components, m.graph.components().size());
  EXPECT_EQ(m.occupancy.geometry.resolution_m, 0.1);
  for (const auto& n : m.graph.nodes) {
    const auto c = m.cost.geometry.world_to_cell(n.x(), n.y());
    ASSERT_TRUE(c) << "node off the grid";
  }
}

// The outermost rows of each block get a side lane: the headland lanes then run around the block.
TEST(BuildMapFrom, SideLanesRunAlongTheOuterRowsOfEachBlock) {
  const std::vector<TreeRow> rows = two_blocks_apart(20.0);  // 3 rows 4 m apart, twice
  const OrchardMap m = build_map_from_rows(rows);
  EXPECT_EQ(m.report.side_lanes, 4u);
  EXPECT_EQ(m.report.components, 1u);
  // A lane lies half a spacing (2 m) outside each outer row, over the row's whole length.
  for (const double x0 : {0.0, 50.0}) {
    for (const double y : {-2.0, 10.0}) {
      for (double x = x0; x <= x0 + 30.0; x += 1.0) {
        double nearest = std::numeric_limits<double>::max();
        for (const auto& n : m.graph.nodes) {
          nearest = std::min(nearest, (n - Eigen::Vector2d(x, y)).norm());
        }
        EXPECT_LT(nearest, 0.15) << "no lane node near (" << x << ", " << y << ")";
      }
    }
  }
  // No edge of the graph crosses a row.
  for (const auto& e : m.graph.edges) {
    for (const TreeRow& r : rows) {
      const Eigen::Vector2d a = m.graph.nodes[e.a], b = m.graph.nodes[e.b];
      const Eigen::Vector2d p = r.line.front(), q = r.line.back();
      const bool crosses = cross2(b - a, p - a) * cross2(b - a, q - a) < 0.0 &&
                           cross2(q - p, a - p) * cross2(q - p, b - p) < 0.0;
      EXPECT_FALSE(crosses) << "edge " << e.a << "-" << e.b;
    }
  }
}

// A lane is added only where the survey saw free ground all along it.
TEST(SideLanes, OnlyOverSeenFreeGround) {
  std::vector<TreeRow> rows = two_blocks_apart(20.0);
  rows.resize(3);  // one block: rows at y = 0, 4, 8
  const OrchardMap m = build_map_from_rows(rows);
  const TopoGraph plain = build_graph(rows, m.config.graph);
  TopoGraph g = plain;
  EXPECT_EQ(add_side_lanes(rows, m.cost, m.config.graph, &g), 2);
  EXPECT_GT(g.nodes.size(), plain.nodes.size());
  EXPECT_EQ(g.components().size(), 1u);
  // The ground below the first row unseen, or a tree in the way: that lane is not added.
  for (const std::uint8_t value : {cost::kUnknown, cost::kLethal}) {
    CostMap cost = m.cost;
    const GridGeometry& geo = cost.geometry;
    for (int y = 0; y < geo.height; ++y) {
      for (int x = 0; x < geo.width; ++x) {
        const Eigen::Vector2d c = geo.cell_center(x, y);
        const bool spot = value == cost::kLethal && (c - Eigen::Vector2d(15.0, -2.0)).norm() < 0.3;
        if ((value == cost::kUnknown && c.y() < -1.0) || spot) cost.at(x, y) = value;
      }
    }
    TopoGraph h = plain;
    EXPECT_EQ(add_side_lanes(rows, cost, m.config.graph, &h), 1) << int(value);
  }
  // A driving region that ends 1 m below the first row leaves out its lane, not the other.
  GraphConfig region = m.config.graph;
  region.driving_region = {{-1.5, -1.0}, {31.5, -1.0}, {31.5, 20.0}, {-1.5, 20.0}};
  TopoGraph r = build_graph(rows, region);
  EXPECT_EQ(add_side_lanes(rows, m.cost, region, &r), 1);
  for (std::size_t n = 0; n < r.nodes.size(); ++n) EXPECT_GT(r.nodes[n].y(), -1.0) << n;
}

}  // namespace
}  // namespace agronav
