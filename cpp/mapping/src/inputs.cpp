// SPDX-License-Identifier: Apache-2.0
// Other inputs: tree positions (CSV), surveyed tree lines (GeoJSON), poles in a Nav2 map.
#include "agronav/mapping/inputs.hpp"

#include "agronav/core/geometry.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agronav/core/csv.hpp"
#include "agronav/core/util.hpp"

namespace agronav {
namespace {

using json = nlohmann::json;
constexpr double kEarthRadiusM = 6378137.0;  // WGS84 semi-major axis
constexpr double kMaxCoordinate = 1e9;  // [m]; beyond, lengths and areas overflow downstream

std::vector<Trunk> read_trees(const std::string& path);
std::vector<TreeRow> read_tree_lines(const std::string& path, const TreeLinesOptions& options,
                                     std::vector<std::string>* labels,
                                     std::optional<GeoOrigin>* origin_used);

}  // namespace

Eigen::Vector2d lonlat_to_local(double lon_deg, double lat_deg, const GeoOrigin& origin) {
  const double k = kPi / 180.0;
  return {kEarthRadiusM * (lon_deg - origin.lon_deg) * k * std::cos(origin.lat_deg * k),
          kEarthRadiusM * (lat_deg - origin.lat_deg) * k};
}

std::vector<Trunk> read_tree_csv(const std::string& path) {
  return detail::guard_file("tree CSV", path, [&] { return read_trees(path); });
}

std::vector<TreeRow> read_tree_lines_geojson(const std::string& path,
                                             const TreeLinesOptions& options,
                                             std::vector<std::string>* labels,
                                             std::optional<GeoOrigin>* origin_used) {
  return detail::guard_file("tree-line GeoJSON", path,
                            [&] { return read_tree_lines(path, options, labels, origin_used); });
}

std::vector<TreeRow> read_tree_lines_geojson(const std::string& path,
                                             std::optional<GeoOrigin> origin) {
  TreeLinesOptions o;
  o.origin = origin;
  return read_tree_lines_geojson(path, o);
}

namespace {

std::vector<Trunk> read_trees(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(path + ": a directory, not a tree CSV");
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument(path + ": cannot open the tree CSV (missing or unreadable)");
  std::stringstream text;
  text << f.rdbuf();
  const csv::Table table = csv::parse(text.str(), path);
  const int cx = table.column({"x", "x_m"}), cy = table.column({"y", "y_m"});
  const int cr = table.column({"radius", "radius_m", "r"}), cp = table.column({"points"});
  if (cx < 0 || cy < 0) {
    throw std::invalid_argument(path + ":" + std::to_string(std::max(table.header_line, 1)) +
                                ": the header must name the columns x and y (got '" +
                                table.header_text + "')");
  }
  std::vector<Trunk> trees;
  for (const csv::Row& row : table.rows) {
    const std::string where = path + ":" + std::to_string(row.line) + ": ";
    Trunk t;
    t.center_m = {csv::number(row, cx, "x", path), csv::number(row, cy, "y", path)};
    if (t.center_m.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw std::invalid_argument(where + "x and y must lie within 1e9 m of the origin");
    }
    if (cr >= 0) {
      t.radius_m = csv::number(row, cr, "radius", path);
      if (t.radius_m < 0.0) throw std::invalid_argument(where + "column 'radius' is negative");
    }
    if (cp >= 0) {
      const double v = csv::number(row, cp, "points", path);
      if (!(v >= 0.0 && v <= std::numeric_limits<int>::max() && v == std::floor(v))) {
        throw std::invalid_argument(where + "column 'points' must be a whole number in [0, " +
                                    std::to_string(std::numeric_limits<int>::max()) + "], got '" +
                                    row.fields[static_cast<std::size_t>(cp)] + "'");
      }
      t.points = static_cast<int>(v);
    }
    trees.push_back(t);
  }
  if (trees.empty()) throw std::invalid_argument(path + ": the tree CSV holds no tree positions");
  return trees;
}

std::vector<TreeRow> read_tree_lines(const std::string& path, const TreeLinesOptions& options,
                                     std::vector<std::string>* labels,
                                     std::optional<GeoOrigin>* origin_used) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(path + ": a directory, not a tree-line GeoJSON");
  }
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw std::invalid_argument(path +
                                ": cannot open the tree-line GeoJSON (missing or unreadable)");
  json doc;
  try {
    doc = json::parse(f);
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON (" + e.what() + ")");
  }
  std::vector<Polyline2D> raw;
  std::vector<std::string> raw_labels;
  try {
    std::vector<json> features;
    if (doc.is_object() && doc.value("type", "") == "FeatureCollection" &&
        doc.contains("features")) {
      for (const auto& ft : doc["features"]) features.push_back(ft);
    } else if (doc.is_object() && doc.value("type", "") == "Feature") {
      features.push_back(doc);
    } else if (doc.is_object() && doc.contains("coordinates")) {
      features.push_back(
          json{{"type", "Feature"}, {"properties", json::object()}, {"geometry", doc}});
    } else {
      throw std::invalid_argument(path + ": not a GeoJSON FeatureCollection, Feature or geometry");
    }
    for (std::size_t k = 0; k < features.size(); ++k) {
      const json& ft = features[k];
      if (!ft.contains("geometry") || !ft["geometry"].is_object()) continue;
      const json props = ft.contains("properties") && ft["properties"].is_object()
                             ? ft["properties"]
                             : json::object();
      if (!options.required_property.empty() && !props.contains(options.required_property))
        continue;
      const std::string type = ft["geometry"].value("type", "");
      std::vector<json> parts;
      if (type == "LineString") {
        parts.push_back(ft["geometry"].at("coordinates"));
      } else if (type == "MultiLineString") {
        for (const auto& p : ft["geometry"].at("coordinates")) parts.push_back(p);
      } else {
        continue;  // points, polygons: not tree lines
      }
      std::string label;
      if (!options.label_property.empty() && props.contains(options.label_property)) {
        const json& v = props[options.label_property];
        label = v.is_string() ? v.get<std::string>() : v.dump();
      }
      for (const auto& part : parts) {
        Polyline2D line;
        for (const auto& c : part) {
          if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number()) {
            throw std::invalid_argument(path + ": feature " + std::to_string(k) +
                                        ": a coordinate must be an array of two numbers");
          }
          const Eigen::Vector2d p(c[0].get<double>(), c[1].get<double>());
          if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
            throw std::invalid_argument(path + ": feature " + std::to_string(k) +
                                        ": a coordinate is not finite or beyond 1e9 m");
          }
          if (line.empty() || (p - line.back()).norm() > 0.0) line.push_back(p);
        }
        if (line.size() < 2) continue;  // a degenerate line carries no direction
        raw.push_back(std::move(line));
        raw_labels.push_back(label);
      }
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": malformed GeoJSON (" + e.what() + ")");
  }
  if (raw.empty()) {
    throw std::invalid_argument(path + ": no tree lines (LineString features" +
                                (options.required_property.empty()
                                     ? std::string()
                                     : " with property '" + options.required_property + "'") +
                                ") in the file");
  }
  bool geographic = options.coordinates == GeoJsonCoordinates::kWgs84;
  if (options.coordinates == GeoJsonCoordinates::kAuto) {
    if (doc.contains("crs") && doc["crs"].is_object()) {
      const std::string name =
          doc["crs"].contains("properties") ? doc["crs"]["properties"].value("name", "") : "";
      geographic =
          name.find("CRS84") != std::string::npos || name.find("4326") != std::string::npos;
    } else {
      Eigen::Vector2d lo = raw.front().front(), hi = lo;
      for (const auto& l : raw) {
        for (const auto& p : l) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
      }
      geographic = lo.x() >= -180.0 && hi.x() <= 180.0 && lo.y() >= -90.0 && hi.y() <= 90.0 &&
                   (hi - lo).maxCoeff() < 1.0;
    }
  }
  if (geographic) {
    GeoOrigin o0;
    if (options.origin) {
      o0 = *options.origin;
    } else {
      double sx = 0.0, sy = 0.0;
      std::size_t n = 0;
      for (const auto& l : raw) {
        for (const auto& p : l) {
          sx += p.x();
          sy += p.y();
          ++n;
        }
      }
      o0 = {sx / n, sy / n};
    }
    for (auto& l : raw) {
      for (auto& p : l) {
        if (std::abs(p.y()) > 90.0 || std::abs(p.x()) > 180.0) {
          throw std::invalid_argument(path + ": coordinate (" + std::to_string(p.x()) + ", " +
                                      std::to_string(p.y()) +
                                      ") is not a WGS84 longitude/latitude");
        }
        p = lonlat_to_local(p.x(), p.y(), o0);
      }
    }
    if (origin_used) *origin_used = o0;
  } else if (origin_used) {
    *origin_used = std::nullopt;
  }
  std::vector<TreeRow> rows;
  for (auto& l : raw) rows.push_back({std::move(l), {}});
  if (labels) *labels = std::move(raw_labels);
  return rows;
}

}  // namespace

