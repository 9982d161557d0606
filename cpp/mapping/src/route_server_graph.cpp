// SPDX-License-Identifier: Apache-2.0
// The graph at Nav2 Route Server spacing: chains of degree-2 nodes resampled to a few metres.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/mapping/graph.hpp"

namespace agronav {
namespace {

/// A chain may leave out the nodes within this of the chord that replaces them [m].
constexpr double kChordTolerance_m = 0.05;

/// What an edge is: chains merge only edges of one kind.
struct Kind {
  bool lateral = false;
  bool connector = false;
  int corridor = -1;  ///< the corridor of a longitudinal edge
  bool operator==(const Kind& o) const {
    return lateral == o.lateral && connector == o.connector && corridor == o.corridor;
  }
};

Kind kind_of(const TopoGraph& g, const TopoGraph::Edge& e) {
  Kind k{e.lateral, e.connector, -1};
  const int ca = g.node_corridor[e.a], cb = g.node_corridor[e.b];
  if (!e.lateral && ca == cb) k.corridor = ca;
  return k;
}

class Resampler {
 public:
  Resampler(const TopoGraph& g, double spacing_m)
      : g_(g), spacing_(spacing_m), n_(static_cast<int>(g.nodes.size())), adj_(n_),
        keep_(n_, 0), done_(g.edges.size(), 0) {}

  TopoGraph run();

 private:
  struct Piece {
    int a, b;
    double length_m;
    Kind kind;
  };

  void mark_fixed_nodes();
  void walk(int from, std::size_t first_edge);
  void add_chain(const std::vector<int>& chain, const std::vector<double>& s, const Kind& kind);

