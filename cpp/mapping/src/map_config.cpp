// SPDX-License-Identifier: Apache-2.0
// MapConfig as YAML: one section per config struct, one key per member. The table of fields below
// is the only place that names them; the defaults come from the C++ structs.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/mapping/orchard_map.hpp"
#include "agronav/core/fields.hpp"
#include "agronav/core/util.hpp"

namespace agronav {
namespace {

using detail::format_double;

#if (defined(__x86_64__) || defined(__aarch64__)) && \
    (defined(__GLIBCXX__) || defined(_LIBCPP_VERSION))
// Every member of every config struct has a key in fields_of() below. These sizes (LP64) catch a
// member added to a struct but not to the table: add its key there, then update the size here.
static_assert(sizeof(GroundConfig) == 56, "GroundConfig changed: add the member to fields_of()");
static_assert(sizeof(TrunkDetectorConfig) == 280,
              "TrunkDetectorConfig changed: add the member to fields_of()");
static_assert(sizeof(RowFitConfig) == 48, "RowFitConfig changed: add the member to fields_of()");
static_assert(sizeof(GridConfig) == 112, "GridConfig changed: add the member to fields_of()");
static_assert(sizeof(GraphConfig) == 96, "GraphConfig changed: add the member to fields_of()");
static_assert(sizeof(PoleConfig) == 56, "PoleConfig changed: add the member to fields_of()");
static_assert(sizeof(MapConfig) == 592, "MapConfig changed: add the member to fields_of()");
#endif

enum class Kind { kDouble, kInt, kPolygon };

struct KeyField {
  const char* section;
  const char* key;
  Kind kind;
  void* value;
  double lo = 0.0;  ///< smallest allowed value (numbers)
  double hi = 0.0;  ///< largest allowed value (numbers)
  std::string name() const { return std::string(section) + "." + key; }
};

// Every member of every config struct, in dump order.
std::vector<KeyField> fields_of(MapConfig& c) {
  // Each number with the range it must lie in: beyond it a value means nothing physical, or asks
  // for unbounded work (an l_max_m of 1e-6 m bisects a corridor into millions of nodes).
  auto d = [](const char* s, const char* k, double lo, double hi, double& v) {
    return KeyField{s, k, Kind::kDouble, &v, lo, hi};
  };
  auto i = [](const char* s, const char* k, double lo, double hi, int& v) {
    return KeyField{s, k, Kind::kInt, &v, lo, hi};
  };
  TrunkDetectorConfig& t = c.trunks;
  RowFitConfig& r = c.rows;
  GridConfig& g = c.grid;
  GraphConfig& gr = c.graph;
  return {
      d("ground", "cell_m", 0.05, 100, t.ground.cell_m),
      d("ground", "max_slope", 0, 100, t.ground.max_slope),
      d("ground", "percentile", 0, 1, t.ground.percentile),
      i("ground", "min_points", 1, 1e6, t.ground.min_points),
      d("ground", "outlier_margin_m", 0, 1000, t.ground.outlier_margin_m),
      i("ground", "smoothing_passes", 0, 1000, t.ground.smoothing_passes),
      d("ground", "refine_band_m", 0, 100, t.ground.refine_band_m),
      d("trunks", "band_min_m", -100, 100, t.band_min_m),
      d("trunks", "band_max_m", -100, 100, t.band_max_m),
      d("trunks", "voxel_m", 0.001, 10, t.voxel_m),
      d("trunks", "cluster_tolerance_m", 0.001, 10, t.cluster_tolerance_m),
      i("trunks", "min_cluster_points", 1, 1e9, t.min_cluster_points),
      i("trunks", "max_cluster_points", 1, 2147483647, t.max_cluster_points),
      d("trunks", "min_radius_m", 0, 10, t.min_radius_m),
      d("trunks", "max_radius_m", 0, 10, t.max_radius_m),
      d("trunks", "max_footprint_m", 0.001, 100, t.max_footprint_m),
      d("trunks", "min_vertical_fraction", 0, 1, t.min_vertical_fraction),
      d("trunks", "circle_inlier_m", 0, 10, t.circle_inlier_m),
      d("trunks", "min_inlier_fraction", 0, 1, t.min_inlier_fraction),
      d("trunks", "max_fit_rmse_m", 0, 10, t.max_fit_rmse_m),
      i("trunks", "min_circle_inliers", 0, 1e6, t.min_circle_inliers),
      i("trunks", "min_arc_sectors", 0, 1e6, t.min_arc_sectors),
      d("trunks", "max_circle_offset", 0, 100, t.max_circle_offset),
      d("trunks", "blob_radius_m", 0, 1000, t.blob_radius_m),
      d("trunks", "blob_background_m", 0, 1000, t.blob_background_m),
      d("trunks", "blob_separation_m", 0, 1000, t.blob_separation_m),
      i("trunks", "blob_min_points", 0, 1e6, t.blob_min_points),
      d("trunks", "blob_sigma", 0, 100, t.blob_sigma),
      i("trunks", "blob_weak_points", 0, 1e6, t.blob_weak_points),
      d("trunks", "blob_weak_sigma", 0, 100, t.blob_weak_sigma),
      d("trunks", "blob_min_roundness", 0, 100, t.blob_min_roundness),
      i("trunks", "blob_min_levels", 0, 1e6, t.blob_min_levels),
      d("trunks", "row_offset_m", 0, 1000, t.row_offset_m),
      d("trunks", "row_spacing_tolerance", 0, 100, t.row_spacing_tolerance),
      d("trunks", "canopy_check_m", 0, 1000, t.canopy_check_m),
      d("trunks", "canopy_radius_m", 0, 1000, t.canopy_radius_m),
      d("trunks", "min_canopy_fraction", 0, 1, t.min_canopy_fraction),
      d("rows", "max_gap_m", 0.001, 10000, r.max_gap_m),
      d("rows", "max_lateral_m", 0.001, 100, r.max_lateral_m),
      i("rows", "min_trunks", 2, 1e6, r.min_trunks),
      d("rows", "max_segment_error_m", 0.0001, 100, r.max_segment_error_m),
      d("rows", "direction_radius_m", 0.001, 10000, r.direction_radius_m),
      d("rows", "min_trunk_distance_m", 0, 100, r.min_trunk_distance_m),
      d("grid", "resolution_m", 0.005, 100, g.resolution_m),
      d("grid", "obstacle_min_m", -100, 100, g.obstacle_min_m),
      d("grid", "obstacle_max_m", -100, 100, g.obstacle_max_m),
      d("grid", "max_ground_depth_m", 0, 100, g.max_ground_depth_m),
      d("grid", "margin_m", 0, 1000, g.margin_m),
      d("grid", "d_max_m", 0.001, 100, g.d_max_m),
      i("grid", "min_obstacle_points", 1, 255, g.min_obstacle_points),
      i("grid", "min_blob_points", 1, 1e9, g.min_blob_points),
      d("grid", "seen_dilation_m", 0, 100, g.seen_dilation_m),
      d("grid", "trunk_radius_m", 0.001, 100, g.trunk_radius_m),
      d("grid", "line_half_width_m", 0.001, 100, g.line_half_width_m),
      d("grid", "crop_margin_m", 0, 1000, g.crop_margin_m),
      d("grid", "seen_spacing_factor", 0, 1000, g.seen_spacing_factor),
      d("grid", "max_seen_radius_m", 0, 1000, g.max_seen_radius_m),
      d("grid", "max_hole_m2", 0, 1000, g.max_hole_m2),
      d("graph", "max_angle_deg", 0.001, 90, gr.max_angle_deg),
      d("graph", "min_separation_m", 0, 1000, gr.min_separation_m),
      d("graph", "max_separation_m", 0.001, 1000, gr.max_separation_m),
      d("graph", "d_node_m", 0.05, 1000, gr.d_node_m),
      d("graph", "omega_margin_m", 0, 100, gr.omega_margin_m),
      d("graph", "tau_row_m", 0, 1000, gr.tau_row_m),
      d("graph", "l_max_m", 0.01, 1000, gr.l_max_m),
      d("graph", "max_spacing_ratio", 1, 10, gr.max_spacing_ratio),
      d("graph", "connector_max_m", 0, 100000, gr.connector_max_m),
      KeyField{"graph", "driving_region", Kind::kPolygon, &gr.driving_region},
      d("poles", "min_radius_m", 0, 100, c.poles.min_radius_m),
      d("poles", "max_radius_m", 0.001, 100, c.poles.max_radius_m),
      i("poles", "occupied_min", 1, 100, c.poles.occupied_min),
      d("poles", "merge_m", 0, 100, c.poles.merge_m),
      d("poles", "isolation_m", 0, 100, c.poles.isolation_m),
      d("poles", "max_unknown_fraction", 0, 1, c.poles.max_unknown_fraction),
      d("poles", "max_elongation", 1, 1000, c.poles.max_elongation),
  };
}


std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

void parse_field(const KeyField& f, const YAML::Node& n, const std::string& where) {
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument(where + ": key '" + f.name() + "' " + what + ", got " +
                                scalar_text(n));
  };
  switch (f.kind) {
    case Kind::kDouble: {
      if (!n.IsScalar()) bad("must be a number");
      try {
        *static_cast<double*>(f.value) = n.as<double>();
      } catch (const YAML::Exception&) {
        bad("must be a number");
      }
      break;
    }
    case Kind::kInt: {
      if (!n.IsScalar()) bad("must be an integer");
      try {
        const long long v = n.as<long long>();
        if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
          bad("is out of range for an integer");
        }
        *static_cast<int*>(f.value) = static_cast<int>(v);
      } catch (const YAML::Exception&) {
        bad("must be an integer");
      }
      break;
    }
    case Kind::kPolygon: {
      auto* poly = static_cast<Polyline2D*>(f.value);
      poly->clear();
      if (n.IsNull()) break;
      if (!n.IsSequence()) bad("must be a list of [x, y] points");
      for (const YAML::Node& p : n) {
        if (!p.IsSequence() || p.size() != 2) bad("must be a list of [x, y] points");
        try {
          poly->emplace_back(p[0].as<double>(), p[1].as<double>());
        } catch (const YAML::Exception&) {
          bad("must be a list of [x, y] points (numbers)");
        }
      }
      break;
    }
  }
}