std::vector<Trunk> extract_poles(const OccupancyGrid& grid, const PoleConfig& config) {
  const auto& g = grid.geometry;
  if (g.width <= 0 || g.height <= 0 || grid.data.size() != g.size()) {
    throw std::invalid_argument(
        "extract_poles: the occupancy grid is empty or its data does not match its size");
  }
  if (!(g.resolution_m > 0.0))
    throw std::invalid_argument("extract_poles: grid resolution must be positive");
  if (!(config.min_radius_m >= 0.0 && config.max_radius_m > config.min_radius_m)) {
    throw std::invalid_argument("extract_poles: need 0 <= min_radius_m < max_radius_m");
  }
  if (config.merge_m < 0.0 || config.isolation_m < 0.0 || config.max_elongation < 1.0) {
    throw std::invalid_argument(
        "extract_poles: merge_m and isolation_m must be >= 0, max_elongation >= 1");
  }
  const double res = g.resolution_m;
  cv::Mat occ(g.height, g.width, CV_8U, cv::Scalar(0));
  cv::Mat unknown(g.height, g.width, CV_8U, cv::Scalar(0));
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const std::int8_t v = grid.at(c, r);
      if (v >= config.occupied_min) occ.at<std::uint8_t>(r, c) = 1;
      if (v < 0) unknown.at<std::uint8_t>(r, c) = 1;
    }
  }
  cv::Mat merged = occ.clone();
  const int merge_px = static_cast<int>(std::floor(0.5 * config.merge_m / res));
  if (merge_px > 0) {
    const cv::Mat k =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * merge_px + 1, 2 * merge_px + 1));
    cv::dilate(occ, merged, k);
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(merged, labels, stats, centroids, 8, CV_32S);
  const int iso_px = static_cast<int>(std::ceil(config.isolation_m / res));
  const int max_px = static_cast<int>(std::ceil(2.0 * config.max_radius_m / res)) + 2 * merge_px;
  std::vector<Trunk> poles;
  for (int l = 1; l < n; ++l) {
    const int x0 = stats.at<int>(l, cv::CC_STAT_LEFT), y0 = stats.at<int>(l, cv::CC_STAT_TOP);
    const int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
    if (w > max_px || h > max_px) continue;  // walls, hedges, buildings
    // The blob's own occupied cells.
    double sx = 0.0, sy = 0.0;
    int area = 0, bx0 = x0 + w, bx1 = x0 - 1, by0 = y0 + h, by1 = y0 - 1;
    for (int r = y0; r < y0 + h; ++r) {
      for (int c = x0; c < x0 + w; ++c) {
        if (labels.at<int>(r, c) != l || !occ.at<std::uint8_t>(r, c)) continue;
        sx += c;
        sy += r;
        ++area;
        bx0 = std::min(bx0, c);
        bx1 = std::max(bx1, c);
        by0 = std::min(by0, r);
        by1 = std::max(by1, r);
      }
    }
    if (area == 0) continue;
    const int bw = bx1 - bx0 + 1, bh = by1 - by0 + 1;
    const double half_extent = 0.5 * std::max(bw, bh) * res;
    const double radius = std::max(0.5 * res, std::sqrt(area / kPi) * res);
    if (half_extent > config.max_radius_m || radius < config.min_radius_m) continue;
    if (std::max(bw, bh) > config.max_elongation * std::min(bw, bh) + 1) continue;
    // Surroundings: no other occupied cell within isolation_m, little unknown.
    int others = 0, ring = 0, ring_unknown = 0;
    for (int r = std::max(0, by0 - iso_px); r <= std::min(g.height - 1, by1 + iso_px); ++r) {
      for (int c = std::max(0, bx0 - iso_px); c <= std::min(g.width - 1, bx1 + iso_px); ++c) {
        if (labels.at<int>(r, c) == l) continue;
        ++ring;
        if (occ.at<std::uint8_t>(r, c)) ++others;
        if (unknown.at<std::uint8_t>(r, c)) ++ring_unknown;
      }
    }
    if (others > 0) continue;
    if (ring > 0 && ring_unknown > config.max_unknown_fraction * ring) continue;
    Trunk t;
    t.center_m = {g.origin_x_m + (sx / area + 0.5) * res, g.origin_y_m + (sy / area + 0.5) * res};
    t.radius_m = radius;
    t.points = area;
    poles.push_back(t);
  }
  return poles;
}

}  // namespace agronav
