// SPDX-License-Identifier: Apache-2.0
// Nav2 map_server maps (YAML + image) with map_server's pixel semantics; images are decoded by
// image_read.cpp and written by OpenCV.
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "agronav/core/io.hpp"
#include "agronav/core/util.hpp"
#include "image_read.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;
using detail::format_double;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("map file '" + path + "': " + what);
}

template <typename T>
T scalar(const YAML::Node& doc, const char* key, const std::string& path) {
  try {
    return doc[key].as<T>();
  } catch (const YAML::Exception&) {
    fail(path, std::string("'") + key + "' is not a valid value: '" + doc[key].Scalar() + "'");
  }
}

// map_server's pixel → occupancy rule (nav2_map_server map_io since the 2025 Eigen rewrite):
// `gray` is the 8-bit intensity; thresholds compare with >= and <= in float; any alpha below 255
// is unknown in trinary and scale modes; raw keeps 0..100 and makes the rest unknown.
std::int8_t pixel_to_occupancy(int gray, int alpha, const MapMetadata& m) {
  if (m.mode == MapMode::kRaw) {
    return gray <= 100 ? static_cast<std::int8_t>(gray) : occupancy::kUnknown;
  }
  if (alpha < 255) return occupancy::kUnknown;
  const float shade = static_cast<float>(gray) / 255.0f;
  const float occ = m.negate ? shade : 1.0f - shade;
  const auto occ_t = static_cast<float>(m.occupied_thresh);
  const auto free_t = static_cast<float>(m.free_thresh);
  if (occ >= occ_t) return occupancy::kOccupied;
  if (occ <= free_t) return occupancy::kFree;
  if (m.mode == MapMode::kScale) {
    return static_cast<std::int8_t>(std::round((occ - free_t) / (occ_t - free_t) * 100.0f));
  }
  return occupancy::kUnknown;
}

// 8-bit intensity of one pixel of an 8- or 16-bit image with 1–4 channels (BGR order for colour),
// as GraphicsMagick's grayscale conversion: Rec. 601 luma for colour images.
void pixel_gray_alpha(const cv::Mat& img, int r, int c, int* gray, int* alpha) {
  const int ch = img.channels();
  double v[4] = {0, 0, 0, 255};
  for (int k = 0; k < ch; ++k) {
    v[k] = img.depth() == CV_8U ? img.ptr<std::uint8_t>(r)[c * ch + k]
                                : img.ptr<std::uint16_t>(r)[c * ch + k] / 257.0;
  }
  double g = v[0];
  double a = 255.0;
  if (ch == 2) {
    a = v[1];
  } else if (ch >= 3) {
    g = 0.114 * v[0] + 0.587 * v[1] + 0.299 * v[2];
    if (ch == 4) a = v[3];
  }
  *gray = static_cast<int>(std::lround(g));
  *alpha = static_cast<int>(std::lround(a));
}

}  // namespace

