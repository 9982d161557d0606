// SPDX-License-Identifier: Apache-2.0
// Other inputs: tree CSV, tree-line GeoJSON (local metres and WGS84), poles in Nav2 maps.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/mapping/graph.hpp"
#include "agronav/mapping/inputs.hpp"
#include "agronav/core/io.hpp"
#include "agronav/mapping/rows.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

void expect_error_with(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(TreeCsv, ReadsColumnsInAnyOrderAndSkipsComments) {
  test::ScratchDir dir;
  std::ofstream(dir / "t.csv")
      << "# surveyed trees\nid,y,x,radius\n1,2.5,10.0,0.08\n\n2,5.0,10.1,0.1\n";
  const auto t = read_tree_csv(dir / "t.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].center_m.x(), 10.0);
  EXPECT_DOUBLE_EQ(t[0].center_m.y(), 2.5);
  EXPECT_DOUBLE_EQ(t[1].radius_m, 0.1);
  std::ofstream(dir / "xy.csv") << "x,y\n0,0\n2.5,0\n";
  EXPECT_EQ(read_tree_csv(dir / "xy.csv")[1].radius_m, 0.0);
}

TEST(TreeCsv, ErrorsNameFileAndLine) {
  test::ScratchDir dir;
  const std::string missing = dir / "missing.csv";
  expect_error_with([&] { read_tree_csv(missing); }, {missing});
  std::ofstream(dir / "nohdr.csv") << "a,b\n1,2\n";
  expect_error_with([&] { read_tree_csv(dir / "nohdr.csv"); }, {dir / "nohdr.csv", "x and y"});
  std::ofstream(dir / "bad.csv") << "x,y\n1,2\n3,abc\n";
  expect_error_with([&] { read_tree_csv(dir / "bad.csv"); }, {dir / "bad.csv", ":3:", "'y'"});
  std::ofstream(dir / "short.csv") << "x,y,radius\n1,2\n";
  expect_error_with([&] { read_tree_csv(dir / "short.csv"); }, {":2:", "fields"});
  std::ofstream(dir / "nan.csv") << "x,y\n1,nan\n";
  expect_error_with([&] { read_tree_csv(dir / "nan.csv"); }, {":2:"});
  std::ofstream(dir / "empty.csv") << "x,y\n";
  expect_error_with([&] { read_tree_csv(dir / "empty.csv"); }, {"no tree positions"});
}

TEST(TreeLinesGeoJson, LocalMetresAndWgs84WithPolygonsIgnored) {
  test::ScratchDir dir;
  std::ofstream(dir / "local.geojson") << R"({"type":"FeatureCollection","crs":{"type":"name",
    "properties":{"name":"urn:ogc:def:crs:EPSG::32630"}},"features":[
    {"type":"Feature","properties":{"row":"a"},"geometry":{"type":"LineString","coordinates":[[0,0],[0,40]]}},
    {"type":"Feature","properties":{},"geometry":{"type":"MultiLineString","coordinates":[[[4,0],[4,20]],[[4,25],[4,40]]]}},
    {"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,0]]]}},
    {"type":"Feature","properties":{},"geometry":{"type":"Point","coordinates":[3,3]}}]})";
  const auto rows = read_tree_lines_geojson(dir / "local.geojson");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].line.back(), Eigen::Vector2d(4, 20));
  // WGS84 (no crs: RFC 7946), about a given origin: 0.001° of latitude is 111.32 m.
  std::ofstream(dir / "wgs.geojson") << R"({"type":"FeatureCollection","features":[
    {"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[-1.0,51.0],[-1.0,51.001]]}}]})";
  GeoOrigin o{-1.0, 51.0};
  const auto w = read_tree_lines_geojson(dir / "wgs.geojson", o);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].line[0].norm(), 0.0, 1e-9);
  EXPECT_NEAR(w[0].line[1].y(), 6378137.0 * 0.001 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(w[0].line[1].x(), 0.0, 1e-9);
  // Forced local metres keep the numbers.
  TreeLinesOptions lo;
  lo.coordinates = GeoJsonCoordinates::kLocalMetres;
  EXPECT_EQ(read_tree_lines_geojson(dir / "wgs.geojson", lo)[0].line[1],
            Eigen::Vector2d(-1.0, 51.001));
  // Errors name the file.
  std::ofstream(dir / "none.geojson") << R"({"type":"FeatureCollection","features":[]})";
  expect_error_with([&] { read_tree_lines_geojson(dir / "none.geojson"); },
                    {dir / "none.geojson", "no tree lines"});
  std::ofstream(dir / "broken.geojson") << "{";
  expect_error_with([&] { read_tree_lines_geojson(dir / "broken.geojson"); },
                    {dir / "broken.geojson"});
}

