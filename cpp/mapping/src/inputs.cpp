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
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agronav/core/csv.hpp"
#include "agronav/core/util.hpp"
#include "open_input.hpp"

namespace agronav {
namespace {

using json = nlohmann::json;
constexpr double kMaxCoordinate = 1e9;  // [m]; beyond, lengths and areas overflow downstream

std::vector<Trunk> read_trees(const std::string& path);
std::vector<TreeRow> read_tree_lines(const std::string& path, const TreeLinesOptions& options,
                                     std::vector<std::string>* labels,
                                     std::optional<GeoOrigin>* origin_used);

}  // namespace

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
  std::ifstream f = detail::open_input(path, "tree CSV");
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
    if (cp >= 0) t.points = csv::count(row, cp, "points", path);
    trees.push_back(t);
  }
  if (trees.empty()) throw std::invalid_argument(path + ": the tree CSV holds no tree positions");
  return trees;
}

json read_geojson(const std::string& path) {
  std::ifstream f = detail::open_input(path, "tree-line GeoJSON");
  try {
    return json::parse(f);
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON (" + e.what() + ")");
  }
}

/// The features of a FeatureCollection, a Feature, or a bare geometry as one feature.
std::vector<json> features_of(const json& doc, const std::string& path) {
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
  return features;
}

/// The tree lines of a file as read, in its coordinates, each with its label.
struct RawLines {
  std::vector<Polyline2D> lines;
  std::vector<std::string> labels;
};

/// One part of a (Multi)LineString without repeated points; `where` names the feature.
Polyline2D line_of(const json& part, const std::string& where) {
  Polyline2D line;
  for (const auto& c : part) {
    if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number()) {
      throw std::invalid_argument(where + ": a coordinate must be an array of two numbers");
    }
    const Eigen::Vector2d p(c[0].get<double>(), c[1].get<double>());
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw std::invalid_argument(where + ": a coordinate is not finite or beyond 1e9 m");
    }
    if (line.empty() || (p - line.back()).norm() > 0.0) line.push_back(p);
  }
  return line;
}

/// Appends the tree lines of feature number k to `raw`.
void add_feature_lines(const json& ft, std::size_t k, const std::string& path,
                       const TreeLinesOptions& options, RawLines* raw) {
  if (!ft.contains("geometry") || !ft["geometry"].is_object()) return;
  const json props =
      ft.contains("properties") && ft["properties"].is_object() ? ft["properties"] : json::object();
  if (!options.required_property.empty() && !props.contains(options.required_property)) return;
  const std::string type = ft["geometry"].value("type", "");
  std::vector<json> parts;
  if (type == "LineString") {
    parts.push_back(ft["geometry"].at("coordinates"));
  } else if (type == "MultiLineString") {
    for (const auto& p : ft["geometry"].at("coordinates")) parts.push_back(p);
  } else {
    return;  // points, polygons: not tree lines
  }
  // The row's id in the source: the label property, else the Feature's id, else properties.id.
  const json* id = nullptr;
  if (!options.label_property.empty()) {
    if (props.contains(options.label_property)) id = &props[options.label_property];
  } else if (ft.contains("id") && !ft["id"].is_null()) {
    id = &ft["id"];
  } else if (props.contains("id") && !props["id"].is_null()) {
    id = &props["id"];
  }
  const std::string label = !id ? "" : id->is_string() ? id->get<std::string>() : id->dump();
  for (const auto& part : parts) {
    Polyline2D line = line_of(part, path + ": feature " + std::to_string(k));
    if (line.size() < 2) continue;  // a degenerate line carries no direction
    raw->lines.push_back(std::move(line));
    raw->labels.push_back(label);
  }
}