const char* to_string(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

MapMode map_mode_from_string(const std::string& s) {
  if (s == "trinary") return MapMode::kTrinary;
  if (s == "scale") return MapMode::kScale;
  if (s == "raw") return MapMode::kRaw;
  throw std::invalid_argument("map mode '" + s + "' is not one of trinary, scale, raw");
}

namespace {

/// The map YAML a path names: the file itself, or map.yaml in a directory.
fs::path map_yaml_path(const std::string& yaml_or_dir) {
  std::error_code ec;
  fs::path yaml_path(yaml_or_dir);
  if (fs::is_directory(yaml_path, ec)) yaml_path /= "map.yaml";
  const std::string path = yaml_path.string();
  if (!fs::exists(yaml_path, ec)) fail(path, "no such file");
  if (!fs::is_regular_file(yaml_path, ec)) fail(path, "not a regular file");
  return yaml_path;
}

YAML::Node load_map_yaml(const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail(path, std::string("not valid YAML: ") + e.what());
  }
  if (!doc.IsMap()) fail(path, "not a YAML mapping of map_server keys");
  for (const char* key : {"image", "resolution", "origin"}) {
    if (!doc[key]) fail(path, std::string("missing required key '") + key + "'");
  }
  return doc;
}

void read_origin(const YAML::Node& doc, const std::string& path, MapMetadata* m) {
  const YAML::Node origin = doc["origin"];
  if (!origin.IsSequence() || origin.size() != 3) fail(path, "origin must be a list [x, y, yaw]");
  try {
    m->origin_x_m = origin[0].as<double>();
    m->origin_y_m = origin[1].as<double>();
    m->origin_yaw_rad = origin[2].as<double>();
  } catch (const YAML::Exception&) {
    fail(path, "origin must hold three numbers [x, y, yaw]");
  }
  if (!std::isfinite(m->origin_x_m) || !std::isfinite(m->origin_y_m) ||
      !std::isfinite(m->origin_yaw_rad)) {
    fail(path, "origin holds a value that is not finite");
  }
  if (std::abs(m->origin_x_m) > 1e9 || std::abs(m->origin_y_m) > 1e9) {
    fail(path, "origin lies farther than 1e9 m from the map frame's zero");
  }
  if (std::abs(m->origin_yaw_rad) > 1e-9) {
    fail(path, "origin yaw must be 0 (rotated map_server maps are not supported)");
  }
}

/// The map_server keys of a map YAML, checked.
MapMetadata metadata_of(const YAML::Node& doc, const std::string& path) {
  MapMetadata m;
  m.image = scalar<std::string>(doc, "image", path);
  m.resolution_m = scalar<double>(doc, "resolution", path);
  if (!(std::isfinite(m.resolution_m) && m.resolution_m > 0.0 && m.resolution_m <= 1000.0)) {
    fail(path, "resolution must be a positive number of metres per pixel, at most 1000, got " +
                   doc["resolution"].Scalar());
  }
  read_origin(doc, path, &m);
  if (doc["negate"]) {
    const std::string v = doc["negate"].Scalar();
    if (v == "0" || v == "false" || v == "False") {
      m.negate = false;
    } else if (v == "1" || v == "true" || v == "True") {
      m.negate = true;
    } else {
      fail(path, "negate must be 0 or 1, got '" + v + "'");
    }
  }
  if (doc["occupied_thresh"]) m.occupied_thresh = scalar<double>(doc, "occupied_thresh", path);
  if (doc["free_thresh"]) m.free_thresh = scalar<double>(doc, "free_thresh", path);
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= m.occupied_thresh && m.occupied_thresh <= 1.0)) {
    fail(path, "thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1");
  }
  if (doc["mode"]) {
    try {
      m.mode = map_mode_from_string(scalar<std::string>(doc, "mode", path));
    } catch (const std::invalid_argument& e) {
      fail(path, e.what());
    }
  }
  return m;
}

/// The decoded image of a map YAML (`image` relative to the YAML's folder), checked before and
/// after decoding.
cv::Mat read_map_image(const fs::path& yaml_path, const std::string& image_key,
                       const std::string& path) {
  std::error_code ec;
  fs::path image_path(image_key);
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  const std::string image = image_path.string();
  if (!fs::exists(image_path, ec)) {
    fail(path, "its image '" + image + "' does not exist");
  }
  if (!fs::is_regular_file(image_path, ec)) fail(path, "its image '" + image + "' is not a file");
  try {
    return detail::read_map_image_file(image, input_limits().max_grid_cells);
  } catch (const detail::ImageError& e) {
    fail(path, "its image '" + image + "' " + e.what());
  }
}

OccupancyGrid grid_of(const cv::Mat& img, const MapMetadata& m) {
  OccupancyGrid grid;
  grid.geometry.width = img.cols;
  grid.geometry.height = img.rows;
  grid.geometry.resolution_m = m.resolution_m;
  grid.geometry.origin_x_m = m.origin_x_m;
  grid.geometry.origin_y_m = m.origin_y_m;
  grid.geometry.origin_yaw_rad = m.origin_yaw_rad;
  grid.data.assign(grid.geometry.size(), occupancy::kUnknown);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      int gray = 0, alpha = 255;
      pixel_gray_alpha(img, r, c, &gray, &alpha);
      grid.at(c, img.rows - 1 - r) = pixel_to_occupancy(gray, alpha, m);  // image row 0 is the top
    }
  }
  return grid;
}

OccupancyGrid read_nav2(const std::string& yaml_or_dir, MapMetadata* metadata) {
  const fs::path yaml_path = map_yaml_path(yaml_or_dir);
  const std::string path = yaml_path.string();
  const MapMetadata m = metadata_of(load_map_yaml(path), path);
  OccupancyGrid grid = grid_of(read_map_image(yaml_path, m.image, path), m);
  if (metadata) *metadata = m;
  return grid;
}

}  // namespace

