// SPDX-License-Identifier: Apache-2.0
// The quality warnings of a built map: what a field user should look at before driving on it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "agronav/mapping/orchard_map.hpp"

namespace agronav {
namespace {

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

std::string xy(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f)", p.x(), p.y());
  return buf;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// Appends at most `max` of the lines, and one that counts the rest.
void add_listed(std::vector<std::string>* out, const std::vector<std::string>& lines,
                std::size_t max, const std::string& kind) {
  for (std::size_t k = 0; k < lines.size() && k < max; ++k) out->push_back(lines[k]);
  if (lines.size() > max) {
    out->push_back("... and " + std::to_string(lines.size() - max) + " more " + kind);
  }
}

/// The trunks of a row ordered along it: their arc positions on the row's chord direction.
std::vector<std::pair<double, Eigen::Vector2d>> along_row(const OrchardMap& m, const TreeRow& r) {
  std::vector<std::pair<double, Eigen::Vector2d>> out;
  if (r.line.size() < 2) return out;
  const Eigen::Vector2d u = (r.line.back() - r.line.front()).normalized();
  for (int id : r.trunk_ids) {
    if (id < 0 || static_cast<std::size_t>(id) >= m.trunks.size()) continue;
    const Eigen::Vector2d p = m.trunks[static_cast<std::size_t>(id)].center_m;
    out.emplace_back((p - r.line.front()).dot(u), p);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

void row_warnings(const OrchardMap& m, const WarningConfig& c, std::vector<std::string>* out) {
  std::vector<double> counts;
  for (const TreeRow& r : m.rows) {
    if (!r.trunk_ids.empty()) counts.push_back(static_cast<double>(r.trunk_ids.size()));
  }
  if (counts.empty()) return;  // rows given as lines: no trunks to judge
  const double med = median_of(counts);
  std::vector<std::string> few, gaps;
  for (std::size_t k = 0; k < m.rows.size(); ++k) {
    const TreeRow& r = m.rows[k];
    if (r.trunk_ids.empty()) continue;
    const double n = static_cast<double>(r.trunk_ids.size());
    if (n < c.few_trunks_ratio * med) {
      few.push_back("row " + std::to_string(k) + " has " + std::to_string(r.trunk_ids.size()) +
                    " trunks, the median row " + fmt("%.0f", med) +
                    ": trees missed, or a row split in parts");
    }
    const auto t = along_row(m, r);
    std::vector<double> steps;
    for (std::size_t i = 1; i < t.size(); ++i) steps.push_back(t[i].first - t[i - 1].first);
    const double spacing = median_of(steps);
    std::size_t worst = 0;
    for (std::size_t i = 1; i < steps.size(); ++i) {
      if (steps[i] > steps[worst]) worst = i;
    }
    if (!steps.empty() && spacing > 0.0 && steps[worst] > c.long_gap_ratio * spacing) {
      gaps.push_back("row " + std::to_string(k) + " has a gap of " + fmt("%.1f", steps[worst]) +
                     " m between " + xy(t[worst].second) + " and " + xy(t[worst + 1].second) +
                     " (its trees stand " + fmt("%.1f", spacing) + " m apart)");
    }
  }
  add_listed(out, few, c.max_listed, "rows with few trunks");
  add_listed(out, gaps, c.max_listed, "rows with long gaps");
}

}  // namespace

std::vector<std::string> map_warnings(const OrchardMap& m, const WarningConfig& c) {
  std::vector<std::string> out;
  row_warnings(m, c, &out);
  const BuildReport& r = m.report;
  if (r.unknown_inside > c.max_unknown_inside) {
    out.push_back(fmt("%.1f", 100.0 * r.unknown_inside) +
                  " % of the orchard (the hull of its rows' trunks and the graph) is unknown: "
                  "unsurveyed, or the cloud is too sparse there; plans cannot cross it");
  }
  if (r.components > 1) {
    std::string sizes;
    for (std::size_t k = 0; k < r.component_sizes.size(); ++k) {
      sizes += (k ? ", " : "") + std::to_string(r.component_sizes[k]);
    }
    out.push_back("the graph has " + std::to_string(r.components) +
                  " components (nodes: " + sizes +
                  "): no route joins corridors of different components");
  }
  if (r.connector_unknown_m > 0.0) {
    out.push_back(fmt("%.1f", r.connector_unknown_m) + " m of the " +
                  std::to_string(r.connectors) +
                  " connectors between the graph's parts cross ground the survey did not see");
  }
  for (const auto& [filter, n] : r.trunk_rejections) {
    if (r.trunk_clusters > 0 && 2 * n > r.trunk_clusters) {
      out.push_back("trunk filter '" + filter + "' rejected " + std::to_string(n) + " of " +
                    std::to_string(r.trunk_clusters) + " clusters");
    }
  }
  return out;
}

}  // namespace agronav
