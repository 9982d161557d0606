// SPDX-License-Identifier: Apache-2.0
#include "agronav/mapping/connectors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>

#include "agronav/core/geometry.hpp"
#include "agronav/core/grid_search.hpp"
#include "agronav/core/util.hpp"
#include "agronav/mapping/cost_layers.hpp"

namespace agronav {
namespace {

using detail::format_double;

/// Port pairs tried per pair of components, nearest first.
constexpr std::size_t kPortPairsTried = 3;

struct PortPair {
  double gap_m = 0.0;
  int a = -1;  ///< node of the lower-numbered component
  int b = -1;  ///< node of the other one
};

/// A pair of components and its nearest port pairs.
struct Candidate {
  int ca = -1, cb = -1;
  std::vector<PortPair> pairs;  ///< nearest first, at most kPortPairsTried
};

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  bool join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[b] = a;
    return true;
  }
};

/// The outermost nodes of every corridor, grouped by component.
std::vector<std::vector<int>> ports_by_component(const TopoGraph& g, const std::vector<int>& comp) {
  int n_comp = 0;
  for (const int c : comp) n_comp = std::max(n_comp, c + 1);
  std::vector<std::vector<int>> ports(n_comp);
  for (const Corridor& c : g.corridors) {
    if (c.nodes.empty()) continue;
    ports[comp[c.nodes.front()]].push_back(c.nodes.front());
    if (c.nodes.back() != c.nodes.front()) ports[comp[c.nodes.back()]].push_back(c.nodes.back());
  }
  return ports;
}

std::vector<Candidate> candidates(const TopoGraph& g, const std::vector<std::vector<int>>& ports,
                                  double max_gap_m) {
  std::vector<Candidate> out;
  for (std::size_t i = 0; i < ports.size(); ++i) {
    for (std::size_t j = i + 1; j < ports.size(); ++j) {
      Candidate c{static_cast<int>(i), static_cast<int>(j), {}};
      for (const int a : ports[i]) {
        for (const int b : ports[j]) c.pairs.push_back({(g.nodes[a] - g.nodes[b]).norm(), a, b});
      }
      const auto by_gap = [](const PortPair& x, const PortPair& y) { return x.gap_m < y.gap_m; };
      const std::size_t keep = std::min(kPortPairsTried, c.pairs.size());
      std::partial_sort(c.pairs.begin(), c.pairs.begin() + keep, c.pairs.end(), by_gap);
      c.pairs.resize(keep);
      if (!c.pairs.empty() && c.pairs.front().gap_m <= max_gap_m) out.push_back(std::move(c));
    }
  }
  std::sort(out.begin(), out.end(), [](const Candidate& x, const Candidate& y) {
    return x.pairs.front().gap_m < y.pairs.front().gap_m;
  });
  return out;
}

/// A Theta* path between two nodes on the walled cost map, as a polyline from node to node:
/// first in a window around them (half their gap, at least 10 m), then on the whole grid.
std::optional<Polyline2D> connector_path(const CostMap& walled, const Eigen::Vector2d& a,
                                         const Eigen::Vector2d& b) {
  const GridGeometry& geo = walled.geometry;
  const auto ca = geo.world_to_cell(a.x(), a.y()), cb = geo.world_to_cell(b.x(), b.y());
  if (!ca || !cb) return std::nullopt;
  const ObstacleModel model{cost::kInscribed, true};
  const int margin = static_cast<int>(std::ceil(std::max(10.0, 0.5 * (a - b).norm()) /
                                                geo.resolution_m));
  std::optional<CellPath> cells = theta_star(walled, *ca, *cb, ThetaStarConfig{}, model,
                                             window_around(geo, *ca, *cb, margin));
  if (!cells) cells = theta_star(walled, *ca, *cb, ThetaStarConfig{}, model, full_window(geo));
  if (!cells) return std::nullopt;
  Polyline2D line{a};
  for (std::size_t i = 1; i + 1 < cells->size(); ++i) {
    line.push_back(geo.cell_center((*cells)[i].x(), (*cells)[i].y()));
  }
  line.push_back(b);
  return line;
}

/// Adds the polyline as a chain of lateral edges of at most l_max between new nodes (pieces of a
/// connector when `connector`); returns its length.
double add_chain(const Polyline2D& line, int from, int to, double l_max, bool connector,
                 TopoGraph* g) {
  double total = 0.0;
  int prev = from;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d p = line[i - 1], q = line[i];
    const double seg = (q - p).norm();
    total += seg;
    const int pieces = std::max(1, static_cast<int>(std::ceil(seg / l_max)));
    for (int k = 1; k <= pieces; ++k) {
      int next = to;
      if (i + 1 < line.size() || k < pieces) {
        next = static_cast<int>(g->nodes.size());
        g->nodes.push_back(p + (q - p) * (static_cast<double>(k) / pieces));
        g->node_corridor.push_back(-1);
      }
      g->edges.push_back(
          {prev, next, (g->nodes[next] - g->nodes[prev]).norm(), true, connector});
      prev = next;
    }
  }
  return total;
}

/// p mirrored across the row: through its foot on the row's polyline, whose first and last
/// segments are extended as lines (so nodes beyond the row's ends mirror straight across too).
Eigen::Vector2d mirror_across(const Polyline2D& row, const Eigen::Vector2d& p) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d foot = row.front();
  double best = kInf;
  for (std::size_t k = 0; k + 1 < row.size(); ++k) {
    const Eigen::Vector2d a = row[k], ab = row[k + 1] - row[k];
    const double len2 = ab.squaredNorm();
    if (!(len2 > 0.0)) continue;
    const double t = std::clamp((p - a).dot(ab) / len2, k == 0 ? -kInf : 0.0,
                                k + 2 == row.size() ? kInf : 1.0);
    const Eigen::Vector2d q = a + t * ab;
    if ((p - q).squaredNorm() < best) {
      best = (p - q).squaredNorm();
      foot = q;
    }
  }
  return 2.0 * foot - p;
}

