// SPDX-License-Identifier: Apache-2.0
// The topological graph against layouts with known rows: nodes on the true centerlines, no edge
// across a tree row, adjacent corridors linked at both headlands, one component per block; the
// paper's two traps; the GeoJSON files; the real JoJo and riseholme data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/mapping/graph.hpp"
#include "agronav/mapping/inputs.hpp"
#include "agronav/core/io.hpp"
#include "agronav/mapping/rows.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/trunks.hpp"
#include "layouts.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

using test::block;
using test::BlockLayout;
using test::Disturbance;
using test::Layout;


/// Along-row coordinate of a point in a block [m]: 0 at the first tree, (trees−1)·spacing at the
/// last; negative or larger beyond the row ends (arc length on the first row's arc for curves).
double along(const BlockLayout& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d u(std::cos(b.heading), std::sin(b.heading));
  if (b.curve_radius <= 0.0) return (p - b.origin).dot(u);
  const Eigen::Vector2d c = Layout::arc_center(b);
  const Eigen::Vector2d d0 = b.origin - c, d = p - c;
  const double ang = -std::atan2(d0.x() * d.y() - d0.y() * d.x(), d0.dot(d));  // clockwise
  return ang * b.curve_radius;
}

struct TrueCorridor {
  int block;
  int row_a;  // global true rows
  Polyline2D centerline;
};

std::vector<TrueCorridor> true_corridors(const Layout& L) {
  std::vector<TrueCorridor> out;
  for (std::size_t r = 0; r + 1 < L.rows.size(); ++r) {
    if (L.rows[r].block != L.rows[r + 1].block) continue;
    TrueCorridor c{L.rows[r].block, static_cast<int>(r), {}};
    for (std::size_t k = 0; k < L.rows[r].line.size(); ++k) {
      c.centerline.push_back(0.5 * (L.rows[r].line[k] + L.rows[r + 1].line[k]));
    }
    out.push_back(c);
  }
  return out;
}

int block_of(const Layout& L, const Eigen::Vector2d& p) {
  int best = 0;
  double d = 1e300;
  for (const auto& r : L.rows) {
    const double x = test::dist_to_polyline(p, r.line);
    if (x < d) {
      d = x;
      best = r.block;
    }
  }
  return best;
}

struct GraphScene {
  const char* name;
  std::vector<BlockLayout> blocks;
  Disturbance disturbance;
};

std::vector<GraphScene> graph_scenes() {
  return {
      {"full_density", {block(0.0)}, {}},
      {"density_0_7_rotated", {block(0.3)}, {0.7, 0, 0.0, false, 11}},
      {"gaps_false_trunk", {block(1.2)}, {1.0, 4, 0.0, true, 3}},
      {"rotated_3_5x1_8_noise", {block(-0.7, {0, 0}, 3.5, 1.8)}, {1.0, 0, 0.05, false, 9}},
      {"two_blocks",
       {block(0.2), block(1.3, {140.0, 20.0}, 3.5, 2.0, 6, 30)},
       {0.7, 0, 0.02, false, 17}},
      {"curved_150m", {block(0.4, {0, 0}, 4.0, 2.5, 6, 50, 150.0)}, {0.7, 0, 0.0, false, 21}},
  };
}

class GraphOnLayout : public ::testing::TestWithParam<GraphScene> {};

