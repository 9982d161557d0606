// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/route_search.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include "agronav/core/util.hpp"

namespace agronav {
namespace {

struct HeapItem {
  double d;
  int node;
  bool operator>(const HeapItem& o) const { return d > o.d; }
};

/// Per-thread Dijkstra state; entries touched by a search are reset after it.
struct Scratch {
  std::vector<double> dist;
  std::vector<int> prev;  ///< ≥ 0: the CSR arc we came by; −1 − i: straight from source snap i
  std::vector<int> touched;
  detail::MinHeap<HeapItem> heap;

  void ensure(std::size_t n) {
    if (dist.size() < n) {
      dist.resize(n, std::numeric_limits<double>::infinity());
      prev.resize(n, -1);
    }
  }
  void reset() {
    for (const int i : touched) {
      dist[i] = std::numeric_limits<double>::infinity();
      prev[i] = -1;
    }
    touched.clear();
    heap.clear();
  }
  void relax(int v, double d, int p) {
    if (d < dist[v]) {
      if (!std::isfinite(dist[v])) touched.push_back(v);
      dist[v] = d;
      prev[v] = p;
      heap.push({d, v});
    }
  }
  HeapItem pop() { return heap.pop(); }
};

// Not inlined (see grid_search.cpp's scratch()).
[[gnu::noinline]] Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

/// A snap point as (chain, position along it).
using ChainPoint = std::pair<int, double>;

/// The best target so far: its distance, the junction its chain is entered from (−1: along the
/// source's own chain, −2: none yet), and the source and target indices.
struct Best {
  double d = std::numeric_limits<double>::infinity();
  int end = -2;
  std::size_t from = 0, to = 0;
};

/// Targets on the same chain as a source, reached along that chain without a junction.
Best same_chain_best(const std::vector<ChainPoint>& src, const std::vector<ChainPoint>& dst) {
  Best best;
  for (std::size_t i = 0; i < src.size(); ++i) {
    for (std::size_t j = 0; j < dst.size(); ++j) {
      if (src[i].first != dst[j].first) continue;
      const double d = std::abs(src[i].second - dst[j].second);
      if (d < best.d) best = {d, -1, i, j};
    }
  }
  return best;
}

/// Dijkstra over the junctions from every source's chain ends, with early exit; improves *best
/// wherever a junction at the end of a target's chain leads to a nearer target.
void search_junctions(const RouteGraph& g, const std::vector<ChainPoint>& src,
                      const std::vector<ChainPoint>& dst, Scratch& s, Best* best) {
  for (std::size_t i = 0; i < src.size(); ++i) {
    const RouteGraph::Chain& c = g.chains()[src[i].first];
    s.relax(c.u, src[i].second, -1 - static_cast<int>(i));
    s.relax(c.v, c.length - src[i].second, -1 - static_cast<int>(i));
  }
  while (!s.heap.empty()) {
    const HeapItem top = s.pop();
    if (top.d > s.dist[top.node]) continue;
    if (top.d >= best->d) break;  // nothing left can improve the target
    const int u = top.node;
    for (std::size_t j = 0; j < dst.size(); ++j) {
      const RouteGraph::Chain& c = g.chains()[dst[j].first];
      if (u == c.u && top.d + dst[j].second < best->d) {
        *best = {top.d + dst[j].second, u, best->from, j};
      }
      if (u == c.v && top.d + (c.length - dst[j].second) < best->d) {
        *best = {top.d + (c.length - dst[j].second), u, best->from, j};
      }
    }
    for (int k = g.offset(u); k < g.offset(u + 1); ++k) s.relax(g.head(k), top.d + g.weight(k), k);
  }
}

/// The route of a best target reached through junctions: the source chain from its snap point to
/// the junction it leaves by, the chains walked, then the target chain to its snap point.
void trace_route(const RouteGraph& g, const std::vector<ChainPoint>& src,
                 const std::vector<ChainPoint>& dst, const std::vector<Snap>& from,
                 const Scratch& s, Best* best, Polyline2D* out) {
  std::vector<int> arcs;  // chain-graph arcs walked, from the source side
  int v = best->end;
  while (s.prev[v] >= 0) {
    arcs.push_back(s.prev[v]);
    v = g.tail(s.prev[v]);
  }
  best->from = static_cast<std::size_t>(-1 - s.prev[v]);
  std::reverse(arcs.begin(), arcs.end());
  const RouteGraph::Chain& cf = g.chains()[src[best->from].first];
  out->push_back(from[best->from].point);
  g.append_chain(src[best->from].first, src[best->from].second, v == cf.u ? 0.0 : cf.length, out);
  for (const int k : arcs) {
    const int ci = g.chain_of_arc(k);
    const RouteGraph::Chain& c = g.chains()[ci];
    const bool fwd = g.tail(k) == c.u && g.head(k) == c.v;
    g.append_chain(ci, fwd ? 0.0 : c.length, fwd ? c.length : 0.0, out);
  }
  const RouteGraph::Chain& ct = g.chains()[dst[best->to].first];
  g.append_chain(dst[best->to].first, best->end == ct.u ? 0.0 : ct.length, dst[best->to].second,
                 out);
}

}  // namespace

bool shortest_route(const RouteGraph& g, const std::vector<Snap>& from, const std::vector<Snap>& to,
                    Polyline2D* out, std::size_t* to_index) {
  auto chain_point = [&](const Snap& sn) {
    return ChainPoint{g.chain_of(sn.edge), g.chain_position(sn.edge, sn.t)};
  };
  std::vector<ChainPoint> src, dst;
  for (const Snap& sn : from) src.push_back(chain_point(sn));
  for (const Snap& sn : to) dst.push_back(chain_point(sn));
  Best best = same_chain_best(src, dst);
  Scratch& s = scratch();
  s.ensure(g.graph().nodes.size());
  search_junctions(g, src, dst, s, &best);
  const bool found = best.end != -2;
  if (found) {
    out->clear();
    if (best.end == -1) {
      out->push_back(from[best.from].point);
      g.append_chain(src[best.from].first, src[best.from].second, dst[best.to].second, out);
    } else {
      trace_route(g, src, dst, from, s, &best, out);
    }
    out->back() = to[best.to].point;
    *to_index = best.to;
  }
  s.reset();
  return found;
}

}  // namespace agronav
