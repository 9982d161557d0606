// SPDX-License-Identifier: Apache-2.0
// The quality warnings of a built map: what a field user should look at before driving on it.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "agronav/core/geometry.hpp"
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

/// Where a row lies relative to another's chord: its along-row extent [t0, t1] on the chord's
/// direction and its mean signed offset across it [m].
struct Placement {
  double t0, t1, offset;
};

Placement placement(const TreeRow& of, const Eigen::Vector2d& o, const Eigen::Vector2d& u) {
  const Eigen::Vector2d n(-u.y(), u.x());
  Placement p{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
              0.0};
  for (const auto& q : of.line) {
    const double t = (q - o).dot(u);
    p.t0 = std::min(p.t0, t);
    p.t1 = std::max(p.t1, t);
    p.offset += (q - o).dot(n) / static_cast<double>(of.line.size());
  }
  return p;
}

/// Whether row b runs on where row a ends (or the other way): of their nearest two ends, each
/// lies ahead of the other's end segment, within 25 degrees of its direction and a quarter of the
/// corridor spacing `s` (plus 5 % of the gap) of its line; the gap between the ends [m], or -1.
/// Curved rows are judged at their ends, not by their chords.
double continues(const TreeRow& a, const TreeRow& b, double s) {
  struct End {
    Eigen::Vector2d p, out;
  };
  auto ends = [](const TreeRow& r) {
    const auto& l = r.line;
    const std::size_t n = l.size();
    return std::array<End, 2>{End{l.front(), (l[0] - l[1]).normalized()},
                              End{l.back(), (l[n - 1] - l[n - 2]).normalized()}};
  };
  const auto ea = ends(a), eb = ends(b);
  double best = -1.0;
  const double cos_max = std::cos(25.0 * kPi / 180.0);
  for (const End& x : ea) {
    for (const End& y : eb) {
      const Eigen::Vector2d g = y.p - x.p;
      const double gap = g.norm();
      if (gap < 1e-9 || x.out.dot(-y.out) < cos_max) continue;
      const double tol = 0.25 * s + 0.05 * gap;
      const bool ahead_x = g.dot(x.out) > 0.0 && std::abs(cross2(x.out, g)) <= tol;
      const bool ahead_y = -g.dot(y.out) > 0.0 && std::abs(cross2(y.out, g)) <= tol;
      if (ahead_x && ahead_y && (best < 0.0 || gap < best)) best = gap;
    }
  }
  return best;
}