RawLines tree_lines_of(const json& doc, const std::string& path,
                       const TreeLinesOptions& options) {
  RawLines raw;
  try {
    const std::vector<json> features = features_of(doc, path);
    for (std::size_t k = 0; k < features.size(); ++k) {
      add_feature_lines(features[k], k, path, options, &raw);
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": malformed GeoJSON (" + e.what() + ")");
  }
  if (raw.lines.empty()) {
    throw std::invalid_argument(path + ": no tree lines (LineString features" +
                                (options.required_property.empty()
                                     ? std::string()
                                     : " with property '" + options.required_property + "'") +
                                ") in the file");
  }
  return raw;
}

/// Whether the lines are WGS84 longitudes and latitudes: as the options say, else as the file's
/// crs names, else when they all lie within one degree.
bool is_geographic(const json& doc, const std::vector<Polyline2D>& raw,
                   GeoJsonCoordinates coordinates) {
  if (coordinates != GeoJsonCoordinates::kAuto) return coordinates == GeoJsonCoordinates::kWgs84;
  if (doc.contains("crs") && doc["crs"].is_object()) {
    const std::string name =
        doc["crs"].contains("properties") ? doc["crs"]["properties"].value("name", "") : "";
    return name.find("CRS84") != std::string::npos || name.find("4326") != std::string::npos;
  }
  Eigen::Vector2d lo = raw.front().front(), hi = lo;
  for (const auto& l : raw) {
    for (const auto& p : l) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  return lo.x() >= -180.0 && hi.x() <= 180.0 && lo.y() >= -90.0 && hi.y() <= 90.0 &&
         (hi - lo).maxCoeff() < 1.0;
}

/// The mean of the lines' points as an origin.
GeoOrigin mean_lonlat(const std::vector<Polyline2D>& raw) {
  double sx = 0.0, sy = 0.0;
  std::size_t n = 0;
  for (const auto& l : raw) {
    for (const auto& p : l) {
      sx += p.x();
      sy += p.y();
      ++n;
    }
  }
  return {sx / n, sy / n};
}

/// Turns the lines from longitude/latitude into local metres about `origin`.
void to_local_metres(const std::string& path, const GeoOrigin& origin,
                     std::vector<Polyline2D>* raw) {
  for (auto& l : *raw) {
    for (auto& p : l) {
      if (std::abs(p.y()) > 90.0 || std::abs(p.x()) > 180.0) {
        const bool swapped = std::abs(p.x()) <= 90.0 && std::abs(p.y()) <= 180.0;
        throw std::invalid_argument(
            path + ": coordinate (" + detail::format_double(p.x()) + ", " +
            detail::format_double(p.y()) + ") is not a WGS84 longitude/latitude" +
            (swapped ? std::string("; GeoJSON positions are [longitude, latitude] (RFC 7946), "
                                   "the file looks like [latitude, longitude]")
                     : std::string()));
      }
      p = lonlat_to_local(p.x(), p.y(), origin);
    }
  }
}

constexpr double kMaxOriginDistanceM = 100e3;  // an origin farther from the lines is a mistake

/// Throws when `origin` lies more than kMaxOriginDistanceM from the mean of the lines, with a hint
/// when swapping the origin's, or the file's, longitude and latitude would bring them together.
void check_origin_near(const std::string& path, const GeoOrigin& origin,
                       const std::vector<Polyline2D>& raw) {
  const GeoOrigin mean = mean_lonlat(raw);
  auto distance_m = [](const GeoOrigin& a, const GeoOrigin& b) {
    return lonlat_to_local(a.lon_deg, a.lat_deg, b).norm();
  };
  const double d = distance_m(mean, origin);
  if (d <= kMaxOriginDistanceM) return;
  auto km = [](double m) { return std::to_string(static_cast<long long>(std::round(m / 1e3))); };
  std::string msg = path + ": the origin (longitude " + detail::format_double(origin.lon_deg) +
                    ", latitude " + detail::format_double(origin.lat_deg) + ") lies " + km(d) +
                    " km from the tree lines (their mean: longitude " +
                    detail::format_double(mean.lon_deg) + ", latitude " +
                    detail::format_double(mean.lat_deg) + "); give an origin on the farm";
  const GeoOrigin swapped{origin.lat_deg, origin.lon_deg};
  const GeoOrigin mean_swapped{mean.lat_deg, mean.lon_deg};
  if ((std::abs(swapped.lat_deg) <= 90.0 && distance_m(mean, swapped) <= kMaxOriginDistanceM) ||
      (std::abs(mean_swapped.lat_deg) <= 90.0 &&
       distance_m(mean_swapped, origin) <= kMaxOriginDistanceM)) {
    msg += "; longitude and latitude look swapped, in the origin or in the file: the origin is "
           "LON,LAT (longitude first; swapped it would be " +
           detail::format_double(swapped.lon_deg) + "," + detail::format_double(swapped.lat_deg) +
           ") and GeoJSON positions are [longitude, latitude] (RFC 7946)";
  }
  throw std::invalid_argument(msg);
}

std::vector<TreeRow> read_tree_lines(const std::string& path, const TreeLinesOptions& options,
                                     std::vector<std::string>* labels,
                                     std::optional<GeoOrigin>* origin_used) {
  if (options.origin) validate_geo_origin(*options.origin, path + ": the origin");
  const json doc = read_geojson(path);
  RawLines raw = tree_lines_of(doc, path, options);
  if (is_geographic(doc, raw.lines, options.coordinates)) {
    if (options.origin) check_origin_near(path, *options.origin, raw.lines);
    const GeoOrigin o0 = options.origin ? *options.origin : mean_lonlat(raw.lines);
    to_local_metres(path, o0, &raw.lines);
    if (origin_used) *origin_used = o0;
  } else if (origin_used) {
    *origin_used = std::nullopt;
  }
  std::vector<TreeRow> rows;
  for (std::size_t k = 0; k < raw.lines.size(); ++k) {
    rows.push_back({std::move(raw.lines[k]), {}, raw.labels[k]});
  }
  if (labels) *labels = std::move(raw.labels);
  return rows;
}

void check_pole_input(const OccupancyGrid& grid, const PoleConfig& config) {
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
}

/// The occupied blobs of a grid: which cells are occupied and unknown, and the connected
/// components of the occupied cells after merging those within merge_m.
struct PoleScan {
  cv::Mat occ, unknown;  // 1 where occupied, where unknown
  cv::Mat labels, stats;
  int components = 0;  // label 0 is the background
  int merge_px = 0;
};

PoleScan scan_poles(const OccupancyGrid& grid, const PoleConfig& config) {
  const auto& g = grid.geometry;
  PoleScan s;
  s.occ = cv::Mat(g.height, g.width, CV_8U, cv::Scalar(0));
  s.unknown = cv::Mat(g.height, g.width, CV_8U, cv::Scalar(0));
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const std::int8_t v = grid.at(c, r);
      if (v >= config.occupied_min) s.occ.at<std::uint8_t>(r, c) = 1;
      if (v < 0) s.unknown.at<std::uint8_t>(r, c) = 1;
    }
  }
  cv::Mat merged = s.occ.clone();
  s.merge_px = static_cast<int>(std::floor(0.5 * config.merge_m / g.resolution_m));
  if (s.merge_px > 0) {
    const cv::Mat k = cv::getStructuringElement(
        cv::MORPH_ELLIPSE, cv::Size(2 * s.merge_px + 1, 2 * s.merge_px + 1));
    cv::dilate(s.occ, merged, k);
  }
  cv::Mat centroids;
  s.components = cv::connectedComponentsWithStats(merged, s.labels, s.stats, centroids, 8, CV_32S);
  return s;
}

