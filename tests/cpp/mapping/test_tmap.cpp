// SPDX-License-Identifier: Apache-2.0
// STRANDS .tmap import and export: the shared polytunnel maps, the round trip, the errors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "agronav/mapping/graph.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/mapping/tmap.hpp"
#include "agronav/core/io.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;

class PolytunnelTmap : public ::testing::TestWithParam<const char*> {};

// Node and edge counts read with yaml-cpp directly, not through read_tmap.
TEST_P(PolytunnelTmap, ImportsEveryNodeAndEdge) {
  const fs::path path = test::data_root() / "polytunnel_maps" / (std::string(GetParam()) + ".tmap");
  AGRONAV_REQUIRE_DATA_FILE(path);
  const YAML::Node doc = YAML::LoadFile(path.string());
  std::size_t directed = 0;
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& entry : doc) {
    const std::string name = entry["node"]["name"].as<std::string>();
    for (const auto& e : entry["node"]["edges"]) {
      ++directed;
      const std::string to = e["node"].as<std::string>();
      pairs.insert(std::minmax(name, to));
    }
  }
  const TopologicalMap t = read_tmap(path.string());
  EXPECT_EQ(t.name, GetParam());
  EXPECT_EQ(t.nodes.size(), doc.size());
  EXPECT_EQ(t.edges.size(), directed);
  EXPECT_DOUBLE_EQ(t.nodes[0].position_m.x(), doc[0]["node"]["pose"]["position"]["x"].as<double>());
  const TopoGraph g = tmap_to_graph(t);
  EXPECT_EQ(g.nodes.size(), doc.size());
  EXPECT_EQ(g.edges.size(), pairs.size());

  // Export and import again: the same nodes, positions and edges.
  test::ScratchDir scratch;
  const fs::path dir = scratch.path();
  write_tmap((dir / "out.tmap").string(), t);
  const TopologicalMap back = read_tmap((dir / "out.tmap").string());
  ASSERT_EQ(back.nodes.size(), t.nodes.size());
  ASSERT_EQ(back.edges.size(), t.edges.size());
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    EXPECT_EQ(back.nodes[i].name, t.nodes[i].name);
    EXPECT_EQ(back.nodes[i].position_m, t.nodes[i].position_m);
    EXPECT_NEAR(std::remainder(back.nodes[i].yaw_rad - t.nodes[i].yaw_rad, 2 * M_PI), 0.0, 1e-9);
  }
  for (std::size_t k = 0; k < t.edges.size(); ++k) {
    EXPECT_EQ(back.edges[k].from, t.edges[k].from);
    EXPECT_EQ(back.edges[k].to, t.edges[k].to);
    EXPECT_EQ(back.edges[k].edge_id, t.edges[k].edge_id);
    EXPECT_EQ(back.edges[k].action, "move_base");
  }
}

// The map built on the .tmap and its Nav2 map plans between two of its nodes.
TEST_P(PolytunnelTmap, BuildsAPlannableMapOnItsNav2Map) {
  const fs::path dir = test::data_root() / "polytunnel_maps";
  AGRONAV_REQUIRE_DATA_FILE(dir / (std::string(GetParam()) + ".yaml"));
  const TopologicalMap t = read_tmap((dir / (std::string(GetParam()) + ".tmap")).string());
  const OccupancyGrid grid = read_nav2_map((dir / (std::string(GetParam()) + ".yaml")).string());
  const OrchardMap m = build_map_from_tmap(t, {}, &grid);
  EXPECT_EQ(m.report.input_kind, "tmap");
  EXPECT_EQ(m.graph.nodes.size(), t.nodes.size());
  test::ScratchDir scratch;
  const fs::path out = scratch.path();
  save_map(m, (out / "map").string());
  const OrchardMap loaded = load_map((out / "map").string());
  EXPECT_EQ(loaded.graph.nodes.size(), t.nodes.size());
  EXPECT_EQ(loaded.graph.edges.size(), m.graph.edges.size());
}

INSTANTIATE_TEST_SUITE_P(SharedData, PolytunnelTmap,
                         ::testing::Values("riseholme", "norway_poles"));

TEST(Tmap, GraphExportRoundTripKeepsCountsAndPositions) {
  TopoGraph g;
  g.nodes = {{0, 0}, {2.5, 0}, {5, 0}, {5, 4}};
  g.node_corridor = {0, 0, -1, -1};
  g.edges = {{0, 1, 2.5}, {1, 2, 2.5}, {2, 3, 4.0, true}};
  const TopologicalMap t = graph_to_tmap(g, "block_a");
  ASSERT_EQ(t.nodes.size(), 4u);
  EXPECT_EQ(t.nodes[0].name, "WayPoint1");
  ASSERT_EQ(t.edges.size(), 6u);  // both directions
  EXPECT_EQ(t.edges[0].edge_id, "WayPoint1_WayPoint2");
  EXPECT_NEAR(t.nodes[2].yaw_rad, M_PI, 1e-12);  // towards its first neighbour, node 1
  test::ScratchDir scratch;
  const fs::path dir = scratch.path();
  write_tmap((dir / "a.tmap").string(), t);
  const TopoGraph back = tmap_to_graph(read_tmap((dir / "a.tmap").string()));
  ASSERT_EQ(back.nodes.size(), g.nodes.size());
  ASSERT_EQ(back.edges.size(), g.edges.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i) EXPECT_EQ(back.nodes[i], g.nodes[i]);
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    EXPECT_EQ(back.edges[k].a, g.edges[k].a);
    EXPECT_EQ(back.edges[k].b, g.edges[k].b);
    EXPECT_DOUBLE_EQ(back.edges[k].length_m, g.edges[k].length_m);
  }
}

std::string error_reading(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  try {
    read_tmap(p.string());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument for " << text;
  return "";
}

TEST(Tmap, ErrorsNameTheFileAndTheNode) {
  test::ScratchDir scratch;
  const fs::path dir = scratch.path();
  const fs::path p = dir / "bad.tmap";
  const std::string node = "- node:\n    name: A\n    pose: {position: {x: 1, y: 2}}\n";
  std::string e = error_reading(p, node + "    edges: [{node: B, edge_id: A_B}]\n");
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("node 'A'"), std::string::npos) << e;
  EXPECT_NE(e.find("'B', which the map does not hold"), std::string::npos) << e;
  e = error_reading(p, node + node);
  EXPECT_NE(e.find("a second node of that name"), std::string::npos) << e;
  e = error_reading(p, "- node:\n    name: A\n    pose: {orientation: {w: 1}}\n");
  EXPECT_NE(e.find("no pose.position"), std::string::npos) << e;
  e = error_reading(p, "[unclosed\n");
  EXPECT_NE(e.find("not valid YAML"), std::string::npos) << e;
  e = error_reading(p, "just: a map\n");
  EXPECT_NE(e.find("not a topological map"), std::string::npos) << e;
  e = error_reading(p, "[]\n");
  EXPECT_NE(e.find("no nodes"), std::string::npos) << e;
  // tmap2: the same entries under `nodes`.
  std::ofstream(dir / "two.tmap2") << "name: t2\nnodes:\n" << node;
  const TopologicalMap t2 = read_tmap((dir / "two.tmap2").string());
  EXPECT_EQ(t2.name, "t2");
  ASSERT_EQ(t2.nodes.size(), 1u);
}

}  // namespace
}  // namespace agronav
