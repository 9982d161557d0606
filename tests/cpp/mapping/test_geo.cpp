// SPDX-License-Identifier: Apache-2.0
// Geo-referencing: origin checks with their hints, the projection's inverse, the origin in
// agronav.yaml, the WGS84 copies of the GeoJSON files and the source's row ids.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/mapping/geo.hpp"
#include "agronav/mapping/inputs.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return "";
}

json read_json(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

TEST(GeoOrigin, RangeChecksNameTheInputAndHintAtSwappedOrder) {
  EXPECT_NO_THROW(validate_geo_origin({-0.52, 53.27}, "--geo-origin"));
  const std::string lat =
      error_of([] { validate_geo_origin({200, 100}, "--geo-origin '200,100'"); });
  EXPECT_NE(lat.find("--geo-origin '200,100'"), std::string::npos) << lat;
  EXPECT_NE(lat.find("longitude must lie in [-180, 180] and the latitude must lie in [-90, 90]"),
            std::string::npos)
      << lat;
  EXPECT_EQ(lat.find("swapped"), std::string::npos) << lat;  // 100,200 is no position either
  const std::string swapped = error_of([] { validate_geo_origin({53.27, 170.0}, "origin"); });
  EXPECT_NE(swapped.find("swapped"), std::string::npos) << swapped;
  EXPECT_NE(swapped.find("170.0,53.27"), std::string::npos) << swapped;
  const std::string lon = error_of([] { validate_geo_origin({181, 10}, "origin"); });
  EXPECT_NE(lon.find("longitude must lie in [-180, 180]"), std::string::npos) << lon;
  const std::string nan = error_of([] { validate_geo_origin({NAN, 10}, "origin"); });
  EXPECT_NE(nan.find("not finite"), std::string::npos) << nan;
}

TEST(GeoOrigin, LocalToLonLatInvertsTheProjection) {
  const GeoOrigin o{-0.5243, 53.2681};
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(812.5, -1290.25),
                                  Eigen::Vector2d(-3000, 2500)}) {
    const Eigen::Vector2d ll = local_to_lonlat(p, o);
    EXPECT_LT((lonlat_to_local(ll.x(), ll.y(), o) - p).norm(), 1e-8);
  }
  EXPECT_EQ(geo_proj_string(o),
            "+proj=eqc +lat_ts=53.2681 +lat_0=53.2681 +lon_0=-0.5243 +x_0=0 +y_0=0 +R=6378137 "
            "+units=m +no_defs");
}

// Two parallel WGS84 tree lines in Lincolnshire, 4 m apart, ids "r1", "r2"; `swap` writes them
// as [lat, lon].
void write_lines(const fs::path& p, bool swap) {
  const double lon0 = -0.5243, lat0 = 53.2681;
  const double dlon = 4.0 / (6378137.0 * std::cos(lat0 * M_PI / 180.0)) * 180.0 / M_PI;
  const double dlat = 40.0 / 6378137.0 * 180.0 / M_PI;
  json features = json::array();
  for (int k = 0; k < 2; ++k) {
    json a = {lon0 + k * dlon, lat0}, b = {lon0 + k * dlon, lat0 + dlat};
    if (swap) {
      a = {a[1], a[0]};
      b = {b[1], b[0]};
    }
    features.push_back({{"type", "Feature"},
                        {"id", "r" + std::to_string(k + 1)},
                        {"properties", json::object()},
                        {"geometry", {{"type", "LineString"}, {"coordinates", {a, b}}}}});
  }
  std::ofstream(p) << json{{"type", "FeatureCollection"}, {"features", features}}.dump();
}

TEST(GeoOrigin, TreeLinesRefuseAFarOriginAndHintWhenSwapped) {
  test::ScratchDir scratch;
  const fs::path dir = scratch.path();
  write_lines(dir / "lines.geojson", false);
  write_lines(dir / "swapped.geojson", true);
  auto read = [&](const char* name, const TreeLinesOptions& o) {
    return error_of([&] { read_tree_lines_geojson((dir / name).string(), o); });
  };
  TreeLinesOptions o;
  o.origin = GeoOrigin{53.2681, -0.5243};  // LAT,LON given
  const std::string e1 = read("lines.geojson", o);
  EXPECT_NE(e1.find((dir / "lines.geojson").string()), std::string::npos) << e1;
  EXPECT_NE(e1.find("km from the tree lines"), std::string::npos) << e1;
  EXPECT_NE(e1.find("look swapped"), std::string::npos) << e1;
  o.origin = GeoOrigin{-0.5243, 53.2681};  // right, but the file is [lat, lon]
  const std::string e2 = read("swapped.geojson", o);
  EXPECT_NE(e2.find("look swapped"), std::string::npos) << e2;
  EXPECT_NE(e2.find("[longitude, latitude]"), std::string::npos) << e2;
  o.origin = GeoOrigin{10.0, 45.0};  // far, and no swap helps
  const std::string e3 = read("lines.geojson", o);
  EXPECT_NE(e3.find("km from the tree lines"), std::string::npos) << e3;
  EXPECT_EQ(e3.find("swapped"), std::string::npos) << e3;
}