std::string range_text(const KeyField& f) {
  return "[" + format_double(f.lo) + ", " + format_double(f.hi) + "]";
}

void check_field(const KeyField& f, const std::string& where) {
  if (f.kind == Kind::kPolygon) {
    const auto& poly = *static_cast<const Polyline2D*>(f.value);
    if (poly.size() > 100000) {
      throw std::invalid_argument(where + ": key '" + f.name() + "' has more than 100000 points");
    }
    for (const auto& p : poly) {
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e9) {
        throw std::invalid_argument(where + ": key '" + f.name() +
                                    "' holds a point that is not finite or beyond 1e9 m");
      }
    }
    return;
  }
  const double v = f.kind == Kind::kDouble ? *static_cast<const double*>(f.value)
                                           : *static_cast<const int*>(f.value);
  if (!(v >= f.lo && v <= f.hi)) {  // also false for NaN
    throw std::invalid_argument(where + ": key '" + f.name() + "' must lie in " + range_text(f) +
                                ", got " + format_double(v));
  }
}

MapConfig parse_config(const std::string& yaml_text, const std::string& where);

}  // namespace

void validate_map_config(const MapConfig& config, const std::string& source) {
  MapConfig copy = config;
  const std::string where = "config '" + source + "'";
  for (const KeyField& f : fields_of(copy)) check_field(f, where);
  auto order = [&](double lo, const char* lo_name, double hi, const char* hi_name) {
    if (!(lo < hi)) {
      throw std::invalid_argument(where + ": key '" + lo_name + "' (" + format_double(lo) +
                                  ") must be below '" + hi_name + "' (" + format_double(hi) + ")");
    }
  };
  order(config.trunks.band_min_m, "trunks.band_min_m", config.trunks.band_max_m,
        "trunks.band_max_m");
  order(config.trunks.min_radius_m, "trunks.min_radius_m", config.trunks.max_radius_m,
        "trunks.max_radius_m");
  order(config.grid.obstacle_min_m, "grid.obstacle_min_m", config.grid.obstacle_max_m,
        "grid.obstacle_max_m");
  order(config.graph.min_separation_m, "graph.min_separation_m", config.graph.max_separation_m,
        "graph.max_separation_m");
  order(config.poles.min_radius_m, "poles.min_radius_m", config.poles.max_radius_m,
        "poles.max_radius_m");
  if (config.trunks.min_cluster_points > config.trunks.max_cluster_points) {
    throw std::invalid_argument(where + ": key 'trunks.min_cluster_points' must not exceed " +
                                "'trunks.max_cluster_points'");
  }
}