TEST_P(GraphOnLayout, NodesCenteredNoCrossingHeadlandsLinkedOneComponentPerBlock) {
  const auto& sc = GetParam();
  const Layout L = test::make_layout(sc.blocks, sc.disturbance);
  const auto rows = fit_rows(L.trunks);
  const TopoGraph g = build_graph(rows);
  const auto truth = true_corridors(L);
  ASSERT_EQ(g.corridors.size(), truth.size());

  // Graph corridor -> true corridor (by the centerline's middle point), each exactly once.
  std::vector<int> match(g.corridors.size(), -1);
  std::set<int> used;
  for (std::size_t c = 0; c < g.corridors.size(); ++c) {
    const auto& cl = g.corridors[c].centerline;
    ASSERT_GE(cl.size(), 2u);
    const Eigen::Vector2d mid = cl[cl.size() / 2];
    double best = 1e300;
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const double d = test::dist_to_polyline(mid, truth[t].centerline);
      if (d < best) {
        best = d;
        match[c] = static_cast<int>(t);
      }
    }
    EXPECT_LT(best, 0.3);
    EXPECT_TRUE(used.insert(match[c]).second) << "true corridor found twice";
  }

  // Every corridor node inside its corridor lies within 5 cm of the true centerline.
  double worst = 0.0;
  int checked = 0;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const int c = g.node_corridor[i];
    if (c < 0) continue;
    const auto& tc = truth[match[c]];
    const double s = along(sc.blocks[tc.block], g.nodes[i]);
    const double len = (sc.blocks[tc.block].trees - 1) * sc.blocks[tc.block].tree_spacing;
    if (s <= 0.0 || s >= len) continue;
    const double d = test::dist_to_polyline(g.nodes[i], tc.centerline);
    worst = std::max(worst, d);
    ++checked;
    EXPECT_LE(d, 0.05) << "node " << i << " of corridor " << c;
  }
  EXPECT_GT(checked, 100);
  RecordProperty("worst_centerline_error_m", std::to_string(worst));

  // No edge crosses a true tree row; no edge longer than L_max.
  for (const auto& e : g.edges) {
    EXPECT_LE(e.length_m, GraphConfig{}.l_max_m + 1e-9);
    for (const auto& r : L.rows) {
      for (std::size_t k = 0; k + 1 < r.line.size(); ++k) {
        ASSERT_FALSE(test::seg_intersect(g.nodes[e.a], g.nodes[e.b], r.line[k], r.line[k + 1]))
            << "edge " << e.a << "-" << e.b << " crosses a true tree row";
      }
    }
  }

  // Lateral edges only in the headlands; adjacent corridors linked at both headlands.
  std::vector<int> node_block(g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i) node_block[i] = block_of(L, g.nodes[i]);
  for (int end : {-1, 1}) {
    std::vector<char> in(g.nodes.size(), 0);
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      const auto& b = sc.blocks[node_block[i]];
      const double s = along(b, g.nodes[i]);
      in[i] = end < 0 ? s < 0.0 : s > (b.trees - 1) * b.tree_spacing;
    }
    std::vector<int> parent(g.nodes.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) {
      return parent[x] == x ? x : parent[x] = find(parent[x]);
    };
    for (const auto& e : g.edges) {
      if (in[e.a] && in[e.b]) parent[find(e.a)] = find(e.b);
    }
    for (const auto& e : g.edges) {
      if (!e.lateral) continue;
      const auto& b = sc.blocks[node_block[e.a]];
      const double sa = along(b, g.nodes[e.a]), sb = along(b, g.nodes[e.b]);
      const double len = (b.trees - 1) * b.tree_spacing;
      EXPECT_TRUE((sa < 0 && sb < 0) || (sa > len && sb > len))
          << "a lateral edge outside the headlands";
    }
    for (std::size_t c1 = 0; c1 < g.corridors.size(); ++c1) {
      for (std::size_t c2 = 0; c2 < g.corridors.size(); ++c2) {
        const auto& t1 = truth[match[c1]];
        const auto& t2 = truth[match[c2]];
        if (t1.block != t2.block || t2.row_a != t1.row_a + 1) continue;
        bool linked = false;
        for (int a : g.corridors[c1].nodes) {
          for (int b : g.corridors[c2].nodes) {
            if (in[a] && in[b] && find(a) == find(b)) linked = true;
          }
        }
        EXPECT_TRUE(linked) << "corridors of true rows " << t1.row_a << " and " << t2.row_a
                            << " are not linked at headland " << end;
      }
    }
  }

  // One connected component per block, each inside one block.
  const auto comps = g.components();
  EXPECT_EQ(comps.size(), sc.blocks.size());
  for (const auto& comp : comps) {
    for (int i : comp) EXPECT_EQ(node_block[i], node_block[comp.front()]);
  }
  RecordProperty("nodes", std::to_string(g.nodes.size()));
  RecordProperty("edges", std::to_string(g.edges.size()));
}

