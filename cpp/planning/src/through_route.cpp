// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/through_route.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <utility>

#include "agronav/core/util.hpp"

namespace agronav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A point on its chain.
struct OnChain {
  int chain = -1;
  double s = 0.0;  ///< position along the chain [m]
};

/// Dijkstra over the chain graph from node x, never along the banned chains; stops once every
/// target is settled. With `cycle`, x is not settled at the start: distance(x) is then the
/// shortest loop from x back to x (leaving and returning along other chains). One per thread,
/// reused by every search (generation stamps say which entries belong to the current one), so a
/// search costs what it visits, not the size of the graph; its answers hold until the next run.
class JunctionSearch {
 public:
  void run(const RouteGraph& g, int x, int ban_a, int ban_b, std::initializer_list<int> targets,
           bool cycle = false) {
    const std::size_t n = g.graph().nodes.size();
    if (dist_.size() < n) {
      dist_.resize(n);
      prev_arc_.resize(n);
      seen_.resize(n, 0);
      settled_.resize(n, 0);
    }
    if (++gen_ == 0) {  // wrapped: clear once every 2^32 searches
      std::fill(seen_.begin(), seen_.end(), 0);
      std::fill(settled_.begin(), settled_.end(), 0);
      gen_ = 1;
    }
    source_ = x;
    heap_.clear();
    if (!cycle) relax(x, 0.0, -1);
    for (int k = g.offset(x); cycle && k < g.offset(x + 1); ++k) {
      const int c = g.chain_of_arc(k);
      if (c == ban_a || c == ban_b) continue;
      relax(g.head(k), g.weight(k), k);
    }
    std::size_t left = targets.size();
    while (!heap_.empty() && left > 0) {
      const auto [d, u] = heap_.pop();
      if (settled_[u] == gen_) continue;
      settled_[u] = gen_;
      left -= static_cast<std::size_t>(std::count(targets.begin(), targets.end(), u));
      for (int k = g.offset(u); k < g.offset(u + 1); ++k) {
        const int c = g.chain_of_arc(k);
        if (c == ban_a || c == ban_b) continue;
        relax(g.head(k), d + g.weight(k), k);
      }
    }
  }

  double distance(int v) const { return seen_[v] == gen_ ? dist_[v] : kInf; }

  /// Appends the chains from the source to y (each arc's chain walked from its tail to its head).
  void append(const RouteGraph& g, int y, Polyline2D* out) {
    arcs_.clear();
    for (int v = y; seen_[v] == gen_ && prev_arc_[v] >= 0;) {
      arcs_.push_back(prev_arc_[v]);
      v = g.tail(prev_arc_[v]);
      if (v == source_) break;
    }
    for (auto it = arcs_.rbegin(); it != arcs_.rend(); ++it) {
      const RouteGraph::Chain& c = g.chains()[g.chain_of_arc(*it)];
      const bool forward = c.u == g.tail(*it);
      g.append_chain(g.chain_of_arc(*it), forward ? 0.0 : c.length, forward ? c.length : 0.0,
                     out);
    }
  }

 private:
  using Item = std::pair<double, int>;

  void relax(int v, double d, int arc) {
    if (d < distance(v)) {
      seen_[v] = gen_;
      dist_[v] = d;
      prev_arc_[v] = arc;
      heap_.push({d, v});
    }
  }

  int source_ = -1;
  std::vector<double> dist_;
  std::vector<int> prev_arc_;
  std::vector<std::uint32_t> seen_, settled_;  ///< == gen_: dist_ and prev_arc_ valid; settled
  std::uint32_t gen_ = 0;
  detail::MinHeap<Item> heap_;
  std::vector<int> arcs_;
};

// Not inlined (see grid_search.cpp's scratch()).
[[gnu::noinline]] JunctionSearch& junction_search() {
  thread_local JunctionSearch s;
  return s;
}

/// One transition's cost and how to draw it.
struct Step {
  double cost = kInf;
  bool direct = false;  ///< along the one chain, without leaving it
  bool loop = false;    ///< out of a chain end and back into it there, round other chains
  int from_dir = 0, to_dir = 0;
};

double chain_end_s(const RouteGraph::Chain& c, int dir) { return dir > 0 ? c.length : 0.0; }

}  // namespace

ChainDirection direction_of_heading(const RouteGraph& graph, const Snap& s, double yaw_rad) {
  const auto& e = graph.graph().edges[static_cast<std::size_t>(s.edge)];
  const double s0 = graph.chain_position(s.edge, 0.0), s1 = graph.chain_position(s.edge, 1.0);
  Eigen::Vector2d tangent = graph.graph().nodes[e.b] - graph.graph().nodes[e.a];
  if (s1 < s0) tangent = -tangent;  // along the chain
  if (!(tangent.norm() > 0.0)) return 0;
  const double c = tangent.normalized().dot(Eigen::Vector2d(std::cos(yaw_rad), std::sin(yaw_rad)));
  return c > 0.5 ? 1 : (c < -0.5 ? -1 : 0);
}