/// A component's own occupied cells: their count, the sums of their columns and rows, and their
/// bounding box [cells].
struct CellBlob {
  double sx = 0.0, sy = 0.0;
  int area = 0, bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;
};

CellBlob own_cells(const PoleScan& s, int l) {
  const int x0 = s.stats.at<int>(l, cv::CC_STAT_LEFT), y0 = s.stats.at<int>(l, cv::CC_STAT_TOP);
  const int w = s.stats.at<int>(l, cv::CC_STAT_WIDTH), h = s.stats.at<int>(l, cv::CC_STAT_HEIGHT);
  CellBlob b;
  b.bx0 = x0 + w;
  b.bx1 = x0 - 1;
  b.by0 = y0 + h;
  b.by1 = y0 - 1;
  for (int r = y0; r < y0 + h; ++r) {
    for (int c = x0; c < x0 + w; ++c) {
      if (s.labels.at<int>(r, c) != l || !s.occ.at<std::uint8_t>(r, c)) continue;
      b.sx += c;
      b.sy += r;
      ++b.area;
      b.bx0 = std::min(b.bx0, c);
      b.bx1 = std::max(b.bx1, c);
      b.by0 = std::min(b.by0, r);
      b.by1 = std::max(b.by1, r);
    }
  }
  return b;
}