INSTANTIATE_TEST_SUITE_P(Layouts, GraphOnLayout, ::testing::ValuesIn(graph_scenes()),
                         [](const auto& p) { return std::string(p.param.name); });

std::vector<TreeRow> straight_rows(int n, double spacing, double length, double heading = 0.0) {
  const Eigen::Vector2d u(std::cos(heading), std::sin(heading)), nrm(-u.y(), u.x());
  std::vector<TreeRow> rows;
  for (int r = 0; r < n; ++r)
    rows.push_back({{r * spacing * nrm, r * spacing * nrm + length * u}, {}});
  return rows;
}

TEST(BuildGraph, ThreeRowsMakeTwoCorridorsNotThree) {
  GraphConfig c;
  c.max_separation_m = 9.0;  // the outer pair would qualify on distance alone
  const auto g = build_graph(straight_rows(3, 4.0, 50.0), c);
  ASSERT_EQ(g.corridors.size(), 2u);
  for (const auto& cor : g.corridors) {
    EXPECT_EQ(std::abs(cor.row_a - cor.row_b), 1);
    EXPECT_NEAR(cor.spacing_m, 4.0, 1e-9);
  }
  EXPECT_EQ(g.components().size(), 1u);
}

TEST(BuildGraph, PaperTauRowBelowTheSpacingLinksNothingAndTheSplitIsReported) {
  // Trap (a): ‖Π⊥(v_i − v_j)‖ is the corridor spacing for every pair, so τ_row below it admits
  // no lateral edge at all; the graph falls apart into one component per corridor, and says so.
  GraphConfig c;
  c.tau_row_m = 3.9;
  const auto g = build_graph(straight_rows(4, 4.0, 40.0), c);
  EXPECT_EQ(g.corridors.size(), 3u);
  for (const auto& e : g.edges) EXPECT_FALSE(e.lateral);
  EXPECT_EQ(g.components().size(), 3u);
  // The derived default links them.
  EXPECT_EQ(build_graph(straight_rows(4, 4.0, 40.0)).components().size(), 1u);
}

TEST(BuildGraph, EveryCorridorHasAHeadlandNodeBeyondEachRowEnd) {
  // Trap (b): d_node = 7 m from the seed leaves no sampled node in a 2 m margin.
  GraphConfig c;
  c.d_node_m = 7.0;
  const double len = 47.5;
  const auto g = build_graph(straight_rows(5, 4.0, len, 0.6), c);
  const Eigen::Vector2d u(std::cos(0.6), std::sin(0.6));
  for (const auto& cor : g.corridors) {
    bool before = false, after = false;
    for (int i : cor.nodes) {
      const double s = g.nodes[i].dot(u);
      before |= s < -0.5;
      after |= s > len + 0.5;
    }
    EXPECT_TRUE(before && after);
  }
  EXPECT_EQ(g.components().size(), 1u);
  for (const auto& e : g.edges) EXPECT_LE(e.length_m, c.l_max_m + 1e-12);
}

