// SPDX-License-Identifier: Apache-2.0
// The field tables of the map configs: every entry is a key of the YAML that round-trips through
// dump and load, and every number's range is what the reader enforces, at both ends.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "agronav/core/util.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

using detail::format_double;
using test::invalid_argument_message;

#define EXPECT_MESSAGE_HAS(msg, part) \
  EXPECT_NE((msg).find(part), std::string::npos) << "message: '" << (msg) << "'"

// Calls f(key, field, member) for every key of every section of `config`: `key` is the dotted name
// in the YAML ("ground.cell_m"), `member` the value of `config` it sets.
template <typename F>
void for_each_key(MapConfig& config, F&& f) {
  for_each_map_section(config, [&](const char* section, auto& c) {
    using C = std::remove_reference_t<decltype(c)>;
    for_each_field<C>([&](const auto& fd) {
      if constexpr (!has_fields_v<field_type<decltype(fd)>>) {
        f(std::string(section) + "." + fd.name, fd, c.*(fd.member));
      }
    });
  });
}

// Calls f(key, field, member) for key number k of `config`.
template <typename F>
void at_key(MapConfig& config, std::size_t k, F&& f) {
  std::size_t i = 0;
  for_each_key(config, [&](const std::string& key, const auto& field, auto& member) {
    if (i++ == k) f(key, field, member);
  });
}

// A default MapConfig after f(key, field, member) on its key number k.
template <typename F>
MapConfig with_key(std::size_t k, F&& f) {
  MapConfig config;
  at_key(config, k, f);
  return config;
}

std::size_t key_count() {
  MapConfig config;
  std::size_t n = 0;
  for_each_key(config, [&](const std::string&, const auto&, auto&) { ++n; });
  return n;
}

// Lines of the dump of b that differ from those of a.
std::vector<std::string> differing_lines(const MapConfig& a, const MapConfig& b) {
  std::istringstream ia(dump_map_config(a)), ib(dump_map_config(b));
  std::vector<std::string> out;
  for (std::string la, lb; std::getline(ia, la) && std::getline(ib, lb);) {
    if (la != lb) out.push_back(lb);
  }
  return out;
}

TEST(MapConfigTables, EveryEntryRoundTripsThroughDumpAndLoad) {
  const std::size_t n = key_count();
  EXPECT_GE(n, 70u);
  for (std::size_t k = 0; k < n; ++k) {
    std::string name;
    bool same = false;
    const MapConfig changed =
        with_key(k, [&](const std::string& key, const auto& field, auto& member) {
          name = key;
          using T = std::remove_reference_t<decltype(member)>;
          const T before = member;
          if constexpr (std::is_same_v<T, Polyline2D>) {
            member = {{0.1, 1.0 / 3.0}, {-7.25, 2e-7}, {12345.678, -0.5}};
          } else if constexpr (std::is_same_v<T, int>) {
            member = field.range.contains(member + 1.0) ? member + 1 : member - 1;
          } else {
            // A value inside the range that prints with many digits, away from the default.
            double v = member != 0.0 ? member * 4.0 / 3.0 : field.range.lo + field.range.hi / 3.0;
            if (!field.range.contains(v)) v = (member + field.range.lo) / 2.0;
            member = v;
          }
          same = member == before;
        });
    ASSERT_FALSE(same) << name;
    const MapConfig back = parse_map_config(dump_map_config(changed), name);
    const std::vector<std::string> lines = differing_lines(MapConfig{}, back);
    ASSERT_EQ(lines.size(), 1u) << name;
    const std::string key = name.substr(name.find('.') + 1);
    EXPECT_EQ(lines[0].rfind("  " + key + ": ", 0), 0u) << name << ": " << lines[0];
    EXPECT_EQ(dump_map_config(back), dump_map_config(changed)) << name;
    // The member itself, exactly (not only its printed form).
    MapConfig back_copy = back, changed_copy = changed;
    bool equal = false;
    at_key(back_copy, k, [&](const std::string&, const auto&, auto& member) {
      at_key(changed_copy, k, [&](const std::string&, const auto&, auto& other) {
        if constexpr (std::is_same_v<decltype(member), decltype(other)>) equal = member == other;
      });
    });
    EXPECT_TRUE(equal) << name;
  }
}

TEST(MapConfigTables, EveryNumberHasADocAndARangeHoldingItsDefault) {
  MapConfig config;
  for_each_key(config, [&](const std::string& key, const auto& field, auto& member) {
    EXPECT_GT(std::string(field.doc).size(), 10u) << key;
    using T = std::remove_reference_t<decltype(member)>;
    if constexpr (!std::is_same_v<T, Polyline2D>) {
      EXPECT_TRUE(std::isfinite(field.range.lo) && std::isfinite(field.range.hi)) << key;
      EXPECT_LT(field.range.lo, field.range.hi) << key;
      EXPECT_TRUE(field.range.contains(member)) << key;
    }
  });
  validate_map_config(config, "defaults");
}