TEST(GeoOrigin, SavedInAgronavYamlWithWgs84CopiesAndRowIds) {
  test::ScratchDir scratch;
  const fs::path dir = scratch.path();
  write_lines(dir / "lines.geojson", false);
  TreeLinesOptions o;
  o.origin = GeoOrigin{-0.5243, 53.2681};
  std::optional<GeoOrigin> used;
  const auto rows = read_tree_lines_geojson((dir / "lines.geojson").string(), o, nullptr, &used);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].source_id, "r1");
  EXPECT_EQ(rows[1].source_id, "r2");
  ASSERT_TRUE(used.has_value());
  OrchardMap m = build_map_from_rows(rows);
  m.geo_origin = used;
  save_map(m, (dir / "map").string());
  const OrchardMap back = load_map((dir / "map").string());
  ASSERT_TRUE(back.geo_origin.has_value());
  EXPECT_EQ(*back.geo_origin, *o.origin);  // exact: written as the shortest round-trip text
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.rows[1].source_id, "r2");

  // graph.geojson stays in metres, labelled with the frame's PROJ definition; the WGS84 copy
  // holds the same nodes as longitude/latitude and no crs (RFC 7946).
  const json metres = read_json(dir / "map" / "graph.geojson");
  const json wgs84 = read_json(dir / "map" / "graph_wgs84.geojson");
  EXPECT_EQ(metres["crs"]["properties"]["name"], geo_proj_string(*o.origin));
  EXPECT_FALSE(wgs84.contains("crs"));
  EXPECT_EQ(wgs84["agronav"]["units"], "deg");
  ASSERT_EQ(metres["features"].size(), wgs84["features"].size());
  for (std::size_t k = 0; k < metres["features"].size(); ++k) {
    const json& a = metres["features"][k];
    if (a["geometry"]["type"] != "Point") continue;
    const auto& c = wgs84["features"][k]["geometry"]["coordinates"];
    const Eigen::Vector2d local = lonlat_to_local(c[0], c[1], *o.origin);
    EXPECT_NEAR(local.x(), a["geometry"]["coordinates"][0].get<double>(), 1e-6);
    EXPECT_NEAR(local.y(), a["geometry"]["coordinates"][1].get<double>(), 1e-6);
  }
  const json rows_wgs = read_json(dir / "map" / "rows_wgs84.geojson");
  EXPECT_EQ(rows_wgs["features"][0]["properties"]["source_id"], "r1");
  const json src = read_json(dir / "lines.geojson");
  const auto& p0 = rows_wgs["features"][0]["geometry"]["coordinates"][0];
  EXPECT_NEAR(p0[0].get<double>(), src["features"][0]["geometry"]["coordinates"][0][0], 1e-10);
  EXPECT_NEAR(p0[1].get<double>(), src["features"][0]["geometry"]["coordinates"][0][1], 1e-10);

  // Without an origin: a truthful local label, no WGS84 copies, no geo_origin.
  m.geo_origin.reset();
  save_map(m, (dir / "local").string());
  EXPECT_EQ(read_json(dir / "local" / "graph.geojson")["crs"]["properties"]["name"],
            "agronav:map-frame-metres");
  EXPECT_EQ(read_json(dir / "local" / "rows.geojson")["crs"]["properties"]["name"],
            "agronav:map-frame-metres");
  EXPECT_FALSE(fs::exists(dir / "local" / "graph_wgs84.geojson"));
  EXPECT_FALSE(load_map((dir / "local").string()).geo_origin.has_value());

  // A bad origin in agronav.yaml is named.
  std::string yaml;
  {
    std::ifstream f(dir / "map" / "agronav.yaml");
    yaml.assign(std::istreambuf_iterator<char>(f), {});
  }
  const auto at = yaml.find("lat_deg: ");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, yaml.find('\n', at) - at, "lat_deg: 100.0");
  std::ofstream(dir / "map" / "agronav.yaml") << yaml;
  const std::string bad = error_of([&] { load_map((dir / "map").string()); });
  EXPECT_NE(bad.find("agronav.yaml"), std::string::npos) << bad;
  EXPECT_NE(bad.find("geo_origin"), std::string::npos) << bad;
  EXPECT_NE(bad.find("latitude must lie in [-90, 90]"), std::string::npos) << bad;
}

}  // namespace
}  // namespace agronav