OccupancyGrid read_nav2_map(const std::string& yaml_or_dir, MapMetadata* metadata) {
  return detail::guard_file("map file", yaml_or_dir,
                            [&] { return read_nav2(yaml_or_dir, metadata); });
}

void write_nav2_map(const std::string& yaml_path, const OccupancyGrid& grid,
                    const MapWriteOptions& options) {
  const fs::path yp(yaml_path);
  if (yp.extension() != ".yaml") {
    throw std::invalid_argument("map YAML path '" + yaml_path + "' must end in .yaml");
  }
  if (grid.data.size() != grid.geometry.size() || grid.geometry.size() == 0) {
    throw std::invalid_argument("cannot write map '" + yaml_path +
                                "': the grid is empty or its data does not match its size");
  }
  if (options.image_extension != ".pgm" && options.image_extension != ".png") {
    throw std::invalid_argument("map image extension '" + options.image_extension +
                                "' is not .pgm or .png");
  }
  using Mode = MapWriteOptions::Mode;
  Mode mode = options.mode;
  if (mode == Mode::kAuto) {
    mode = Mode::kTrinary;
    for (const std::int8_t v : grid.data) {
      if (v != occupancy::kFree && v != occupancy::kOccupied && v != occupancy::kUnknown) {
        mode = Mode::kRaw;
        break;
      }
    }
  }
  if (mode == Mode::kScale && options.image_extension != ".png") {
    throw std::invalid_argument("map '" + yaml_path +
                                "': scale mode needs a .png image (unknown cells are transparent)");
  }
  const int w = grid.geometry.width, h = grid.geometry.height;
  const int free_int = static_cast<int>(std::rint(options.free_thresh * 100.0));
  const int occ_int = static_cast<int>(std::rint(options.occupied_thresh * 100.0));
  cv::Mat img(h, w, mode == Mode::kScale ? CV_8UC2 : CV_8UC1);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int v = grid.at(c, h - 1 - r);
      const bool known = v >= 0 && v <= 100;
      switch (mode) {
        case Mode::kTrinary: {
          std::uint8_t px = 205;
          if (known && v <= free_int)
            px = 254;
          else if (known && v >= occ_int)
            px = 0;
          img.at<std::uint8_t>(r, c) = px;
          break;
        }
        case Mode::kScale: {
          auto& px = img.at<cv::Vec2b>(r, c);
          px[0] = known ? static_cast<std::uint8_t>(std::rint((100.0 - v) / 100.0 * 255.0)) : 128;
          px[1] = known ? 255 : 0;
          break;
        }
        default:
          img.at<std::uint8_t>(r, c) = known ? static_cast<std::uint8_t>(v) : 255;
          break;
      }
    }
  }
  const std::string image_name = yp.stem().string() + options.image_extension;
  const fs::path image_path = yp.parent_path() / image_name;
  if (mode == Mode::kScale) {
    cv::Mat bgra;
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    cv::merge(std::vector<cv::Mat>{ch[0], ch[0], ch[0], ch[1]}, bgra);
    img = bgra;
  }
  bool ok = false;
  try {
    ok = cv::imwrite(image_path.string(), img);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("cannot write map image '" + image_path.string() + "'");

  // As map_saver: a trinary image (254 free, 205 unknown, 0 occupied) is described with the
  // thresholds 0.65 / 0.196, under which it reads back exactly; other modes keep the options'.
  const double yaml_occ = mode == Mode::kTrinary ? 0.65 : options.occupied_thresh;
  const double yaml_free = mode == Mode::kTrinary ? 0.196 : options.free_thresh;
  const char* mode_name = mode == Mode::kTrinary ? "trinary"
                          : mode == Mode::kScale ? "scale"
                                                 : "raw";
  YAML::Emitter yaml;
  yaml << YAML::BeginMap << YAML::Key << "image" << YAML::Value << image_name << YAML::Key
       << "mode" << YAML::Value << mode_name << YAML::Key << "resolution" << YAML::Value
       << format_double(grid.geometry.resolution_m) << YAML::Key << "origin" << YAML::Value
       << YAML::Flow << YAML::BeginSeq << format_double(grid.geometry.origin_x_m)
       << format_double(grid.geometry.origin_y_m) << format_double(grid.geometry.origin_yaw_rad)
       << YAML::EndSeq << YAML::Key << "negate" << YAML::Value << 0 << YAML::Key
       << "occupied_thresh" << YAML::Value << format_double(yaml_occ) << YAML::Key
       << "free_thresh" << YAML::Value << format_double(yaml_free) << YAML::EndMap;
  std::ofstream out(yaml_path);
  out << yaml.c_str() << "\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write map YAML '" + yaml_path + "'");
}