  const TopoGraph& g_;
  const double spacing_;
  const int n_;
  std::vector<std::vector<std::size_t>> adj_;  // edge indices per node
  std::vector<char> keep_;                      // the node is in the result
  std::vector<char> done_;                      // the edge is in a chain already walked
  std::vector<Piece> pieces_;                   // the result's edges, in dense node indices
  SimplifyBuffers simplify_;
};

/// Nodes that stay whatever the spacing: junctions and dead ends, corridor ends, and the nodes
/// where edges of different kinds meet.
void Resampler::mark_fixed_nodes() {
  for (std::size_t k = 0; k < g_.edges.size(); ++k) {
    const auto& e = g_.edges[k];
    if (e.a < 0 || e.b < 0 || e.a >= n_ || e.b >= n_) {
      throw std::invalid_argument("route_server_graph: edge " + std::to_string(k) +
                                  " refers to a node that does not exist");
    }
    adj_[e.a].push_back(k);
    adj_[e.b].push_back(k);
  }
  for (int i = 0; i < n_; ++i) {
    const auto& inc = adj_[i];
    if (inc.size() != 2 || g_.edges[inc[0]].a == g_.edges[inc[0]].b ||
        !(kind_of(g_, g_.edges[inc[0]]) == kind_of(g_, g_.edges[inc[1]]))) {
      keep_[i] = 1;
    }
  }
  for (const Corridor& c : g_.corridors) {
    if (c.nodes.empty()) continue;
    for (int v : {c.nodes.front(), c.nodes.back()}) {
      if (v >= 0 && v < n_) keep_[v] = 1;
    }
  }
}

/// Follows the chain that leaves node `from` by edge `first_edge` up to the next kept node.
void Resampler::walk(int from, std::size_t first_edge) {
  std::vector<int> chain{from};
  std::vector<double> s{0.0};
  const Kind kind = kind_of(g_, g_.edges[first_edge]);
  std::size_t e = first_edge;
  int cur = from;
  while (true) {
    done_[e] = 1;
    const int next = g_.edges[e].a == cur ? g_.edges[e].b : g_.edges[e].a;
    chain.push_back(next);
    s.push_back(s.back() + g_.edges[e].length_m);
    cur = next;
    if (keep_[cur]) break;
    e = adj_[cur][0] == e ? adj_[cur][1] : adj_[cur][0];  // degree 2: the other edge
  }
  add_chain(chain, s, kind);
}

/// Keeps the chain's bends (Douglas–Peucker at kChordTolerance_m) and, between them, the nodes
/// nearest to equal steps of about spacing_; records the pieces between kept nodes.
void Resampler::add_chain(const std::vector<int>& chain, const std::vector<double>& s,
                          const Kind& kind) {
  Polyline2D line;
  for (int v : chain) line.push_back(g_.nodes[v]);
  Polyline2D simplified;
  simplify_polyline_into(
      line, kChordTolerance_m, [](const Eigen::Vector2d&, const Eigen::Vector2d&) { return true; },
      &simplify_, &simplified);
  std::vector<char> bend(chain.size(), 1);  // a chain of 2 nodes keeps both
  if (chain.size() > 2) bend = simplify_.keep;
  if (chain.front() == chain.back() && chain.size() > 2) {
    bend[chain.size() / 2] = 1;  // a loop: never a piece from a node to itself
  }
  std::vector<std::size_t> kept{0};
  std::size_t i0 = 0;
  for (std::size_t i = 1; i < chain.size(); ++i) {
    if (!bend[i]) continue;
    const double len = s[i] - s[i0];
    const long steps = std::max(1L, std::lround(len / spacing_));
    std::size_t j = i0 + 1;
    for (long q = 1; q < steps; ++q) {
      const double target = s[i0] + len * static_cast<double>(q) / static_cast<double>(steps);
      while (j + 1 < i && std::abs(s[j + 1] - target) <= std::abs(s[j] - target)) ++j;
      if (j < i && j > kept.back()) kept.push_back(j);
    }
    kept.push_back(i);
    i0 = i;
  }
  for (std::size_t k = 0; k < kept.size(); ++k) keep_[chain[kept[k]]] = 1;
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
    pieces_.push_back({chain[kept[k]], chain[kept[k + 1]], s[kept[k + 1]] - s[kept[k]], kind});
  }
}

TopoGraph Resampler::run() {
  mark_fixed_nodes();
  auto walk_all_from = [&](int v) {
    for (std::size_t e : adj_[v]) {
      if (!done_[e]) walk(v, e);
    }
  };
  for (int v = 0; v < n_; ++v) {
    if (keep_[v]) walk_all_from(v);
  }
  // Edges left are on cycles of degree-2 nodes only: each cycle starts at its first node.
  for (std::size_t e = 0; e < g_.edges.size(); ++e) {
    if (done_[e]) continue;
    keep_[g_.edges[e].a] = 1;
    walk_all_from(g_.edges[e].a);
  }
  TopoGraph out;
  std::vector<int> index(n_, -1);
  for (int v = 0; v < n_; ++v) {
    if (!keep_[v]) continue;
    index[v] = static_cast<int>(out.nodes.size());
    out.nodes.push_back(g_.nodes[v]);
    out.node_corridor.push_back(g_.node_corridor[v]);
  }
  for (const Piece& p : pieces_) {
    out.edges.push_back({index[p.a], index[p.b], p.length_m, p.kind.lateral, p.kind.connector});
  }
  for (const Corridor& c : g_.corridors) {
    Corridor k = c;
    k.nodes.clear();
    for (int v : c.nodes) {
      if (v >= 0 && v < n_ && index[v] >= 0) k.nodes.push_back(index[v]);
    }
    out.corridors.push_back(std::move(k));
  }
  return out;
}

}  // namespace

TopoGraph route_server_graph(const TopoGraph& graph, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw std::invalid_argument("route_server_graph: spacing_m must be positive and finite");
  }
  if (graph.node_corridor.size() != graph.nodes.size()) {
    throw std::invalid_argument("route_server_graph: node_corridor must hold one entry per node");
  }
  return Resampler(graph, spacing_m).run();
}

}  // namespace agronav