bool through_route(const RouteGraph& graph, const std::vector<Snap>& points,
                   const std::vector<ChainDirection>& dirs, Polyline2D* out) {
  const std::size_t n = points.size();
  if (n < 2) return false;
  std::vector<OnChain> at(n);
  for (std::size_t i = 0; i < n; ++i) {
    at[i].chain = graph.chain_of(points[i].edge);
    at[i].s = graph.chain_position(points[i].edge, points[i].t);
  }
  const auto& chains = graph.chains();
  auto allowed = [&](std::size_t i, int d) { return dirs.empty() || dirs[i] == 0 || dirs[i] == d; };
  // best[i][0 | 1]: shortest through route to point i arriving in direction +1 | −1.
  std::vector<std::array<double, 2>> best(n, {kInf, kInf});
  std::vector<std::array<Step, 2>> how(n);
  for (int di = 0; di < 2; ++di) best[0][di] = allowed(0, di == 0 ? 1 : -1) ? 0.0 : kInf;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const RouteGraph::Chain& ci = chains[at[i].chain];
    const RouteGraph::Chain& cj = chains[at[i + 1].chain];
    for (int di = 0; di < 2; ++di) {
      if (best[i][di] == kInf) continue;
      const int d = di == 0 ? 1 : -1;
      const int x = d > 0 ? ci.v : ci.u;
      const double a = d > 0 ? ci.length - at[i].s : at[i].s;
      JunctionSearch& search = junction_search();
      search.run(graph, x, at[i].chain, at[i + 1].chain, {cj.u, cj.v});
      const double to_u = search.distance(cj.u), to_v = search.distance(cj.v);
      const bool same = at[i].chain == at[i + 1].chain;
      double loop_mid = -1.0;  // the loop from x back to x, searched when first needed
      for (int dj = 0; dj < 2; ++dj) {
        const int e = dj == 0 ? 1 : -1;
        if (!allowed(i + 1, e)) continue;
        Step st;
        st.from_dir = d;
        st.to_dir = e;
        const int y = e > 0 ? cj.u : cj.v;
        const double b = e > 0 ? at[i + 1].s : cj.length - at[i + 1].s;
        // Leaving a chain at x and entering it again at x needs a loop through other chains
        // (a U-turn at its end would be a reversal).
        const bool loop = x == y && same;
        if (loop && loop_mid < 0.0) {
          search.run(graph, x, at[i].chain, -1, {x}, true);
          loop_mid = search.distance(x);
        }
        const double mid = loop ? loop_mid : (y == cj.u ? to_u : to_v);
        st.cost = best[i][di] + a + mid + b;
        st.loop = loop;
        const double ahead = (at[i + 1].s - at[i].s) * d;
        if (at[i].chain == at[i + 1].chain && d == e && ahead >= 0.0 &&
            best[i][di] + ahead <= st.cost) {
          st.cost = best[i][di] + ahead;
          st.direct = true;
        }
        if (st.cost < best[i + 1][dj]) {
          best[i + 1][dj] = st.cost;
          how[i + 1][dj] = st;
        }
      }
    }
  }
  int dj = best[n - 1][0] <= best[n - 1][1] ? 0 : 1;
  if (best[n - 1][dj] == kInf) return false;
  // Back-track the chosen directions, then draw the route forwards.
  std::vector<Step> steps(n);
  for (std::size_t i = n - 1; i > 0; --i) {
    steps[i] = how[i][dj];
    dj = steps[i].from_dir > 0 ? 0 : 1;
  }
  out->assign(1, points[0].point);
  for (std::size_t i = 1; i < n; ++i) {
    const Step& st = steps[i];
    const OnChain p = at[i - 1], q = at[i];
    if (st.direct) {
      graph.append_chain(p.chain, p.s, q.s, out);
      continue;
    }
    const RouteGraph::Chain& ci = chains[p.chain];
    const RouteGraph::Chain& cj = chains[q.chain];
    graph.append_chain(p.chain, p.s, chain_end_s(ci, st.from_dir), out);
    const int x = st.from_dir > 0 ? ci.v : ci.u, y = st.to_dir > 0 ? cj.u : cj.v;
    JunctionSearch& search = junction_search();
    search.run(graph, x, p.chain, st.loop ? -1 : q.chain, {y}, st.loop);
    search.append(graph, y, out);
    graph.append_chain(q.chain, chain_end_s(cj, -st.to_dir), q.s, out);
  }
  return true;
}

}  // namespace agronav