void write_cost_image(const std::string& path, const CostMap& costmap) {
  const int w = costmap.geometry.width, h = costmap.geometry.height;
  if (costmap.data.size() != costmap.geometry.size() || w == 0 || h == 0) {
    throw std::invalid_argument("cannot write cost image '" + path +
                                "': the cost map is empty or inconsistent");
  }
  cv::Mat img(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) img.at<std::uint8_t>(r, c) = costmap.at(c, h - 1 - r);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("cannot write cost image '" + path + "'");
}

void write_cost_yaml(const std::string& yaml_path, const std::string& image_name,
                     const GridGeometry& geometry) {
  if (fs::path(yaml_path).extension() != ".yaml") {
    throw std::invalid_argument("cost map YAML path '" + yaml_path + "' must end in .yaml");
  }
  if (geometry.size() == 0) {
    throw std::invalid_argument("cannot write cost map YAML '" + yaml_path +
                                "': the geometry is empty");
  }
  // Pixel = cost, so occupancy p = gray / 255 (negate: 1). With free_thresh 0 and occupied_thresh
  // 254/255 the band between maps linearly onto 0..100: 100 * (c / 255) / (254 / 255) = 100 c / 254,
  // and lethal (254) lands on the threshold, which both comparison rules (>= now, > before) read
  // as 100. No cost falls on a .5 of that scale, so rint and round agree.
  YAML::Emitter yaml;
  yaml << YAML::BeginMap << YAML::Key << "image" << YAML::Value << image_name << YAML::Key
       << "mode" << YAML::Value << "scale" << YAML::Key << "resolution" << YAML::Value
       << format_double(geometry.resolution_m) << YAML::Key << "origin" << YAML::Value
       << YAML::Flow << YAML::BeginSeq << format_double(geometry.origin_x_m)
       << format_double(geometry.origin_y_m) << format_double(geometry.origin_yaw_rad)
       << YAML::EndSeq << YAML::Key << "negate" << YAML::Value << 1 << YAML::Key
       << "occupied_thresh" << YAML::Value << format_double(254.0 / 255.0) << YAML::Key
       << "free_thresh" << YAML::Value << format_double(0.0) << YAML::EndMap;
  std::ofstream out(yaml_path);
  out << yaml.c_str() << "\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write cost map YAML '" + yaml_path + "'");
}

namespace {

CostMap read_cost(const std::string& path, const GridGeometry& geometry) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument("cost image '" + path + "': no such file");
  }
  if (geometry.size() == 0 || geometry.size() > input_limits().max_grid_cells) {
    throw std::invalid_argument("cost image '" + path + "': the map's geometry is empty or over " +
                                "the grid-cell limit");
  }
  cv::Mat img;
  try {
    img = detail::read_map_image_file(path, input_limits().max_grid_cells);
  } catch (const detail::ImageError& e) {
    throw std::invalid_argument("cost image '" + path + "' " + e.what());
  }
  if (img.type() != CV_8UC1) {
    throw std::invalid_argument("cost image '" + path + "': not an 8-bit grayscale image");
  }
  if (img.cols != geometry.width || img.rows != geometry.height) {
    throw std::invalid_argument("cost image '" + path + "': size " + std::to_string(img.cols) +
                                "x" + std::to_string(img.rows) + " differs from the map's " +
                                std::to_string(geometry.width) + "x" +
                                std::to_string(geometry.height));
  }
  CostMap cm(geometry, cost::kUnknown);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) cm.at(c, img.rows - 1 - r) = img.at<std::uint8_t>(r, c);
  }
  return cm;
}

}  // namespace

CostMap read_cost_image(const std::string& path, const GridGeometry& geometry) {
  return detail::guard_file("cost image", path, [&] { return read_cost(path, geometry); });
}

}  // namespace agronav