TEST(TreeLinesGeoJson, JoJoProjectionMatchesTheSurveyedEnuEndpoints) {
  const auto dir = test::data_root() / "jojo_vineyard";
  AGRONAV_REQUIRE_DATA_FILE(dir / "jojo.geojson");
  AGRONAV_REQUIRE_DATA_FILE(dir / "jojo_rows_enu.csv");
  // "Local ENU (equirectangular) origin: lon0=... lat0=... (WGS84)"
  std::ifstream of(dir / "jojo_rows_enu_ORIGIN.txt");
  std::string text((std::istreambuf_iterator<char>(of)), std::istreambuf_iterator<char>());
  GeoOrigin origin;
  origin.lon_deg = std::stod(text.substr(text.find("lon0=") + 5));
  origin.lat_deg = std::stod(text.substr(text.find("lat0=") + 5));
  TreeLinesOptions o;
  o.origin = origin;
  o.required_property = "vine_row_id";
  o.label_property = "user_defined_id";
  std::vector<std::string> ids;
  const auto rows = read_tree_lines_geojson((dir / "jojo.geojson").string(), o, &ids);
  ASSERT_EQ(rows.size(), 92u);
  std::ifstream csv(dir / "jojo_rows_enu.csv");
  std::string line;
  std::getline(csv, line);
  std::map<std::string, std::pair<Eigen::Vector2d, Eigen::Vector2d>> ends;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string id, block, a, b, c, d;
    std::getline(ss, id, ',');
    std::getline(ss, block, ',');
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    std::getline(ss, c, ',');
    std::getline(ss, d, ',');
    ends[id] = {{std::stod(a), std::stod(b)}, {std::stod(c), std::stod(d)}};
  }
  ASSERT_EQ(ends.size(), 92u);
  double worst = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_TRUE(ends.count(ids[k])) << ids[k];
    worst = std::max({worst, (rows[k].line.front() - ends[ids[k]].first).norm(),
                      (rows[k].line.back() - ends[ids[k]].second).norm()});
  }
  EXPECT_LT(worst, 0.002);  // the CSV has millimetres
  // Without an origin the projection is about the mean coordinate; spacing is unchanged.
  o.origin.reset();
  std::optional<GeoOrigin> used;
  const auto rows2 = read_tree_lines_geojson((dir / "jojo.geojson").string(), o, nullptr, &used);
  ASSERT_TRUE(used.has_value());
  EXPECT_NEAR((rows2[0].line[0] - rows2[0].line[1]).norm(),
              (rows[0].line[0] - rows[0].line[1]).norm(), 1e-3);
}

OccupancyGrid grid_with(int w, int h, std::int8_t fill) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.05;
  g.origin_x_m = -1.0;
  g.origin_y_m = 2.0;
  return OccupancyGrid(g, fill);
}