/// The side lane of corridor c beyond `row`, from c's first headland node to its last, or
/// nothing where a piece of it touches a blocked or unseen cell of `walled`.
std::optional<Polyline2D> side_lane(const Polyline2D& row, const Corridor& c, const TopoGraph& g,
                                    const CostMap& walled, const Polyline2D& region) {
  Polyline2D mirrored;
  for (const int n : c.nodes) mirrored.push_back(mirror_across(row, g.nodes[n]));
  Polyline2D lane{g.nodes[c.nodes.front()]};
  for (const Eigen::Vector2d& p : mirrored) {
    if (!region.empty() && !inside_polygon(p, region)) return std::nullopt;  // outside a user Ω
  }
  for (const Eigen::Vector2d& p : simplify_polyline(mirrored, 0.005)) lane.push_back(p);
  lane.push_back(g.nodes[c.nodes.back()]);
  const ObstacleModel seen_free{cost::kInscribed, false};
  for (std::size_t i = 1; i < lane.size(); ++i) {
    if (!segment_is_free(walled, lane[i - 1], lane[i], seen_free)) return std::nullopt;
  }
  return lane;
}

std::string describe(const Candidate& c, const TopoGraph& g, const std::string& why) {
  const PortPair& p = c.pairs.front();
  return "graph: the parts with node " + std::to_string(p.a) + " (" +
         format_double(g.nodes[p.a].x()) + ", " + format_double(g.nodes[p.a].y()) +
         ") and node " + std::to_string(p.b) + " (" + format_double(g.nodes[p.b].x()) + ", " +
         format_double(g.nodes[p.b].y()) + ") are not connected: " + why;
}

}  // namespace

int add_side_lanes(const std::vector<TreeRow>& rows, const CostMap& cost,
                   const GraphConfig& config, TopoGraph* graph) {
  // The corridors each row bounds: a row with one is the outer row of a block.
  std::vector<int> count(rows.size(), 0), corridor_of(rows.size(), -1);
  for (std::size_t ci = 0; ci < graph->corridors.size(); ++ci) {
    for (const int r : {graph->corridors[ci].row_a, graph->corridors[ci].row_b}) {
      if (r < 0 || r >= static_cast<int>(rows.size())) continue;
      ++count[r];
      corridor_of[r] = static_cast<int>(ci);
    }
  }
  CostMap walled = cost;
  draw_row_walls(rows, &walled);
  int lanes = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (count[r] != 1 || rows[r].line.size() < 2) continue;
    const Corridor& c = graph->corridors[corridor_of[r]];
    if (c.nodes.size() < 2) continue;
    const auto lane = side_lane(rows[r].line, c, *graph, walled, config.driving_region);
    if (!lane) continue;
    add_chain(*lane, c.nodes.front(), c.nodes.back(), config.l_max_m, false, graph);
    ++lanes;
  }
  return lanes;
}

ConnectorReport connect_components(const std::vector<TreeRow>& rows, const CostMap& cost,
                                   const GraphConfig& config, TopoGraph* graph) {
  ConnectorReport report;
  const std::vector<std::vector<int>> comps = graph->components();
  if (comps.size() < 2 || config.connector_max_m <= 0.0) return report;
  std::vector<int> comp(graph->nodes.size(), -1);
  for (std::size_t c = 0; c < comps.size(); ++c) {
    for (const int n : comps[c]) comp[n] = static_cast<int>(c);
  }
  const std::vector<Candidate> cands =
      candidates(*graph, ports_by_component(*graph, comp), config.connector_max_m);
  CostMap walled = cost;
  draw_row_walls(rows, &walled);
  DisjointSets sets(comps.size());
  for (const Candidate& c : cands) {
    if (sets.find(c.ca) == sets.find(c.cb)) continue;
    bool joined = false;
    for (const PortPair& p : c.pairs) {
      if (p.gap_m > config.connector_max_m) break;
      const auto line = connector_path(walled, graph->nodes[p.a], graph->nodes[p.b]);
      if (!line) continue;
      report.unknown_m += unknown_length_m(cost, *line);
      report.length_m += add_chain(*line, p.a, p.b, config.l_max_m, true, graph);
      ++report.connectors;
      sets.join(c.ca, c.cb);
      joined = true;
      break;
    }
    if (!joined) {
      report.notes.push_back(describe(
          c, *graph, "no path between their nearest headland nodes avoids the tree rows"));
    }
  }
  // Parts no candidate reached: every other part is more than connector_max_m away.
  std::vector<bool> near(comps.size(), false);
  for (const Candidate& c : cands) near[c.ca] = near[c.cb] = true;
  for (std::size_t c = 0; c < comps.size(); ++c) {
    if (near[c]) continue;
    const int n = comps[c].front();
    report.notes.push_back("graph: the part with node " + std::to_string(n) + " (" +
                           format_double(graph->nodes[n].x()) + ", " +
                           format_double(graph->nodes[n].y()) + ") lies more than " +
                           "graph.connector_max_m = " + format_double(config.connector_max_m) +
                           " m from every other part");
  }
  return report;
}

}  // namespace agronav
