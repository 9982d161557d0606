// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/route_graph.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

namespace agronav {

RouteGraph::RouteGraph(const TopoGraph& graph, const GridLegPlanner& grid) : graph_(graph) {
  check_nodes_and_edges();
  std::vector<Arc> arcs = usable_arcs(grid);
  add_bridges(grid, &arcs);
  build_csr(arcs);
  label_components();
  contract_chains();
}

void RouteGraph::check_nodes_and_edges() const {
  const int n = static_cast<int>(graph_.nodes.size());
  for (int v = 0; v < n; ++v) {
    if (!graph_.nodes[v].allFinite()) {
      throw std::invalid_argument("Planner: graph node " + std::to_string(v) + " is not finite");
    }
  }
  for (std::size_t e = 0; e < graph_.edges.size(); ++e) {
    const auto& ed = graph_.edges[e];
    if (ed.a < 0 || ed.b < 0 || ed.a >= n || ed.b >= n) {
      throw std::invalid_argument("Planner: graph edge " + std::to_string(e) +
                                  " names a node that does not exist");
    }
    if (ed.a == ed.b) {
      throw std::invalid_argument("Planner: graph edge " + std::to_string(e) + " joins node " +
                                  std::to_string(ed.a) + " to itself");
    }
  }
}

std::vector<RouteGraph::Arc> RouteGraph::usable_arcs(const GridLegPlanner& grid) {
  edge_ok_.assign(graph_.edges.size(), 0);
  std::vector<Arc> arcs;
  for (std::size_t e = 0; e < graph_.edges.size(); ++e) {
    const auto& ed = graph_.edges[e];
    const Eigen::Vector2d& a = graph_.nodes[ed.a];
    const Eigen::Vector2d& b = graph_.nodes[ed.b];
    if (!segment_is_free(grid.cost(), a, b, grid.obstacles())) {
      // A connector across unseen ground is the map's only link between two parts: it is
      // routed over when legs may cross unknown cells, and the route says so.
      ObstacleModel over_unknown = grid.obstacles();
      over_unknown.allow_unknown = true;
      if (!(ed.connector && grid.retries_unknown() &&
            segment_is_free(grid.cost(), a, b, over_unknown))) {
        continue;
      }
      crosses_unknown_ = true;
    }
    edge_ok_[e] = 1;
    ++n_usable_;
    arcs.push_back({ed.a, ed.b, (a - b).norm(), static_cast<int>(e)});  // weight = length
  }
  return arcs;
}

/// Where graph edges touch obstacle cells (a connector through a canopy, say), the blocked
/// stretch is bridged by a Theta* path on the cost map between the free nodes at its ends; a
/// bridge much longer than the stretch it replaces is dropped.
void RouteGraph::add_bridges(const GridLegPlanner& grid, std::vector<Arc>* arcs) {
  const int n = static_cast<int>(graph_.nodes.size());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> touches_blocked(n, 0), has_usable(n, 0);
  for (std::size_t e = 0; e < graph_.edges.size(); ++e) {
    const auto& ed = graph_.edges[e];
    if (edge_ok_[e]) {
      has_usable[ed.a] = has_usable[ed.b] = 1;
    } else {
      touches_blocked[ed.a] = touches_blocked[ed.b] = 1;
      parent[find(ed.a)] = find(ed.b);
    }
  }
  const CostMap& cost = grid.cost();
  const GridGeometry& geo = cost.geometry;
  std::vector<std::vector<int>> groups(n);
  for (int v = 0; v < n; ++v) {
    const auto c = geo.world_to_cell(graph_.nodes[v].x(), graph_.nodes[v].y());
    const bool free = c && !grid.obstacles().blocks(cost.at(c->x(), c->y()));
    if (touches_blocked[v] && has_usable[v] && free) groups[find(v)].push_back(v);
  }
  const int margin = static_cast<int>(std::ceil(2.0 / geo.resolution_m));
  for (const auto& ends : groups) {
    if (ends.size() < 2 || ends.size() > 6) continue;
    for (std::size_t i = 0; i < ends.size(); ++i) {
      for (std::size_t j = i + 1; j < ends.size(); ++j) {
        const Eigen::Vector2d a = graph_.nodes[ends[i]], b = graph_.nodes[ends[j]];
        const auto ca = geo.world_to_cell(a.x(), a.y()), cb = geo.world_to_cell(b.x(), b.y());
        if (!ca || !cb) continue;
        const auto cells = theta_star(cost, *ca, *cb, grid.theta_star_config(), grid.obstacles(),
                                      window_around(geo, *ca, *cb, margin));
        if (!cells) continue;
        Polyline2D line = grid.to_polyline(a, b, *cells, grid.obstacles());
        double len = 0.0;
        for (std::size_t k = 1; k < line.size(); ++k) len += (line[k] - line[k - 1]).norm();
        if (len > 1.5 * (b - a).norm() + 2.0) continue;
        const int id = static_cast<int>(graph_.edges.size() + bridges_.size());
        bridges_.push_back({ends[i], std::move(line)});
        arcs->push_back({ends[i], ends[j], len, id});
      }
    }
  }
}

void RouteGraph::build_csr(const std::vector<Arc>& arcs) {
  const int n = static_cast<int>(graph_.nodes.size());
  std::vector<int> degree(n, 0);
  for (const Arc& a : arcs) {
    ++degree[a.a];
    ++degree[a.b];
  }
  offsets_.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + degree[i];
  nbr_.resize(offsets_[n]);
  nbr_chain_.resize(offsets_[n]);  // the graph edge (or bridge) id until contract_chains
  weight_.resize(offsets_[n]);
  std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
  for (const Arc& a : arcs) {
    nbr_[fill[a.a]] = a.b;
    nbr_chain_[fill[a.a]] = a.id;
    weight_[fill[a.a]++] = a.w;
    nbr_[fill[a.b]] = a.a;
    nbr_chain_[fill[a.b]] = a.id;
    weight_[fill[a.b]++] = a.w;
  }
}

void RouteGraph::label_components() {
  const int n = static_cast<int>(graph_.nodes.size());
  component_.assign(n, -1);
  int next = 0;
  std::vector<int> stack;
  for (int s = 0; s < n; ++s) {
    if (component_[s] >= 0) continue;
    component_[s] = next;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (int k = offsets_[u]; k < offsets_[u + 1]; ++k) {
        if (component_[nbr_[k]] < 0) {
          component_[nbr_[k]] = next;
          stack.push_back(nbr_[k]);
        }
      }
    }
    ++next;
  }
}