/// Rows on one line (parallel within 25 degrees, less than a quarter of the corridor spacing
/// across, end to end within max_gap_m, which row fitting would have joined): most likely one
/// row in two parts. Rows side by side (0.5-1.5 corridor spacings `s` apart, with no row between
/// them, their along-row extents overlapping or less than a spacing apart) that share no corridor: the robot cannot drive between them, mostly because
/// they overlap too little along the row (sparse rows whose trees were missed at the ends).
void row_pair_warnings(const OrchardMap& m, double s, const WarningConfig& c,
                       std::vector<std::string>* out) {
  const auto& rows = m.rows;
  std::vector<std::pair<int, int>> paired;
  for (const auto& cor : m.graph.corridors) {
    paired.emplace_back(std::min(cor.row_a, cor.row_b), std::max(cor.row_a, cor.row_b));
  }
  if (rows.size() < 2) return;
  const double cos_max = std::cos(25.0 * kPi / 180.0);
  std::vector<std::string> lines, split;
  // Bounding boxes: rows farther apart than 1.5 spacings and than max_gap_m are not compared.
  std::vector<Eigen::AlignedBox2d> box(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (const auto& q : rows[i].line) box[i].extend(q);
  }
  const double reach = std::max(1.5 * s, m.config.rows.max_gap_m);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].line.size() < 2) continue;
    const Eigen::Vector2d o = rows[i].line.front();
    const Eigen::Vector2d d = rows[i].line.back() - o;
    if (d.norm() <= 0.0) continue;
    const Eigen::Vector2d u = d.normalized();
    const Placement pi = placement(rows[i], o, u);
    for (std::size_t j = i + 1; j < rows.size(); ++j) {
      if (rows[j].line.size() < 2 || box[i].exteriorDistance(box[j]) > reach) continue;
      const Eigen::Vector2d dj = rows[j].line.back() - rows[j].line.front();
      if (dj.norm() <= 0.0 || std::abs(dj.normalized().dot(u)) < cos_max) continue;
      const Placement pj = placement(rows[j], o, u);
      const double across = pj.offset - pi.offset;
      const double along_gap = std::max(pi.t0, pj.t0) - std::min(pi.t1, pj.t1);
      if (const double gap = continues(rows[i], rows[j], s); gap >= 0.0) {
        // Farther apart than max_gap_m, they are rows of two blocks across a headland.
        if (gap > m.config.rows.max_gap_m) continue;
        split.push_back("rows " + std::to_string(i) + " and " + std::to_string(j) +
                        " lie on one line, " + fmt("%.1f", gap) +
                        " m apart end to end: one row in two parts?");
        continue;
      }
      if (std::abs(across) < 0.5 * s || std::abs(across) > 1.5 * s || along_gap > s) continue;
      const auto key = std::make_pair(static_cast<int>(i), static_cast<int>(j));
      if (std::find(paired.begin(), paired.end(), key) != paired.end()) continue;
      bool between = false;  // a third row between the two, beside both
      for (std::size_t k = 0; k < rows.size() && !between; ++k) {
        if (k == i || k == j || rows[k].line.size() < 2) continue;
        const Placement pk = placement(rows[k], o, u);
        const double a = pk.offset - pi.offset;
        between = a * across > 0.0 && std::abs(a) < std::abs(across) &&
                  std::max({pk.t0, pi.t0, pj.t0}) < std::min(pk.t1, std::max(pi.t1, pj.t1));
      }
      if (between) continue;
      std::string why;
      if (along_gap > 0.0) {
        why = "they do not overlap along the rows (their ends are " + fmt("%.1f", along_gap) +
              " m apart; trees missed at the row ends?)";
      } else if (along_gap > -s) {
        why = "they overlap by " + fmt("%.1f", -along_gap) +
              " m along the rows only (trees missed at the row ends?)";
      } else {
        why = "the lane between them is blocked or outside the corridor bounds";
      }
      lines.push_back("rows " + std::to_string(i) + " and " + std::to_string(j) +
                      " stand side by side " + fmt("%.1f", std::abs(across)) +
                      " m apart but share no corridor: " + why);
    }
  }
  add_listed(out, split, c.max_listed, "rows on one line");
  add_listed(out, lines, c.max_listed, "rows side by side without a corridor");
}

/// Trunks in no row that stand among the rows (between a quarter and 1.5 corridor spacings from
/// the nearest row): min_trunks - 1 or more of them are most likely a row of few trees that row
/// fitting left out. Posts of far structures, and suckers beside a row, are not counted.
void stray_trunks(const OrchardMap& m, double s, std::vector<std::string>* out) {
  std::vector<char> in_row(m.trunks.size(), 0);
  for (const auto& r : m.rows) {
    for (int id : r.trunk_ids) {
      if (id >= 0 && static_cast<std::size_t>(id) < in_row.size()) {
        in_row[static_cast<std::size_t>(id)] = 1;
      }
    }
  }
  std::size_t stray = 0;
  for (std::size_t i = 0; i < m.trunks.size(); ++i) {
    if (in_row[i]) continue;
    double d = std::numeric_limits<double>::infinity();
    for (const auto& r : m.rows) {
      d = std::min(d, distance_to_polyline(m.trunks[i].center_m, r.line));
    }
    stray += d > 0.25 * s && d < 1.5 * s;
  }
  if (stray + 1 >= static_cast<std::size_t>(m.config.rows.min_trunks) && stray > 0) {
    out->push_back(std::to_string(stray) + " trunks among the rows belong to no row: a row of few "
                   "trees left out?");
  }
}

}  // namespace

std::vector<std::string> map_warnings(const OrchardMap& m, const WarningConfig& c) {
  std::vector<std::string> out;
  row_warnings(m, c, &out);
  // The pair and stray-trunk warnings measure by the corridor spacing (the median).
  if (!m.rows.empty() && !m.graph.corridors.empty()) {
    std::vector<double> spacings;
    for (const auto& cor : m.graph.corridors) spacings.push_back(cor.spacing_m);
    const double s = median_of(spacings);
    row_pair_warnings(m, s, c, &out);
    stray_trunks(m, s, &out);
  }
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