// Each headland of a block is one lane: its lateral links join neighbouring corridors only, so
// the corridor nodes carry 2 lateral links per inner corridor end and 1 per outer one, whatever
// the block's size, spacing and heading (random blocks of straight rows).
TEST(BuildGraph, HeadlandLinksJoinNeighbouringCorridorsOnly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> spacing(2.5, 6.0), heading(0.0, kPi), length(15.0, 80.0);
  std::uniform_int_distribution<int> n_rows(3, 9);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = n_rows(rng);
    const double sp = spacing(rng), th = heading(rng), len = length(rng);
    const Eigen::Vector2d u(std::cos(th), std::sin(th)), v = perp(u);
    std::vector<TreeRow> rows;
    for (int r = 0; r < n; ++r) rows.push_back({{r * sp * v, r * sp * v + len * u}, {}});
    const TopoGraph g = build_graph(rows);
    ASSERT_EQ(g.corridors.size(), static_cast<std::size_t>(n - 1)) << "trial " << trial;
    int links = 0;
    for (const auto& e : g.edges) {
      if (!e.lateral) continue;
      links += (g.node_corridor[e.a] >= 0) + (g.node_corridor[e.b] >= 0);
    }
    // n − 2 lateral links per headland, each with two corridor ends.
    EXPECT_EQ(links, 4 * (n - 2)) << "trial " << trial << ": " << n << " rows " << sp << " m apart";
    EXPECT_EQ(g.components().size(), 1u);
  }
}

TEST(BuildGraph, DrivingRegionBoundsTheNodes) {
  GraphConfig c;
  // A polygon that ends 1 m beyond the row starts and 3 m beyond the row ends.
  c.driving_region = {{-1.0, -2.0}, {43.0, -2.0}, {43.0, 14.0}, {-1.0, 14.0}};
  const auto g = build_graph(straight_rows(4, 4.0, 40.0), c);
  double xmin = 1e9, xmax = -1e9;
  for (const auto& p : g.nodes) {
    EXPECT_TRUE(p.x() >= -1.0 && p.x() <= 43.0 && p.y() >= -2.0 && p.y() <= 14.0);
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  EXPECT_LT(xmin, 0.0);  // headland nodes exist at both ends, inside the polygon
  EXPECT_GT(xmax, 40.0);
  EXPECT_EQ(g.components().size(), 1u);
}

TEST(BuildGraph, NoCorridorErrors) {
  auto expect_no_corridor = [](const std::vector<TreeRow>& rows) {
    try {
      build_graph(rows);
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("no corridor"), std::string::npos) << e.what();
    }
  };
  expect_no_corridor({});
  expect_no_corridor(straight_rows(1, 4.0, 30.0));
  expect_no_corridor(straight_rows(2, 10.0, 30.0));  // too far apart
  auto crossed = straight_rows(2, 4.0, 30.0);
  crossed[1] = {{{0.0, -15.0}, {0.0, 15.0}}, {}};  // perpendicular
  expect_no_corridor(crossed);
}

TEST(BuildGraph, BadInputThrows) {
  GraphConfig c;
  c.d_node_m = 0.0;
  EXPECT_THROW(build_graph(straight_rows(2, 4.0, 30.0), c), std::invalid_argument);
  c = GraphConfig{};
  c.min_separation_m = 6.0;
  EXPECT_THROW(build_graph(straight_rows(2, 4.0, 30.0), c), std::invalid_argument);
  c = GraphConfig{};
  c.driving_region = {{0, 0}, {1, 1}};
  EXPECT_THROW(build_graph(straight_rows(2, 4.0, 30.0), c), std::invalid_argument);
  auto rows = straight_rows(2, 4.0, 30.0);
  rows[0].line = {{0, 0}};
  EXPECT_THROW(build_graph(rows), std::invalid_argument);
}