MapConfig parse_map_config(const std::string& yaml_text, const std::string& source) {
  const std::string where = "config '" + source + "'";
  MapConfig config;
  try {
    config = parse_config(yaml_text, where);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {  // yaml-cpp's conversions of odd keys, bad_alloc
    throw std::invalid_argument(where + ": " + detail::one_line(e.what()));
  }
  validate_map_config(config, source);
  return config;
}

namespace {

MapConfig parse_config(const std::string& yaml_text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(where + ": not valid YAML: " + e.what());
  }
  MapConfig config;
  if (root.IsNull()) return config;
  if (!root.IsMap()) throw std::invalid_argument(where + ": not a YAML mapping of sections");
  // A map directory's agronav.yaml holds the config under `config`.
  if (root["format"] && root["format"].IsScalar() && root["format"].Scalar() == "agronav-map") {
    root = root["config"];
    if (!root || !root.IsMap()) {
      throw std::invalid_argument(where + ": an agronav map file without a `config` section");
    }
  }
  std::vector<KeyField> fields = fields_of(config);
  std::vector<std::string> sections, names;
  for (const KeyField& f : fields) {
    if (std::find(sections.begin(), sections.end(), f.section) == sections.end()) {
      sections.emplace_back(f.section);
    }
    names.push_back(f.name());
  }
  for (const auto& sec : root) {
    const std::string s = sec.first.as<std::string>();
    if (std::find(sections.begin(), sections.end(), s) == sections.end()) {
      throw std::invalid_argument(where + ": unknown key '" + s + "'" + did_you_mean(s, sections));
    }
    if (sec.second.IsNull()) continue;
    if (!sec.second.IsMap()) {
      throw std::invalid_argument(where + ": section '" + s + "' must be a mapping of keys, got " +
                                  scalar_text(sec.second));
    }
    for (const auto& kv : sec.second) {
      const std::string name = s + "." + kv.first.as<std::string>();
      const auto it = std::find_if(fields.begin(), fields.end(),
                                   [&](const KeyField& f) { return f.name() == name; });
      if (it == fields.end()) {
        throw std::invalid_argument(where + ": unknown key '" + name + "'" +
                                    did_you_mean(name, names));
      }
      parse_field(*it, kv.second, where);
    }
  }
  return config;
}

}  // namespace

