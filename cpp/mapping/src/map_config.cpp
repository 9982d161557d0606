// SPDX-License-Identifier: Apache-2.0
// MapConfig as YAML: one section per config struct, one key per member, read, checked against its
// range and written from the ConfigFields table of each struct (the only place that names them);
// the defaults come from the C++ structs.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "agronav/mapping/orchard_map.hpp"
#include "agronav/core/fields.hpp"
#include "agronav/core/util.hpp"
#include "agronav/core/yaml_fields.hpp"
#include "map_config_yaml.hpp"

namespace agronav {
namespace {

using detail::format_double;

#if (defined(__x86_64__) || defined(__aarch64__)) && \
    (defined(__GLIBCXX__) || defined(_LIBCPP_VERSION))
// Every member of every config struct has an entry in its ConfigFields table. These sizes (LP64)
// catch a member added to a struct but not to the table: add it there, then update the size here.
static_assert(sizeof(GroundConfig) == 64, "GroundConfig changed: add the member to its table");
static_assert(sizeof(TrunkDetectorConfig) == 288,
              "TrunkDetectorConfig changed: add the member to its table");
static_assert(sizeof(RowFitConfig) == 56, "RowFitConfig changed: add the member to its table");
static_assert(sizeof(GridConfig) == 120, "GridConfig changed: add the member to its table");
static_assert(sizeof(GraphConfig) == 120, "GraphConfig changed: add the member to its table");
static_assert(sizeof(PoleConfig) == 56, "PoleConfig changed: add the member to its table");
static_assert(sizeof(MapConfig) == 640, "MapConfig changed: add the member to its table");
#endif

// Calls f(field) for every field of config C that is a key of its section (not a nested config).
template <typename C, typename F>
void for_each_key(F&& f) {
  for_each_field<std::remove_cv_t<std::remove_reference_t<C>>>([&](const auto& fd) {
    if constexpr (!has_fields_v<field_type<decltype(fd)>>) f(fd);
  });
}

std::string key_name(const char* section, const char* key) {
  return std::string(section) + "." + key;
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// Reads node into *value; `name` is the dotted key.
template <typename T>
void parse_value(const YAML::Node& n, T* value, const std::string& name, const std::string& where) {
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument(where + ": key '" + name + "' " + what + ", got " +
                                scalar_text(n));
  };
  if constexpr (std::is_same_v<T, double>) {
    if (!n.IsScalar()) bad("must be a number");
    try {
      *value = n.as<double>();
    } catch (const YAML::Exception&) {
      bad("must be a number");
    }
  } else if constexpr (std::is_same_v<T, int>) {
    if (!n.IsScalar()) bad("must be an integer");
    try {
      const long long v = n.as<long long>();
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
        bad("is out of range for an integer");
      }
      *value = static_cast<int>(v);
    } catch (const YAML::Exception&) {
      bad("must be an integer");
    }
  } else {
    static_assert(std::is_same_v<T, Polyline2D>, "a map config key is a number or a polygon");
    value->clear();
    if (n.IsNull()) return;
    if (!n.IsSequence()) bad("must be a list of [x, y] points");
    for (const YAML::Node& p : n) {
      if (!p.IsSequence() || p.size() != 2) bad("must be a list of [x, y] points");
      try {
        value->emplace_back(p[0].as<double>(), p[1].as<double>());
      } catch (const YAML::Exception&) {
        bad("must be a list of [x, y] points (numbers)");
      }
    }
  }
}

std::string range_text(const Range& r) {
  return "[" + format_double(r.lo) + ", " + format_double(r.hi) + "]";
}

// Throws naming the key when value lies outside range (numbers) or is no usable polygon.
template <typename T>
void check_value(const T& value, const Range& range, const std::string& name,
                 const std::string& where) {
  if constexpr (std::is_same_v<T, Polyline2D>) {
    if (value.size() > 100000) {
      throw std::invalid_argument(where + ": key '" + name + "' has more than 100000 points");
    }
    for (const auto& p : value) {
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e9) {
        throw std::invalid_argument(where + ": key '" + name +
                                    "' holds a point that is not finite or beyond 1e9 m");
      }
    }
  } else {
    const double v = value;
    if (!range.contains(v)) {
      throw std::invalid_argument(where + ": key '" + name + "' must lie in " +
                                  range_text(range) + ", got " + format_double(v));
    }
  }
}

MapConfig parse_config(const YAML::Node& doc, const std::string& where);

}  // namespace

void validate_map_config(const MapConfig& config, const std::string& source) {
  const std::string where = "config '" + source + "'";
  for_each_map_section(config, [&](const char* section, const auto& c) {
    for_each_key<decltype(c)>([&](const auto& f) {
      check_value(c.*(f.member), f.range, key_name(section, f.name), where);
    });
  });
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
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("config '" + source + "': not valid YAML: " + e.what());
  }
  return detail::parse_map_config_yaml(doc, source);
}

MapConfig detail::parse_map_config_yaml(const YAML::Node& doc, const std::string& source) {
  const std::string where = "config '" + source + "'";
  MapConfig config;
  try {
    config = parse_config(doc, where);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {  // yaml-cpp's conversions of odd keys, bad_alloc
    throw std::invalid_argument(where + ": " + detail::one_line(e.what()));
  }
  validate_map_config(config, source);
  return config;
}

namespace {

MapConfig parse_config(const YAML::Node& doc, const std::string& where) {
  MapConfig config;
  if (doc.IsNull()) return config;
  if (!doc.IsMap()) throw std::invalid_argument(where + ": not a YAML mapping of sections");
  // A map directory's agronav.yaml holds the config under `config`. (A new node, not an
  // assignment: yaml-cpp's operator= would rebind the caller's document.)
  const bool map_file =
      doc["format"] && doc["format"].IsScalar() && doc["format"].Scalar() == "agronav-map";
  const YAML::Node root = map_file ? doc["config"] : doc;
  if (map_file && (!root || !root.IsMap())) {
    throw std::invalid_argument(where + ": an agronav map file without a `config` section");
  }
  std::vector<std::string> sections, names;
  for_each_map_section(config, [&](const char* section, const auto& c) {
    sections.emplace_back(section);
    for_each_key<decltype(c)>([&](const auto& f) { names.push_back(key_name(section, f.name)); });
  });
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
      const std::string key = kv.first.as<std::string>(), name = s + "." + key;
      bool known = false;
      for_each_map_section(config, [&](const char* section, auto& c) {
        if (s != section) return;
        for_each_key<decltype(c)>([&](const auto& f) {
          if (key != f.name) return;
          known = true;
          parse_value(kv.second, &(c.*(f.member)), name, where);
        });
      });
      if (!known) {
        throw std::invalid_argument(where + ": unknown key '" + name + "'" +
                                    did_you_mean(name, names));
      }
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
  YAML::Emitter out;
  out << YAML::Comment("agronav map configuration: every parameter, units in the key names")
      << YAML::BeginMap;
  for_each_map_section(config, [&](const char* section, const auto& c) {
    out << YAML::Key << section << YAML::Value << YAML::BeginMap;
    for_each_key<decltype(c)>([&](const auto& f) {
      out << YAML::Key << f.name << YAML::Value;
      yaml_fields::emit_value(out, c.*(f.member));
    });
    out << YAML::EndMap;
  });
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace agronav