TEST(GraphGeoJson, RoundTripGivesAnEqualGraphInTheRouteServerFormat) {
  const Layout L = test::make_layout({block(0.4, {0, 0}, 4.0, 2.5, 4, 30, 150.0)}, {});
  const TopoGraph g = build_graph(fit_rows(L.trunks));
  test::ScratchDir dir;
  const std::string path = dir / "graph.geojson";
  write_route_graph_geojson(path, g);
  const TopoGraph back = read_route_graph_geojson(path);
  EXPECT_EQ(back.nodes.size(), g.nodes.size());
  EXPECT_EQ(back.edges.size(), g.edges.size());
  EXPECT_TRUE(back == g);

  std::ifstream f(path);
  const auto doc = nlohmann::json::parse(f);
  EXPECT_EQ(doc["type"], "FeatureCollection");
  EXPECT_EQ(doc["name"], "graph");
  EXPECT_TRUE(doc.contains("crs"));
  std::set<long long> ids;
  std::size_t points = 0, lines = 0;
  std::map<std::pair<long long, long long>, int> directed;
  for (const auto& ft : doc["features"]) {
    const auto& pr = ft["properties"];
    EXPECT_TRUE(ids.insert(pr["id"].get<long long>()).second) << "ids share one id space";
    const auto& meta = pr["metadata"];
    // Stable types for Nav2's metadata (an int >= 0 loads unsigned, -1 signed): a corridor id is
    // unsigned wherever it is written, and headland nodes and edges have none.
    const std::string cls = meta["class"].get<std::string>();
    EXPECT_TRUE(cls == "corridor" || cls == "headland") << cls;
    EXPECT_EQ(meta.contains("corridor"), cls == "corridor");
    if (meta.contains("corridor")) {
      EXPECT_TRUE(meta["corridor"].is_number_unsigned());
    }
    if (ft["geometry"]["type"] == "Point") {
      ++points;
      EXPECT_EQ(pr["frame"], "map");
    } else {
      ++lines;
      EXPECT_EQ(ft["geometry"]["type"], "MultiLineString");
      EXPECT_EQ(ft["geometry"]["coordinates"][0].size(), 2u);
      EXPECT_FALSE(pr.contains("overridable")) << "Nav2's edge scorers must apply";
      EXPECT_TRUE(pr["cost"].is_number_float());
      EXPECT_GT(pr["cost"].get<double>(), 0.0);
      EXPECT_FALSE(meta.contains("speed_limit") || meta.contains("penalty"));  // not asked for
      directed[{pr["startid"].get<long long>(), pr["endid"].get<long long>()}]++;
    }
  }
  EXPECT_EQ(points, g.nodes.size());
  EXPECT_EQ(lines, 2 * g.edges.size());
  for (const auto& [k, n] : directed) EXPECT_EQ(directed.count({k.second, k.first}), 1u);
}

TEST(RouteServerGraph, KeepsEveryJunctionAndCorridorEndAtAFewMetres) {
  const Layout L = test::make_layout({block(0.4, {0, 0}, 4.0, 2.5, 4, 30, 150.0)}, {});
  const TopoGraph g = build_graph(fit_rows(L.trunks));
  const TopoGraph r = route_server_graph(g, 2.5);
  ASSERT_EQ(r.corridors.size(), g.corridors.size());
  EXPECT_LT(r.nodes.size() * 5, g.nodes.size());
  EXPECT_EQ(r.components().size(), g.components().size());
  std::vector<double> len;
  double total = 0.0, dense_total = 0.0;
  for (const auto& e : r.edges) {
    len.push_back(e.length_m);
    total += e.length_m;
    EXPECT_LE((r.nodes[e.a] - r.nodes[e.b]).norm(), e.length_m + 1e-9);  // the chain's length
  }
  for (const auto& e : g.edges) dense_total += e.length_m;
  EXPECT_NEAR(total, dense_total, 1e-6) << "every chain is replaced by edges of its length";
  std::sort(len.begin(), len.end());
  EXPECT_GE(len.front(), 0.5);
  EXPECT_GE(len[len.size() / 2], 1.0);
  EXPECT_LE(len[len.size() / 2], 3.0);
  // Every corridor end (the headland node beyond each row end) is a node, as is every node of
  // degree other than 2, at the same place and in the same corridor.
  std::vector<int> degree(g.nodes.size(), 0);
  for (const auto& e : g.edges) ++degree[e.a], ++degree[e.b];
  auto kept = [&](int v) {
    return std::count(r.nodes.begin(), r.nodes.end(), g.nodes[v]) == 1;
  };
  for (std::size_t c = 0; c < g.corridors.size(); ++c) {
    const auto& dc = g.corridors[c].nodes;
    const auto& rc = r.corridors[c].nodes;
    ASSERT_GE(rc.size(), 2u);
    EXPECT_EQ(r.nodes[rc.front()], g.nodes[dc.front()]);
    EXPECT_EQ(r.nodes[rc.back()], g.nodes[dc.back()]);
    for (int v : rc) EXPECT_EQ(r.node_corridor[v], static_cast<int>(c));
  }
  for (std::size_t v = 0; v < g.nodes.size(); ++v) {
    if (degree[v] != 2) {
      EXPECT_TRUE(kept(static_cast<int>(v))) << "node " << v;
    }
  }
  // Each edge stays within 5 cm of the chain it replaces (curved rows, 150 m radius).
  for (const auto& e : r.edges) {
    const Eigen::Vector2d mid = 0.5 * (r.nodes[e.a] + r.nodes[e.b]);
    double best = 1e9;
    for (const auto& d : g.edges) {
      best = std::min(best, distance_to_segment(mid, g.nodes[d.a], g.nodes[d.b]));
    }
    EXPECT_LE(best, 0.05 + 1e-9);
  }
  // The file round-trips, and a spacing that means nothing is refused.
  test::ScratchDir dir;
  write_route_graph_geojson(dir / "graph.geojson", r);
  EXPECT_TRUE(read_route_graph_geojson(dir / "graph.geojson") == r);
  EXPECT_THROW(route_server_graph(g, 0.0), std::invalid_argument);
}