TEST(ExtractPoles, FindsBlobsRejectsWallsAndNoiseAtUnknownEdges) {
  OccupancyGrid g = grid_with(200, 100, occupancy::kFree);
  // A 3×3 pole centred on cell (50, 40), a 2×2 one at (120, 60), a wall, and a blob by unknown.
  for (int r = 39; r <= 41; ++r) {
    for (int c = 49; c <= 51; ++c) g.at(c, r) = occupancy::kOccupied;
  }
  for (int r = 60; r <= 61; ++r) {
    for (int c = 120; c <= 121; ++c) g.at(c, r) = occupancy::kOccupied;
  }
  for (int c = 10; c < 190; ++c) g.at(c, 90) = occupancy::kOccupied;  // wall
  for (int r = 0; r < 100; ++r) {
    for (int c = 180; c < 200; ++c) g.at(c, r) = occupancy::kUnknown;
  }
  g.at(181, 20) = occupancy::kOccupied;  // noise on the unknown edge
  const auto poles = extract_poles(g);
  ASSERT_EQ(poles.size(), 2u);
  const Eigen::Vector2d c0 = g.geometry.cell_center(50, 40);
  const Eigen::Vector2d c1(-1.0 + 121.0 * 0.05, 2.0 + 61.0 * 0.05);
  EXPECT_NEAR((poles[0].center_m - c0).norm(), 0.0, 1e-9);
  EXPECT_NEAR((poles[1].center_m - c1).norm(), 0.0, 1e-9);
  EXPECT_NEAR(poles[0].radius_m, std::sqrt(9.0 / M_PI) * 0.05, 1e-9);
  EXPECT_EQ(poles[0].points, 9);
  EXPECT_THROW(extract_poles(OccupancyGrid{}), std::invalid_argument);
}

TEST(ExtractPoles, RiseholmePolytunnelYieldsItsPoleRowsAndAGraph) {
  const auto path = test::data_root() / "polytunnel_maps" / "riseholme.yaml";
  AGRONAV_REQUIRE_DATA_FILE(path);
  const auto grid = read_nav2_map(path.string());
  const auto poles = extract_poles(grid);
  // The site holds a grid of tunnel-leg poles (9 lines of about 10 legs, 1.35 m apart, 3 m
  // between lines) and a few cross lines; isolated blobs elsewhere are few.
  EXPECT_GE(poles.size(), 130u);
  EXPECT_LE(poles.size(), 190u);
  const auto rows = fit_rows(poles);
  int leg_lines = 0;
  for (const auto& r : rows) {
    const Eigen::Vector2d u = row_direction(r);
    if (std::abs(u.y()) > 0.98 && polyline_length(r.line) > 9.0) ++leg_lines;
  }
  EXPECT_EQ(leg_lines, 9);
  GraphConfig c;  // 3 m between the pole lines: thresholds from parameters
  c.min_separation_m = 2.0;
  c.max_separation_m = 4.0;
  const TopoGraph g = build_graph(rows, c);
  EXPECT_EQ(g.corridors.size(), 8u);
  for (const auto& cor : g.corridors) {
    EXPECT_GT(cor.spacing_m, 2.5);
    EXPECT_LT(cor.spacing_m, 3.3);
  }
  EXPECT_EQ(g.components().size(), 1u);
}

TEST(ExtractPoles, NorwayPoleFieldYieldsSixShortPoleLines) {
  const auto path = test::data_root() / "polytunnel_maps" / "norway_poles.yaml";
  AGRONAV_REQUIRE_DATA_FILE(path);
  const auto grid = read_nav2_map(path.string());
  const auto poles = extract_poles(grid);
  EXPECT_GE(poles.size(), 30u);
  EXPECT_LE(poles.size(), 60u);  // laser noise is mostly rejected
  const auto rows = fit_rows(poles);
  int lines = 0;
  for (const auto& r : rows) {
    if (std::abs(row_direction(r).y()) > 0.98 && polyline_length(r.line) > 3.5) ++lines;
  }
  EXPECT_EQ(lines, 6);
  GraphConfig c;
  c.min_separation_m = 2.0;
  c.max_separation_m = 4.0;
  const TopoGraph g = build_graph(rows, c);
  EXPECT_EQ(g.corridors.size(), 5u);
  EXPECT_EQ(g.components().size(), 1u);
}

}  // namespace
}  // namespace agronav