MapConfig load_map_config(const std::string& yaml_path) {
  return detail::guard_file("config", yaml_path, [&] {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(yaml_path, ec)) {
      throw std::invalid_argument("config '" + yaml_path + "': no such file");
    }
    std::ifstream in(yaml_path);
    std::stringstream ss;
    ss << in.rdbuf();
    if (!in) throw std::invalid_argument("config '" + yaml_path + "': cannot be read");
    return parse_map_config(ss.str(), yaml_path);
  });
}

std::string dump_map_config(const MapConfig& config) {
  MapConfig copy = config;
  std::ostringstream out;
  out << "# agronav map configuration: every parameter, units in the key names\n";
  std::string section;
  for (const KeyField& f : fields_of(copy)) {
    if (section != f.section) {
      section = f.section;
      out << section << ":\n";
    }
    out << "  " << f.key << ": ";
    switch (f.kind) {
      case Kind::kDouble:
        out << format_double(*static_cast<const double*>(f.value));
        break;
      case Kind::kInt:
        out << *static_cast<const int*>(f.value);
        break;
      case Kind::kPolygon: {
        const auto& poly = *static_cast<const Polyline2D*>(f.value);
        out << "[";
        for (std::size_t k = 0; k < poly.size(); ++k) {
          out << (k ? ", " : "") << "[" << format_double(poly[k].x()) << ", "
              << format_double(poly[k].y()) << "]";
        }
        out << "]";
        break;
      }
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace agronav