TEST(RouteServerGraph, HeadlandMetadataIsWrittenAsFloatsWhenAskedFor) {
  const Layout L = test::make_layout({block(0.0, {0, 0}, 4.0, 2.5, 3, 10)}, {});
  const TopoGraph r = route_server_graph(build_graph(fit_rows(L.trunks)), 2.5);
  test::ScratchDir dir;
  const std::string path = dir / "graph.geojson";
  write_route_graph_geojson(path, r, {50.0, 2.0});
  std::ifstream f(path);
  const auto doc = nlohmann::json::parse(f);
  std::size_t headland = 0;
  for (const auto& ft : doc["features"]) {
    if (ft["geometry"]["type"] == "Point") continue;
    const auto& meta = ft["properties"]["metadata"];
    const bool lateral = meta["class"] == "headland";
    EXPECT_EQ(meta.contains("speed_limit"), lateral);
    EXPECT_EQ(meta.contains("penalty"), lateral);
    if (!lateral) continue;
    ++headland;
    EXPECT_TRUE(meta["speed_limit"].is_number_float());  // 50.0, not 50: Nav2 reads a float
    EXPECT_EQ(meta["speed_limit"].get<double>(), 50.0);
    EXPECT_TRUE(meta["penalty"].is_number_float());
  }
  EXPECT_GT(headland, 0u);
  try {
    write_route_graph_geojson(path, r, {-1.0, 0.0});
    FAIL() << "a negative speed limit must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("speed_limit"), std::string::npos) << e.what();
  }
}

TEST(GraphGeoJson, RowsRoundTripAndBadFiles) {
  const Layout L = test::make_layout({block(0.9)}, {0.7, 0, 0.0, false, 4});
  const auto rows = fit_rows(L.trunks);
  test::ScratchDir dir;
  write_rows_geojson(dir / "rows.geojson", rows);
  EXPECT_TRUE(read_rows_geojson(dir / "rows.geojson") == rows);

  auto expect_names_file = [](const std::string& p, auto fn) {
    try {
      fn(p);
      FAIL() << "expected std::invalid_argument for " << p;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  expect_names_file(dir / "missing.geojson",
                    [](const std::string& p) { read_route_graph_geojson(p); });
  expect_names_file(dir / "missing.geojson", [](const std::string& p) { read_rows_geojson(p); });
  std::ofstream(dir / "bad.geojson") << "{\"type\": \"FeatureCollection\", \"features\": [";
  expect_names_file(dir / "bad.geojson", [](const std::string& p) { read_route_graph_geojson(p); });
  std::ofstream(dir / "dangling.geojson") << R"({"type":"FeatureCollection","features":[
      {"type":"Feature","properties":{"id":0},"geometry":{"type":"Point","coordinates":[0,0]}},
      {"type":"Feature","properties":{"id":1,"startid":0,"endid":7},
       "geometry":{"type":"MultiLineString"}}]})";
  expect_names_file(dir / "dangling.geojson",
                    [](const std::string& p) { read_route_graph_geojson(p); });
}