/// Surroundings: no other occupied cell within iso_px of the blob, little unknown.
bool isolated(const PoleScan& s, int l, const CellBlob& b, int iso_px,
              double max_unknown_fraction) {
  int others = 0, ring = 0, ring_unknown = 0;
  for (int r = std::max(0, b.by0 - iso_px); r <= std::min(s.occ.rows - 1, b.by1 + iso_px); ++r) {
    for (int c = std::max(0, b.bx0 - iso_px); c <= std::min(s.occ.cols - 1, b.bx1 + iso_px); ++c) {
      if (s.labels.at<int>(r, c) == l) continue;
      ++ring;
      if (s.occ.at<std::uint8_t>(r, c)) ++others;
      if (s.unknown.at<std::uint8_t>(r, c)) ++ring_unknown;
    }
  }
  if (others > 0) return false;
  return !(ring > 0 && ring_unknown > max_unknown_fraction * ring);
}

/// The pole that component l is, if it is small, round and isolated.
std::optional<Trunk> pole_of(const PoleScan& s, int l, const OccupancyGrid& grid,
                             const PoleConfig& config) {
  const auto& g = grid.geometry;
  const double res = g.resolution_m;
  const int iso_px = static_cast<int>(std::ceil(config.isolation_m / res));
  const int max_px = static_cast<int>(std::ceil(2.0 * config.max_radius_m / res)) + 2 * s.merge_px;
  const int w = s.stats.at<int>(l, cv::CC_STAT_WIDTH), h = s.stats.at<int>(l, cv::CC_STAT_HEIGHT);
  if (w > max_px || h > max_px) return std::nullopt;  // walls, hedges, buildings
  const CellBlob b = own_cells(s, l);
  if (b.area == 0) return std::nullopt;
  const int bw = b.bx1 - b.bx0 + 1, bh = b.by1 - b.by0 + 1;
  const double half_extent = 0.5 * std::max(bw, bh) * res;
  const double radius = std::max(0.5 * res, std::sqrt(b.area / kPi) * res);
  if (half_extent > config.max_radius_m || radius < config.min_radius_m) return std::nullopt;
  if (std::max(bw, bh) > config.max_elongation * std::min(bw, bh) + 1) return std::nullopt;
  if (!isolated(s, l, b, iso_px, config.max_unknown_fraction)) return std::nullopt;
  Trunk t;
  t.center_m = {g.origin_x_m + (b.sx / b.area + 0.5) * res,
                g.origin_y_m + (b.sy / b.area + 0.5) * res};
  t.radius_m = radius;
  t.points = b.area;
  return t;
}

}  // namespace

std::vector<Trunk> extract_poles(const OccupancyGrid& grid, const PoleConfig& config) {
  check_pole_input(grid, config);
  const PoleScan scan = scan_poles(grid, config);
  std::vector<Trunk> poles;
  for (int l = 1; l < scan.components; ++l) {
    if (auto pole = pole_of(scan, l, grid, config)) poles.push_back(*pole);
  }
  return poles;
}

}  // namespace agronav