TEST(MapConfigTables, EachRangeIsEnforcedAtBothEndsAndIncludesThem) {
  const std::size_t n = key_count();
  int checked = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // side 0: just below lo, 1: just above hi, 2: lo itself, 3: hi itself.
    for (int side = 0; side < 4; ++side) {
      std::string name, expected;
      bool skip = false;
      const MapConfig c = with_key(k, [&](const std::string& key, const auto& field, auto& member) {
        name = key;
        using T = std::remove_reference_t<decltype(member)>;
        if constexpr (std::is_same_v<T, Polyline2D>) {
          skip = true;
        } else {
          const double lo = field.range.lo, hi = field.range.hi;
          expected = "'" + key + "' must lie in [" + format_double(lo) + ", " + format_double(hi) +
                     "]";
          if constexpr (std::is_same_v<T, int>) {
            const double v = side == 0 ? lo - 1 : side == 1 ? hi + 1 : side == 2 ? lo : hi;
            skip = v < INT_MIN || v > INT_MAX;
            if (!skip) member = static_cast<int>(v);
          } else {
            const double inf = std::numeric_limits<double>::infinity();
            member = side == 0   ? std::nextafter(lo, -inf)
                     : side == 1 ? std::nextafter(hi, inf)
                     : side == 2 ? lo
                                 : hi;
          }
        }
      });
      if (skip) continue;
      std::string msg;
      try {
        validate_map_config(c, "t.yaml");
      } catch (const std::invalid_argument& e) {
        msg = e.what();
      }
      if (side < 2) {
        EXPECT_MESSAGE_HAS(msg, expected);
        EXPECT_MESSAGE_HAS(msg, "t.yaml");
        ++checked;
      } else {
        // The ends belong to the range (another rule, as min below max, may still refuse them).
        EXPECT_EQ(msg.find("must lie in"), std::string::npos) << name << ": " << msg;
      }
    }
  }
  EXPECT_GE(checked, 140);
}

TEST(MapConfigTables, TheYamlReaderEnforcesTheRangeOfEachNumber) {
  const std::size_t n = key_count();
  for (std::size_t k = 0; k < n; ++k) {
    std::string name, text, expected;
    with_key(k, [&](const std::string& key, const auto& field, auto& member) {
      using T = std::remove_reference_t<decltype(member)>;
      if constexpr (!std::is_same_v<T, Polyline2D>) {
        name = key;
        const std::string section = key.substr(0, key.find('.'));
        const std::string below = std::is_same_v<T, int>
                                      ? std::to_string(static_cast<long long>(field.range.lo) - 1)
                                      : format_double(field.range.lo - 1.0);
        text = section + ":\n  " + key.substr(key.find('.') + 1) + ": " + below + "\n";
        expected = "'" + key + "' must lie in [" + format_double(field.range.lo) + ", ";
      }
    });
    if (name.empty()) continue;
    const std::string msg = invalid_argument_message([&] { parse_map_config(text, "r.yaml"); });
    EXPECT_MESSAGE_HAS(msg, "config 'r.yaml': key " + expected);
  }
}

TEST(MapConfigTables, NestedConfigsAreSectionsOfTheirOwn) {
  // trunks.ground is the section `ground`, ahead of `trunks`; it is no key of `trunks`.
  std::vector<std::string> sections;
  const MapConfig defaults;
  for_each_map_section(defaults, [&](const char* s, const auto&) { sections.emplace_back(s); });
  EXPECT_EQ(sections,
            (std::vector<std::string>{"ground", "trunks", "rows", "grid", "graph", "poles"}));
  const MapConfig c = parse_map_config("ground:\n  cell_m: 2.5\n", "g.yaml");
  EXPECT_EQ(c.trunks.ground.cell_m, 2.5);
  const std::string msg =
      invalid_argument_message([] { parse_map_config("ground:\n  cel_m: 2.5\n", "g.yaml"); });
  EXPECT_MESSAGE_HAS(msg, "unknown key 'ground.cel_m' (did you mean 'ground.cell_m'?)");
  EXPECT_MESSAGE_HAS(invalid_argument_message(
                         [] { parse_map_config("trunks:\n  ground:\n    cell_m: 2\n", "g.yaml"); }),
                     "unknown key 'trunks.ground'");
}

}  // namespace
}  // namespace agronav