/// Contracts every run of degree-2 nodes into one chain between junction nodes (the graph is
/// bisected to L_max, so most nodes have degree 2), then replaces the CSR by the chain graph.
void RouteGraph::contract_chains() {
  const int n = static_cast<int>(graph_.nodes.size());
  std::vector<char> junction(n, 0);
  for (int v = 0; v < n; ++v) junction[v] = (offsets_[v + 1] - offsets_[v]) != 2;
  std::vector<char> used(nbr_.size(), 0);
  edge_chain_.assign(graph_.edges.size(), -1);
  edge_sa_.assign(graph_.edges.size(), 0.0);
  edge_dir_.assign(graph_.edges.size(), 1);
  for (int u = 0; u < n; ++u) {
    if (!junction[u]) continue;
    for (int k = offsets_[u]; k < offsets_[u + 1]; ++k) {
      if (!used[k]) walk_chain(u, k, junction, &used);
    }
  }
  for (int u = 0; u < n; ++u) {  // loops without a junction
    for (int k = offsets_[u]; k < offsets_[u + 1]; ++k) {
      if (!used[k]) {
        junction[u] = 1;
        walk_chain(u, k, junction, &used);
      }
    }
  }
  chains_to_csr();
}

/// Walks from junction u out along arc k through degree-2 nodes to the next junction, recording
/// the chain and the chain position of every edge on it.
void RouteGraph::walk_chain(int u, int k, const std::vector<char>& junction,
                            std::vector<char>* used) {
  const int n_edges = static_cast<int>(graph_.edges.size());
  auto reverse_arc = [&](int arc, int from) {
    const int v = nbr_[arc];
    for (int q = offsets_[v]; q < offsets_[v + 1]; ++q) {
      if (nbr_chain_[q] == nbr_chain_[arc] && nbr_[q] == from && !(*used)[q]) return q;
    }
    return -1;
  };
  Chain c;
  c.u = u;
  c.pts.push_back(graph_.nodes[u]);
  c.s.push_back(0.0);
  const int id = static_cast<int>(chains_.size());
  int x = u;
  while (true) {
    (*used)[k] = 1;
    const int back = reverse_arc(k, x);
    if (back >= 0) (*used)[back] = 1;
    const int y = nbr_[k], e = nbr_chain_[k];
    const double s0 = c.s.back();
    if (e >= n_edges) {
      const Bridge& br = bridges_[e - n_edges];
      const Polyline2D& line = br.line;
      auto add = [&](const Eigen::Vector2d& p) {
        c.s.push_back(c.s.back() + (p - c.pts.back()).norm());
        c.pts.push_back(p);
      };
      if (br.from == x) {
        for (std::size_t i = 1; i < line.size(); ++i) add(line[i]);
      } else {
        for (std::size_t i = line.size() - 1; i-- > 0;) add(line[i]);
      }
    } else {
      const double len = (graph_.nodes[y] - graph_.nodes[x]).norm();
      edge_chain_[e] = id;
      const bool fwd = graph_.edges[e].a == x;
      edge_sa_[e] = fwd ? s0 : s0 + len;
      edge_dir_[e] = fwd ? 1 : -1;
      c.s.push_back(s0 + len);
      c.pts.push_back(graph_.nodes[y]);
    }
    if (junction[y] || y == u) {
      c.v = y;
      break;
    }
    int next = -1;
    for (int q = offsets_[y]; q < offsets_[y + 1]; ++q) {
      if (!(*used)[q]) next = q;
    }
    if (next < 0) {
      c.v = y;
      break;
    }
    x = y;
    k = next;
  }
  c.length = c.s.back();
  chains_.push_back(std::move(c));
}