TEST(GraphGeoJson, ReadsNav2SampleStyleGraphs) {
  // A Route Server file without agronav members: nodes 0..3, edges from id 4, one-way edge kept.
  test::ScratchDir dir;
  std::ofstream(dir / "nav2.geojson") << R"({"type":"FeatureCollection","name":"graph","features":[
    {"type":"Feature","properties":{"id":0,"frame":"map"},"geometry":{"type":"Point","coordinates":[0.0,0.0]}},
    {"type":"Feature","properties":{"id":1,"frame":"map"},"geometry":{"type":"Point","coordinates":[1.0,0.0]}},
    {"type":"Feature","properties":{"id":2,"frame":"map"},"geometry":{"type":"Point","coordinates":[1.0,1.0]}},
    {"type":"Feature","properties":{"id":4,"startid":0,"endid":1,"cost":10.0},"geometry":{"type":"MultiLineString","coordinates":[[[0,0],[1,0]]]}},
    {"type":"Feature","properties":{"id":5,"startid":1,"endid":0},"geometry":{"type":"MultiLineString"}},
    {"type":"Feature","properties":{"id":6,"startid":1,"endid":2},"geometry":{"type":"MultiLineString"}}]})";
  const auto g = read_route_graph_geojson(dir / "nav2.geojson");
  ASSERT_EQ(g.nodes.size(), 3u);
  ASSERT_EQ(g.edges.size(), 2u);
  EXPECT_DOUBLE_EQ(g.edges[0].length_m, 10.0);
  EXPECT_DOUBLE_EQ(g.edges[1].length_m, 1.0);  // no cost: the segment length
  EXPECT_EQ(g.components().size(), 1u);
}

// --- the whole offline chain on synthetic orchards: cloud -> trunks -> rows -> graph ---------

class GraphOnSyntheticOrchard : public ::testing::TestWithParam<std::string> {};

TEST_P(GraphOnSyntheticOrchard, RowsAndGraphMatchTheTruth) {
  OrchardSpec spec = orchard_preset(GetParam());
  spec.point_spacing_m = 0.08;  // coarser surfaces keep the test quick; trunks are still found
  const SyntheticOrchard o = simulate_orchard(spec);
  const auto rows = fit_rows(detect_trunks(o.cloud));
  const auto& truth = o.truth;
  // Every true row found exactly once, direction within 0.5°, the fitted line on the true one.
  ASSERT_EQ(rows.size(), truth.rows.size());
  std::set<int> found;
  for (const auto& r : rows) {
    int best = -1;
    double bd = 1e300;
    for (std::size_t t = 0; t < truth.rows.size(); ++t) {
      double worst = 0.0;
      for (const auto& p : r.line)
        worst = std::max(worst, test::dist_to_polyline(p, truth.rows[t].line));
      if (worst < bd) {
        bd = worst;
        best = static_cast<int>(t);
      }
    }
    EXPECT_LE(bd, 0.15) << "fitted row off its true row";
    EXPECT_TRUE(found.insert(best).second) << "true row " << best << " found twice";
    const auto& tl = truth.rows[best].line;
    const Eigen::Vector2d ut = (tl.back() - tl.front()).normalized();
    EXPECT_LE(std::acos(std::min(1.0, std::abs(ut.dot(row_direction(r))))) * 180.0 / kPi, 0.5);
  }
  const TopoGraph g = build_graph(rows);
  ASSERT_EQ(g.corridors.size(), truth.corridors.size());
  // Corridor nodes inside a true corridor lie within 5 cm of its centerline.
  double worst = 0.0;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    if (g.node_corridor[i] < 0) continue;
    for (const auto& tc : truth.corridors) {
      double s = 0.0;
      const double d = test::dist_to_polyline(g.nodes[i], tc.centerline, &s);
      const double len = polyline_length(tc.centerline);
      if (d < 0.5 * tc.spacing_m && s > 0.01 && s < len - 0.01) {
        worst = std::max(worst, d);
        EXPECT_LE(d, 0.05) << "node " << i;
      }
    }
  }
  RecordProperty("worst_centerline_error_m", std::to_string(worst));
  for (const auto& e : g.edges) {
    for (const auto& r : truth.rows) {
      for (std::size_t k = 0; k + 1 < r.line.size(); ++k) {
        ASSERT_FALSE(test::seg_intersect(g.nodes[e.a], g.nodes[e.b], r.line[k], r.line[k + 1]));
      }
    }
  }
  EXPECT_EQ(g.components().size(), spec.blocks.size());
}

