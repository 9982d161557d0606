// SPDX-License-Identifier: Apache-2.0
// YAML for configs with a field table (yaml-cpp). Include it from .cpp files only: the public
// headers of agronav do not expose yaml-cpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "agronav/core/fields.hpp"
#include "agronav/core/types.hpp"
#include "agronav/core/util.hpp"

namespace agronav::yaml_fields {

template <typename T>
void emit_value(YAML::Emitter& out, const T& v) {
  if constexpr (has_fields_v<T>) {
    out << YAML::BeginMap;
    for_each_field<T>([&](const auto& f) {
      out << YAML::Key << f.name << YAML::Value;
      emit_value(out, v.*(f.member));
    });
    out << YAML::EndMap;
  } else if constexpr (std::is_same_v<T, Polyline2D>) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& p : v) {
      out << YAML::Flow << YAML::BeginSeq << detail::format_double(p.x())
          << detail::format_double(p.y()) << YAML::EndSeq;
    }
    out << YAML::EndSeq;
  } else if constexpr (std::is_same_v<T, bool>) {
    out << (v ? "true" : "false");
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    out << static_cast<int>(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    out << detail::format_double(v);
  } else {
    out << v;
  }
}

/// Reads node into v: a nested map for a config with a field table (every key known, else an
/// error naming it with the closest one), a scalar of the member's type otherwise. Messages
/// start with "SOURCE: " and the dotted key path.
template <typename T>
void read_value(const YAML::Node& node, T* v, const std::string& source, const std::string& path) {
  const std::string where = path.empty() ? source : source + ": " + path;
  if constexpr (has_fields_v<T>) {
    if (!node.IsMap()) throw std::invalid_argument(where + ": expected a map of settings");
    std::vector<std::string> names;
    for_each_field<T>([&](const auto& f) { names.emplace_back(f.name); });
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      bool known = false;
      for_each_field<T>([&](const auto& f) {
        if (key != f.name) return;
        known = true;
        read_value(kv.second, &(v->*(f.member)), source, path.empty() ? key : path + "." + key);
      });
      if (!known) {
        throw std::invalid_argument(where + ": unknown key '" + key + "'" +
                                    did_you_mean(key, names));
      }
    }
  } else if constexpr (std::is_same_v<T, Polyline2D>) {
    // A list of [x, y] points, as Nav2 writes a footprint.
    if (!node.IsSequence()) throw std::invalid_argument(where + ": expected a list of [x, y]");
    Polyline2D line;
    for (const auto& p : node) {
      double x = 0.0, y = 0.0;
      try {
        if (!p.IsSequence() || p.size() != 2) throw YAML::Exception(YAML::Mark(), "");
        x = p[0].as<double>();
        y = p[1].as<double>();
      } catch (const YAML::Exception&) {
        throw std::invalid_argument(where + ": point " + std::to_string(line.size()) +
                                    " is not [x, y] with two numbers");
      }
      line.emplace_back(x, y);
    }
    *v = std::move(line);
  } else {
    if (!node.IsScalar()) throw std::invalid_argument(where + ": expected a single value");
    try {
      if constexpr (std::is_same_v<T, std::uint8_t>) {
        const int i = node.as<int>();
        if (i < 0 || i > 255) throw std::invalid_argument(where + ": must be in [0, 255]");
        *v = static_cast<std::uint8_t>(i);
      } else {
        *v = node.as<T>();
      }
    } catch (const YAML::Exception&) {
      const char* kind = std::is_same_v<T, bool> ? "true or false"
                         : std::is_integral_v<T> ? "an integer"
                                                 : "a number";
      throw std::invalid_argument(where + ": '" + node.Scalar() + "' is not " + kind);
    }
  }
}

/// The whole config as a YAML document: one key per field, nested configs as maps.
template <typename C>
std::string dump(const C& config) {
  YAML::Emitter out;
  emit_value(out, config);
  return std::string(out.c_str()) + "\n";
}

/// A config from YAML text: the defaults of C overridden by the keys present. Throws
/// std::invalid_argument naming `source` and the key for any bad or unknown key.
template <typename C>
C parse(const std::string& text, const std::string& source) {
  C config;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not valid YAML (" + e.msg + ")");
  }
  if (root.IsNull()) return config;
  read_value(root, &config, source, "");
  return config;
}

}  // namespace agronav::yaml_fields