/// The chain graph as CSR over the node ids (only junctions have arcs).
void RouteGraph::chains_to_csr() {
  const int n = static_cast<int>(graph_.nodes.size());
  std::vector<int> degree(n, 0);
  for (const Chain& c : chains_) {
    ++degree[c.u];
    ++degree[c.v];
  }
  offsets_.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + degree[i];
  nbr_.assign(offsets_[n], 0);
  nbr_chain_.assign(offsets_[n], 0);
  weight_.assign(offsets_[n], 0.0);
  std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t ci = 0; ci < chains_.size(); ++ci) {
    const Chain& c = chains_[ci];
    nbr_[fill[c.u]] = c.v;
    nbr_chain_[fill[c.u]] = static_cast<int>(ci);
    weight_[fill[c.u]++] = c.length;
    nbr_[fill[c.v]] = c.u;
    nbr_chain_[fill[c.v]] = static_cast<int>(ci);
    weight_[fill[c.v]++] = c.length;
  }
}

double RouteGraph::chain_position(int e, double t) const {
  const auto& ed = graph_.edges[e];
  const double len = (graph_.nodes[ed.b] - graph_.nodes[ed.a]).norm();
  return edge_sa_[e] + edge_dir_[e] * t * len;
}

void RouteGraph::append_chain(int ci, double s0, double s1, Polyline2D* out) const {
  const Chain& c = chains_[ci];
  auto at = [&](double sv) {
    const auto it = std::upper_bound(c.s.begin(), c.s.end(), sv);
    std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - c.s.begin()));
    i = std::min(i, c.s.size() - 1);
    const double len = c.s[i] - c.s[i - 1];
    const double t = len > 0.0 ? std::clamp((sv - c.s[i - 1]) / len, 0.0, 1.0) : 0.0;
    return Eigen::Vector2d(c.pts[i - 1] + t * (c.pts[i] - c.pts[i - 1]));
  };
  // The chain's points strictly between s0 and s1 (c.s never decreases: they are one range).
  const double lo_s = std::min(s0, s1), hi_s = std::max(s0, s1);
  const std::size_t lo = std::upper_bound(c.s.begin(), c.s.end(), lo_s) - c.s.begin();
  const std::size_t hi = std::lower_bound(c.s.begin() + lo, c.s.end(), hi_s) - c.s.begin();
  if (lo < hi) {
    if (s1 >= s0) {
      out->insert(out->end(), c.pts.begin() + lo, c.pts.begin() + hi);
    } else {
      out->insert(out->end(), std::make_reverse_iterator(c.pts.begin() + hi),
                  std::make_reverse_iterator(c.pts.begin() + lo));
    }
  }
  out->push_back(at(s1));
}

int RouteGraph::tail(int k) const {
  const auto it = std::upper_bound(offsets_.begin(), offsets_.end(), k);
  return static_cast<int>(it - offsets_.begin()) - 1;
}

}  // namespace agronav