INSTANTIATE_TEST_SUITE_P(Presets, GraphOnSyntheticOrchard,
                         ::testing::Values("default", "sparse", "rotated", "curved", "two_blocks"));

// --- real data ---------------------------------------------------------------------------------

TEST(RealData, JoJoVineyardGivesOneConnectedGraphPerBlock) {
  const auto path = test::data_root() / "jojo_vineyard" / "jojo.geojson";
  AGRONAV_REQUIRE_DATA_FILE(path);
  TreeLinesOptions o;
  o.required_property = "vine_row_id";
  o.label_property = "block_id";
  std::vector<std::string> block;
  const auto rows = read_tree_lines_geojson(path.string(), o, &block);
  ASSERT_EQ(rows.size(), 92u);
  GraphConfig c;  // the vineyard's 2.4 m spacing: pairing thresholds from parameters
  c.min_separation_m = 2.0;
  c.max_separation_m = 3.0;
  c.d_node_m = 2.0;
  c.omega_margin_m = 1.5;
  const TopoGraph g = build_graph(rows, c);
  std::map<std::string, int> rows_per_block;
  for (const auto& b : block) rows_per_block[b]++;
  ASSERT_EQ(rows_per_block.size(), 10u);
  // Adjacent blocks of this vineyard continue at the same 2.4 m spacing, so a corridor may join
  // the last row of one block to the first of the next.
  std::map<std::string, int> corridors_per_block;
  std::vector<double> spacing;
  int across = 0;
  for (const auto& cor : g.corridors) {
    if (block[cor.row_a] == block[cor.row_b]) {
      corridors_per_block[block[cor.row_a]]++;
    } else {
      ++across;
    }
    spacing.push_back(cor.spacing_m);
  }
  EXPECT_EQ(across, 8);  // 9 block boundaries, one of them a 4.8 m lane
  std::sort(spacing.begin(), spacing.end());
  EXPECT_NEAR(spacing[spacing.size() / 2], 2.4, 0.05);
  // Every block: rows − 1 corridors, all in one connected component.
  const auto comps = g.components();
  std::vector<int> comp_of(g.nodes.size(), -1);
  for (std::size_t k = 0; k < comps.size(); ++k) {
    for (int i : comps[k]) comp_of[i] = static_cast<int>(k);
  }
  for (const auto& [b, n] : rows_per_block) {
    EXPECT_EQ(corridors_per_block[b], n - 1) << "block " << b;
    std::set<int> comps_of_block;
    for (const auto& cor : g.corridors) {
      if (block[cor.row_a] == b && block[cor.row_b] == b)
        comps_of_block.insert(comp_of[cor.nodes.front()]);
    }
    EXPECT_EQ(comps_of_block.size(), 1u) << "block " << b << " is not connected";
  }
  RecordProperty("nodes", std::to_string(g.nodes.size()));
  RecordProperty("edges", std::to_string(g.edges.size()));
  EXPECT_EQ(comps.size(), 1u) << "the whole vineyard is one connected graph";
  RecordProperty("components", std::to_string(comps.size()));
}

}  // namespace
}  // namespace agronav
