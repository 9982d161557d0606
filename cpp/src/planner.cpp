// SPDX-License-Identifier: Apache-2.0
// The online stage: snap to the graph, Dijkstra leg by leg through the via points, Theta* on the
// cost map for the entry, the exit and the legs the graph cannot serve, then B-spline smoothing
// with a safety check and uniform resampling.
#include "agronav/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "agronav/grid_search.hpp"
#include "agronav/ransac.hpp"
#include "agronav/smoothing.hpp"
#include "util.hpp"

namespace agronav {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "OK";
    case PlanStatus::kStartOutsideMap:
      return "START_OUTSIDE_MAP";
    case PlanStatus::kGoalOutsideMap:
      return "GOAL_OUTSIDE_MAP";
    case PlanStatus::kStartOccupied:
      return "START_OCCUPIED";
    case PlanStatus::kGoalOccupied:
      return "GOAL_OCCUPIED";
    case PlanStatus::kInvalidVia:
      return "INVALID_VIA";
    case PlanStatus::kNoValidPath:
      return "NO_VALID_PATH";
  }
  return "UNKNOWN";
}

const char* to_string(PlanMethod method) {
  switch (method) {
    case PlanMethod::kAgronav:
      return "agronav";
    case PlanMethod::kAStar:
      return "astar";
    case PlanMethod::kThetaStar:
      return "thetastar";
    case PlanMethod::kRansac:
      return "ransac";
  }
  return "unknown";
}

PlanMethod plan_method_from_string(const std::string& s) {
  if (s == "agronav") return PlanMethod::kAgronav;
  if (s == "astar") return PlanMethod::kAStar;
  if (s == "thetastar" || s == "theta_star") return PlanMethod::kThetaStar;
  if (s == "ransac") return PlanMethod::kRansac;
  throw std::invalid_argument("method '" + s + "' is not one of agronav, astar, thetastar, ransac");
}

void validate(const PlannerConfig& c) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("PlannerConfig.") + name + " must be positive");
    }
  };
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("PlannerConfig.") + name + " must be >= 0");
    }
  };
  positive(c.resample_step_m, "resample_step_m");
  non_negative(c.max_snap_distance_m, "max_snap_distance_m");
  non_negative(c.entry_window_margin_m, "entry_window_margin_m");
  non_negative(c.fallback_window_margin_m, "fallback_window_margin_m");
  positive(c.smoothing_spacing_m, "smoothing_spacing_m");
  non_negative(c.simplify_tolerance_m, "simplify_tolerance_m");
  if (c.smoothing_cost_margin < 0) {
    throw std::invalid_argument("PlannerConfig.smoothing_cost_margin must be >= 0");
  }
  if (c.max_repair_iterations < 0 || c.max_repair_iterations > 10) {
    throw std::invalid_argument("PlannerConfig.max_repair_iterations must be in [0, 10]");
  }
  if (c.lethal_from < 1) throw std::invalid_argument("PlannerConfig.lethal_from must be >= 1");
  non_negative(c.w_euc_cost, "w_euc_cost");
  non_negative(c.w_traversal_cost, "w_traversal_cost");
}

namespace {

/// x² (std::hypot is exact against overflow but several times slower; grid distances do not
/// overflow).
constexpr double sq(double v) { return v * v; }

using detail::Clock;
using detail::ms_since;
/// The nearest point of the graph to a query: on edge `edge` at fraction t from its node a.
struct Snap {
  int edge = -1;
  double t = 0.0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double distance = std::numeric_limits<double>::infinity();
};

struct HeapItem {
  double d;
  int node;
  bool operator>(const HeapItem& o) const { return d > o.d; }
};

/// Per-thread Dijkstra state; entries touched by a search are reset after it.
struct GraphScratch {
  std::vector<double> dist;
  std::vector<int> prev;
  std::vector<int> touched;
  std::vector<HeapItem> heap;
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
};

GraphScratch& graph_scratch() {
  thread_local GraphScratch s;
  return s;
}

}  // namespace

struct Planner::Impl {
  std::shared_ptr<const OrchardMap> map;
  PlannerConfig config;
  ThetaStarConfig theta;
  AStarConfig astar_cfg;
  SmoothingConfig smoothing;

  // Graph over the usable edges, CSR.
  std::vector<int> offsets, nbr, nbr_edge;
  std::vector<double> weight;
  std::vector<char> edge_ok;
  std::vector<int> component;
  std::size_t n_usable = 0;
  bool has_unknown = false;  // the cost map holds unknown cells
  /// The cost map's geometry and size at construction: everything above was derived from them.
  GridGeometry cost_geometry;
  std::size_t cost_cells = 0;
  /// Bridges around blocked stretches of the graph: arc id edges.size() + i, polyline from node.
  struct Bridge {
    int from;
    Polyline2D line;
  };
  std::vector<Bridge> bridges;
  /// Runs of degree-2 nodes between junctions; the search graph's arcs are these chains.
  struct Chain {
    int u = -1, v = -1;
    double length = 0.0;
    Polyline2D pts;         // from u to v
    std::vector<double> s;  // arc length of each point from u
  };
  std::vector<Chain> chains;
  std::vector<int> edge_chain;  // chain of each usable edge
  std::vector<double> edge_sa;  // chain position of the edge's node a
  std::vector<int> edge_dir;    // +1: node b lies further along the chain

  // Uniform bucket grid over the usable edges.
  double bucket_m = 1.0;
  Eigen::Vector2d bucket_origin = Eigen::Vector2d::Zero();
  int bx = 0, by = 0;
  std::vector<int> bucket_offsets, bucket_edges;

  Impl(std::shared_ptr<const OrchardMap> m, PlannerConfig c) : map(std::move(m)), config(c) {
    if (!map) throw std::invalid_argument("Planner: map is null");
    validate(config);
    const CostMap& cost = map->cost;
    if (cost.geometry.width <= 0 || cost.geometry.height <= 0 ||
        cost.data.size() != cost.geometry.size()) {
      throw std::invalid_argument("Planner: the map's cost map is empty or inconsistent");
    }
    theta.w_euc_cost = config.w_euc_cost;
    theta.w_traversal_cost = config.w_traversal_cost;
    theta.allow_unknown = astar_cfg.allow_unknown = config.allow_unknown;
    theta.lethal_from = astar_cfg.lethal_from = config.lethal_from;
    smoothing.control_spacing_m = config.smoothing_spacing_m;
    smoothing.simplify_tolerance_m = config.simplify_tolerance_m;
    smoothing.resample_step_m = config.resample_step_m;
    smoothing.cost_margin = config.smoothing_cost_margin;
    smoothing.max_repair_iterations = config.max_repair_iterations;
    smoothing.lethal_from = config.lethal_from;
    smoothing.allow_unknown = config.allow_unknown;
    has_unknown = std::find(cost.data.begin(), cost.data.end(), cost::kUnknown) != cost.data.end();
    cost_geometry = cost.geometry;
    cost_cells = cost.data.size();
    build_graph();
    build_buckets();
  }

  const TopoGraph& graph() const { return map->graph; }

  bool blocked_cell(int c, int r) const {
    const CostMap& cost = map->cost;
    if (!cost.geometry.in_bounds(c, r)) return true;
    const std::uint8_t v = cost.at(c, r);
    if (v == cost::kUnknown) return !config.allow_unknown;
    return v >= config.lethal_from;
  }
  bool blocked_point(const Eigen::Vector2d& p) const {
    const auto c = map->cost.geometry.world_to_cell(p.x(), p.y());
    return !c || blocked_cell(c->x(), c->y());
  }

  void build_graph() {
    const TopoGraph& g = graph();
    const int n = static_cast<int>(g.nodes.size());
    for (int v = 0; v < n; ++v) {
      if (!g.nodes[v].allFinite()) {
        throw std::invalid_argument("Planner: graph node " + std::to_string(v) + " is not finite");
      }
    }
    edge_ok.assign(g.edges.size(), 0);
    // Adjacency as a list of (a, b, weight, edge id); ids ≥ edges.size() are bridges.
    struct Arc {
      int a, b;
      double w;
      int id;
    };
    std::vector<Arc> arcs;
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      const auto& ed = g.edges[e];
      if (ed.a < 0 || ed.b < 0 || ed.a >= n || ed.b >= n) {
        throw std::invalid_argument("Planner: graph edge " + std::to_string(e) +
                                    " names a node that does not exist");
      }
      if (ed.a == ed.b) {
        throw std::invalid_argument("Planner: graph edge " + std::to_string(e) + " joins node " +
                                    std::to_string(ed.a) + " to itself");
      }
      const bool free = segment_is_free(map->cost, g.nodes[ed.a], g.nodes[ed.b], config.lethal_from,
                                        config.allow_unknown);
      if (!free) continue;
      edge_ok[e] = 1;
      ++n_usable;
      // weight = Euclidean length
      arcs.push_back({ed.a, ed.b, (g.nodes[ed.a] - g.nodes[ed.b]).norm(), static_cast<int>(e)});
    }
    build_bridges(&arcs);
    std::vector<int> degree(n, 0);
    for (const Arc& a : arcs) {
      ++degree[a.a];
      ++degree[a.b];
    }
    offsets.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + degree[i];
    nbr.resize(offsets[n]);
    nbr_edge.resize(offsets[n]);
    weight.resize(offsets[n]);
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (const Arc& a : arcs) {
      nbr[fill[a.a]] = a.b;
      nbr_edge[fill[a.a]] = a.id;
      weight[fill[a.a]++] = a.w;
      nbr[fill[a.b]] = a.a;
      nbr_edge[fill[a.b]] = a.id;
      weight[fill[a.b]++] = a.w;
    }
    component.assign(n, -1);
    int next = 0;
    std::vector<int> stack;
    for (int s = 0; s < n; ++s) {
      if (component[s] >= 0) continue;
      component[s] = next;
      stack.assign(1, s);
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        for (int k = offsets[u]; k < offsets[u + 1]; ++k) {
          if (component[nbr[k]] < 0) {
            component[nbr[k]] = next;
            stack.push_back(nbr[k]);
          }
        }
      }
      ++next;
    }
    build_chains();
  }

  /// Contracts every run of degree-2 nodes into one chain between junction nodes (the graph is
  /// bisected to L_max, so most nodes have degree 2), then replaces the CSR by the chain graph:
  /// Dijkstra then settles junctions only, and a snap point is a position along its chain.
  void build_chains() {
    const TopoGraph& g = graph();
    const int n = static_cast<int>(g.nodes.size());
    const int n_edges = static_cast<int>(g.edges.size());
    std::vector<char> junction(n, 0);
    for (int v = 0; v < n; ++v) junction[v] = (offsets[v + 1] - offsets[v]) != 2;
    std::vector<char> used(nbr.size(), 0);
    edge_chain.assign(g.edges.size(), -1);
    edge_sa.assign(g.edges.size(), 0.0);
    edge_dir.assign(g.edges.size(), 1);
    auto reverse_arc = [&](int k, int from) {
      const int v = nbr[k];
      for (int q = offsets[v]; q < offsets[v + 1]; ++q) {
        if (nbr_edge[q] == nbr_edge[k] && nbr[q] == from && !used[q]) return q;
      }
      return -1;
    };
    auto walk = [&](int u, int k) {
      Chain c;
      c.u = u;
      c.pts.push_back(g.nodes[u]);
      c.s.push_back(0.0);
      const int id = static_cast<int>(chains.size());
      int x = u;
      while (true) {
        used[k] = 1;
        const int back = reverse_arc(k, x);
        if (back >= 0) used[back] = 1;
        const int y = nbr[k], e = nbr_edge[k];
        const double s0 = c.s.back();
        if (e >= n_edges) {
          const Bridge& br = bridges[e - n_edges];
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
          const double len = (g.nodes[y] - g.nodes[x]).norm();
          edge_chain[e] = id;
          const bool fwd = g.edges[e].a == x;
          edge_sa[e] = fwd ? s0 : s0 + len;
          edge_dir[e] = fwd ? 1 : -1;
          c.s.push_back(s0 + len);
          c.pts.push_back(g.nodes[y]);
        }
        if (junction[y] || y == u) {
          c.v = y;
          break;
        }
        int next = -1;
        for (int q = offsets[y]; q < offsets[y + 1]; ++q) {
          if (!used[q]) next = q;
        }
        if (next < 0) {
          c.v = y;
          break;
        }
        x = y;
        k = next;
      }
      c.length = c.s.back();
      chains.push_back(std::move(c));
    };
    for (int u = 0; u < n; ++u) {
      if (!junction[u]) continue;
      for (int k = offsets[u]; k < offsets[u + 1]; ++k) {
        if (!used[k]) walk(u, k);
      }
    }
    for (int u = 0; u < n; ++u) {  // loops without a junction
      for (int k = offsets[u]; k < offsets[u + 1]; ++k) {
        if (!used[k]) {
          junction[u] = 1;
          walk(u, k);
        }
      }
    }
    // The chain graph as CSR over the node ids (only junctions have arcs).
    std::vector<int> degree(n, 0);
    for (const Chain& c : chains) {
      ++degree[c.u];
      ++degree[c.v];
    }
    offsets.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + degree[i];
    nbr.assign(offsets[n], 0);
    nbr_edge.assign(offsets[n], 0);
    weight.assign(offsets[n], 0.0);
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t ci = 0; ci < chains.size(); ++ci) {
      const Chain& c = chains[ci];
      nbr[fill[c.u]] = c.v;
      nbr_edge[fill[c.u]] = static_cast<int>(ci);
      weight[fill[c.u]++] = c.length;
      nbr[fill[c.v]] = c.u;
      nbr_edge[fill[c.v]] = static_cast<int>(ci);
      weight[fill[c.v]++] = c.length;
    }
  }

  /// Position of a snap point along its chain [m].
  double chain_pos(const Snap& sn) const {
    const double len =
        (graph().nodes[graph().edges[sn.edge].b] - graph().nodes[graph().edges[sn.edge].a]).norm();
    return edge_sa[sn.edge] + edge_dir[sn.edge] * sn.t * len;
  }

  /// Appends the points of chain c strictly between positions s0 and s1 (either order), then the
  /// point at s1.
  void append_chain(int ci, double s0, double s1, Polyline2D* out) const {
    const Chain& c = chains[ci];
    auto at = [&](double sv) {
      const auto it = std::upper_bound(c.s.begin(), c.s.end(), sv);
      std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - c.s.begin()));
      i = std::min(i, c.s.size() - 1);
      const double len = c.s[i] - c.s[i - 1];
      const double t = len > 0.0 ? std::clamp((sv - c.s[i - 1]) / len, 0.0, 1.0) : 0.0;
      return Eigen::Vector2d(c.pts[i - 1] + t * (c.pts[i] - c.pts[i - 1]));
    };
    if (s1 >= s0) {
      for (std::size_t i = 0; i < c.s.size(); ++i) {
        if (c.s[i] > s0 && c.s[i] < s1) out->push_back(c.pts[i]);
      }
    } else {
      for (std::size_t i = c.s.size(); i-- > 0;) {
        if (c.s[i] < s0 && c.s[i] > s1) out->push_back(c.pts[i]);
      }
    }
    out->push_back(at(s1));
  }

  /// Where graph edges touch obstacle cells (a connector through a canopy, say), the blocked
  /// stretch is bridged by a Theta* path on the cost map between the free nodes at its ends,
  /// computed once here; a bridge much longer than the stretch it replaces is dropped.
  template <typename Arcs>
  void build_bridges(Arcs* arcs) {
    const TopoGraph& g = graph();
    const int n = static_cast<int>(g.nodes.size());
    std::vector<int> parent(n);
    for (int i = 0; i < n; ++i) parent[i] = i;
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    std::vector<char> touches_blocked(n, 0), has_usable(n, 0);
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      const auto& ed = g.edges[e];
      if (edge_ok[e]) {
        has_usable[ed.a] = has_usable[ed.b] = 1;
      } else {
        touches_blocked[ed.a] = touches_blocked[ed.b] = 1;
        parent[find(ed.a)] = find(ed.b);
      }
    }
    std::vector<std::vector<int>> groups(n);
    for (int v = 0; v < n; ++v) {
      if (touches_blocked[v] && has_usable[v] && !blocked_point(g.nodes[v])) {
        groups[find(v)].push_back(v);
      }
    }
    const GridGeometry& geo = map->cost.geometry;
    const int margin = static_cast<int>(std::ceil(2.0 / geo.resolution_m));
    for (const auto& ends : groups) {
      if (ends.size() < 2 || ends.size() > 6) continue;
      for (std::size_t i = 0; i < ends.size(); ++i) {
        for (std::size_t j = i + 1; j < ends.size(); ++j) {
          const Eigen::Vector2d a = g.nodes[ends[i]], b = g.nodes[ends[j]];
          const auto ca = geo.world_to_cell(a.x(), a.y()), cb = geo.world_to_cell(b.x(), b.y());
          if (!ca || !cb) continue;
          const auto cells =
              theta_star(map->cost, *ca, *cb, theta, window_around(geo, *ca, *cb, margin));
          if (!cells) continue;
          Polyline2D line = cells_to_polyline(a, b, *cells, config.allow_unknown);
          double len = 0.0;
          for (std::size_t k = 1; k < line.size(); ++k) len += (line[k] - line[k - 1]).norm();
          if (len > 1.5 * (b - a).norm() + 2.0) continue;
          const int id = static_cast<int>(g.edges.size() + bridges.size());
          bridges.push_back({ends[i], std::move(line)});
          arcs->push_back({ends[i], ends[j], len, id});
        }
      }
    }
  }

  void build_buckets() {
    const TopoGraph& g = graph();
    if (n_usable == 0) return;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      if (!edge_ok[e]) continue;
      for (const int v : {g.edges[e].a, g.edges[e].b}) {
        lo = lo.cwiseMin(g.nodes[v]);
        hi = hi.cwiseMax(g.nodes[v]);
      }
    }
    // About 2 usable edges per bucket on average, at least 0.5 m.
    const Eigen::Vector2d ext = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-3));
    bucket_m = std::max(0.5, std::sqrt(ext.x() * ext.y() * 2.0 / static_cast<double>(n_usable)));
    bucket_origin = lo;
    bx = static_cast<int>(ext.x() / bucket_m) + 1;
    by = static_cast<int>(ext.y() / bucket_m) + 1;
    std::vector<int> count(static_cast<std::size_t>(bx) * by + 1, 0);
    auto for_buckets = [&](std::size_t e, auto&& f) {
      const Eigen::Vector2d a = g.nodes[g.edges[e].a], b = g.nodes[g.edges[e].b];
      const int x0 = bucket_x(std::min(a.x(), b.x())), x1 = bucket_x(std::max(a.x(), b.x()));
      const int y0 = bucket_y(std::min(a.y(), b.y())), y1 = bucket_y(std::max(a.y(), b.y()));
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) f(static_cast<std::size_t>(y) * bx + x);
      }
    };
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      if (edge_ok[e]) for_buckets(e, [&](std::size_t b) { ++count[b + 1]; });
    }
    for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
    bucket_offsets = count;
    bucket_edges.resize(count.back());
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      if (edge_ok[e]) {
        for_buckets(e, [&](std::size_t b) { bucket_edges[count[b]++] = static_cast<int>(e); });
      }
    }
  }
  int bucket_x(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - bucket_origin.x()) / bucket_m)), 0, bx - 1);
  }
  int bucket_y(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - bucket_origin.y()) / bucket_m)), 0, by - 1);
  }

  /// The nearest point on the nearest usable edge within max_snap_distance_m, and every other
  /// edge point within kSnapTie_m of that distance (overlapping or parallel edges), best first.
  static constexpr double kSnapTie_m = 0.05;
  std::vector<Snap> snap(const Eigen::Vector2d& p) const {
    std::vector<Snap> found;
    Snap best;
    if (n_usable == 0) return found;
    const TopoGraph& g = graph();
    const double max_d = config.max_snap_distance_m;
    // Distance from p to the bucket grid's box (0 inside).
    const Eigen::Vector2d box_hi = bucket_origin + Eigen::Vector2d(bx, by) * bucket_m;
    const double outside = (p - p.cwiseMax(bucket_origin).cwiseMin(box_hi)).norm();
    if (outside > max_d) return found;
    const double fx = (p.x() - bucket_origin.x()) / bucket_m;
    const double fy = (p.y() - bucket_origin.y()) / bucket_m;
    const int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
    const int max_ring = std::max(bx, by) + std::abs(cx) + std::abs(cy) + 1;
    for (int ring = 0; ring <= max_ring; ++ring) {
      // Every bucket not yet visited is at least (ring − 1)·bucket_m + in-bucket offset away.
      const double ring_min = std::max(0.0, (ring - 1) * bucket_m);
      if (ring_min > std::min(best.distance + kSnapTie_m, max_d)) break;
      for (int y = cy - ring; y <= cy + ring; ++y) {
        if (y < 0 || y >= by) continue;
        const bool edge_row = (y == cy - ring || y == cy + ring);
        for (int x = cx - ring; x <= cx + ring; x += (edge_row ? 1 : 2 * ring)) {
          if (x >= 0 && x < bx) {
            const std::size_t b = static_cast<std::size_t>(y) * bx + x;
            for (int k = bucket_offsets[b]; k < bucket_offsets[b + 1]; ++k) {
              const int e = bucket_edges[k];
              const Eigen::Vector2d a = g.nodes[g.edges[e].a], d = g.nodes[g.edges[e].b] - a;
              const double l2 = d.squaredNorm();
              const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
              const Eigen::Vector2d q = a + t * d;
              const double dist = (p - q).norm();
              if (dist <= std::min(best.distance, max_d) + kSnapTie_m) {
                found.push_back({e, t, q, dist});
                if (dist < best.distance) best = found.back();
              }
            }
          }
          if (ring == 0) break;
        }
      }
    }
    std::vector<Snap> out;
    for (const Snap& c : found) {
      if (c.distance > max_d || c.distance > best.distance + kSnapTie_m) continue;
      bool dup = false;  // an edge can sit in several buckets
      for (const Snap& o : out) dup = dup || o.edge == c.edge;
      if (!dup) out.push_back(c);
    }
    std::sort(out.begin(), out.end(),
              [](const Snap& x, const Snap& y) { return x.distance < y.distance; });
    if (out.size() > 8) out.resize(8);
    return out;
  }

  int snap_component(const Snap& s) const { return component[graph().edges[s.edge].a]; }

  /// Shortest route along the graph from any of the `from` snap points to any of the `to` ones
  /// (virtual nodes on their chains), Dijkstra with early exit. *to_index is the target reached.
  bool graph_route(const std::vector<Snap>& from, const std::vector<Snap>& to, Polyline2D* out,
                   std::size_t* to_index) const {
    std::vector<std::pair<int, double>> src(from.size()), dst(to.size());  // (chain, position)
    for (std::size_t i = 0; i < from.size(); ++i)
      src[i] = {edge_chain[from[i].edge], chain_pos(from[i])};
    for (std::size_t j = 0; j < to.size(); ++j) dst[j] = {edge_chain[to[j].edge], chain_pos(to[j])};
    double best = std::numeric_limits<double>::infinity();
    int best_end = -2;  // the junction the target chain is entered from, or −1: along one chain
    std::size_t best_from = 0, best_to = 0;
    for (std::size_t i = 0; i < src.size(); ++i) {
      for (std::size_t j = 0; j < dst.size(); ++j) {
        if (src[i].first != dst[j].first) continue;
        const double d = std::abs(src[i].second - dst[j].second);
        if (d < best) {
          best = d;
          best_end = -1;
          best_from = i;
          best_to = j;
        }
      }
    }
    GraphScratch& s = graph_scratch();
    s.ensure(graph().nodes.size());
    // prev ≥ 0: the CSR arc (chain) we came by; prev = −1 − i: straight from source snap i.
    auto relax = [&](int v, double d, int p) {
      if (d < s.dist[v]) {
        if (!std::isfinite(s.dist[v])) s.touched.push_back(v);
        s.dist[v] = d;
        s.prev[v] = p;
        s.heap.push_back({d, v});
        std::push_heap(s.heap.begin(), s.heap.end(), std::greater<HeapItem>());
      }
    };
    for (std::size_t i = 0; i < src.size(); ++i) {
      const Chain& c = chains[src[i].first];
      relax(c.u, src[i].second, -1 - static_cast<int>(i));
      relax(c.v, c.length - src[i].second, -1 - static_cast<int>(i));
    }
    while (!s.heap.empty()) {
      std::pop_heap(s.heap.begin(), s.heap.end(), std::greater<HeapItem>());
      const HeapItem top = s.heap.back();
      s.heap.pop_back();
      if (top.d > s.dist[top.node]) continue;
      if (top.d >= best) break;  // early exit: nothing left can improve the target
      const int u = top.node;
      for (std::size_t j = 0; j < dst.size(); ++j) {
        const Chain& c = chains[dst[j].first];
        if (u == c.u && top.d + dst[j].second < best) {
          best = top.d + dst[j].second;
          best_end = u;
          best_to = j;
        }
        if (u == c.v && top.d + (c.length - dst[j].second) < best) {
          best = top.d + (c.length - dst[j].second);
          best_end = u;
          best_to = j;
        }
      }
      for (int k = offsets[u]; k < offsets[u + 1]; ++k) relax(nbr[k], top.d + weight[k], k);
    }
    const bool found = best_end != -2;
    if (found) {
      out->clear();
      if (best_end == -1) {
        out->push_back(from[best_from].point);
        append_chain(src[best_from].first, src[best_from].second, dst[best_to].second, out);
      } else {
        std::vector<int> arcs;  // chains walked, from the source side
        int v = best_end;
        while (s.prev[v] >= 0) {
          arcs.push_back(s.prev[v]);
          v = arc_tail(s.prev[v]);
        }
        best_from = static_cast<std::size_t>(-1 - s.prev[v]);
        std::reverse(arcs.begin(), arcs.end());
        // Source chain: from the snap point to the junction v the route leaves it by.
        const Chain& cf = chains[src[best_from].first];
        out->push_back(from[best_from].point);
        append_chain(src[best_from].first, src[best_from].second, v == cf.u ? 0.0 : cf.length, out);
        for (const int k : arcs) {
          const int ci = nbr_edge[k];
          const Chain& c = chains[ci];
          const bool fwd = arc_tail(k) == c.u && nbr[k] == c.v;
          append_chain(ci, fwd ? 0.0 : c.length, fwd ? c.length : 0.0, out);
        }
        // Target chain: from the junction it is entered by to the snap point.
        const Chain& ct = chains[dst[best_to].first];
        append_chain(dst[best_to].first, best_end == ct.u ? 0.0 : ct.length, dst[best_to].second,
                     out);
      }
      out->back() = to[best_to].point;
      *to_index = best_to;
    }
    s.reset();
    return found;
  }

  /// The node whose CSR row holds arc k.
  int arc_tail(int k) const {
    const auto it = std::upper_bound(offsets.begin(), offsets.end(), k);
    return static_cast<int>(it - offsets.begin()) - 1;
  }

  /// A grid leg between two map points: Theta* (or A*) in a window around them that grows on
  /// failure, then the whole grid. With may_use_unknown (legs the graph cannot serve, and the
  /// baselines) and config.fallback_allow_unknown, a leg that finds no path over known cells is
  /// searched again with unknown cells passable (Nav2's allow_unknown); *used_unknown says so.
  bool grid_leg(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin_m, bool use_astar,
                bool may_use_unknown, Polyline2D* out, bool* used_unknown = nullptr) const {
    const GridGeometry& geo = map->cost.geometry;
    const auto ca = geo.world_to_cell(a.x(), a.y());
    const auto cb = geo.world_to_cell(b.x(), b.y());
    if (!ca || !cb) return false;
    const int full = std::max(geo.width, geo.height);
    const int m1 = static_cast<int>(std::min<double>(full, std::ceil(margin_m / geo.resolution_m)));
    const int m2 = static_cast<int>(std::min<long long>(full, 4LL * m1));
    struct Attempt {
      bool unknown;
      int margin;  // >= full: the whole grid
    };
    std::vector<Attempt> attempts{{false, m1}};
    if (m2 > m1) attempts.push_back({false, m2});
    const bool retry_unknown =
        may_use_unknown && config.fallback_allow_unknown && !config.allow_unknown && has_unknown;
    if (!retry_unknown) {
      if (m2 < full) attempts.push_back({false, full});
    } else {
      attempts.push_back({true, m1});
      if (m2 > m1) attempts.push_back({true, m2});
      if (m2 < full) attempts.push_back({true, full});
    }
    std::optional<CellPath> cells;
    bool unknown = false;
    for (const Attempt& t : attempts) {
      const CellWindow w =
          t.margin >= full ? full_window(geo) : window_around(geo, *ca, *cb, t.margin);
      if (use_astar) {
        AStarConfig c = astar_cfg;
        c.allow_unknown = c.allow_unknown || t.unknown;
        cells = astar(map->cost, *ca, *cb, c, w);
      } else {
        ThetaStarConfig c = theta;
        c.allow_unknown = c.allow_unknown || t.unknown;
        cells = theta_star(map->cost, *ca, *cb, c, w);
      }
      if (cells) {
        unknown = t.unknown;
        break;
      }
    }
    if (!cells) return false;
    if (used_unknown) *used_unknown = unknown;
    *out = cells_to_polyline(a, b, *cells, config.allow_unknown || unknown);
    return true;
  }

  /// The grid path as a polyline from the exact point a to the exact point b. Theta* guarantees
  /// free sight between the cell centres of its vertices; the pieces from a and to b start inside
  /// the end cells, so where such a piece is not free the end cell's centre is kept in between.
  Polyline2D cells_to_polyline(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               const CellPath& cells, bool allow_unknown) const {
    const GridGeometry& geo = map->cost.geometry;
    Polyline2D mid;
    for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
      mid.push_back(geo.cell_center(cells[i].x(), cells[i].y()));
    }
    const Eigen::Vector2d ca = geo.cell_center(cells.front().x(), cells.front().y());
    const Eigen::Vector2d cb = geo.cell_center(cells.back().x(), cells.back().y());
    Polyline2D raw{a};
    const Eigen::Vector2d first = mid.empty() ? b : mid.front();
    if (cells.size() > 1 &&
        !segment_is_free(map->cost, a, first, config.lethal_from, allow_unknown)) {
      raw.push_back(ca);
    }
    raw.insert(raw.end(), mid.begin(), mid.end());
    if (cells.size() > 1 &&
        !segment_is_free(map->cost, raw.back(), b, config.lethal_from, allow_unknown)) {
      raw.push_back(cb);
    }
    raw.push_back(b);
    // Removes the cell-centre staircase and the sub-cell jogs at the exact end points without
    // ever shortcutting over an obstacle cell.
    return simplify_polyline_free(raw, 0.75 * geo.resolution_m, map->cost, config.lethal_from,
                                  allow_unknown);
  }

  static void append(Polyline2D* route, const Polyline2D& piece) {
    for (const auto& p : piece) {
      if (route->empty() || (p - route->back()).norm() > 1e-9) route->push_back(p);
    }
  }

  PlanResult plan(const Pose2D& start, const Pose2D& goal, const std::vector<Eigen::Vector2d>& via,
                  PlanMethod method) const;
};

PlanResult Planner::Impl::plan(const Pose2D& start, const Pose2D& goal,
                               const std::vector<Eigen::Vector2d>& via, PlanMethod method) const {
  const auto t_total = Clock::now();
  // The map is shared (Python can reach its members): a cost map resized or moved since
  // construction would be read out of bounds and no longer matches the precomputed graph.
  if (!(map->cost.geometry == cost_geometry) || map->cost.data.size() != cost_cells) {
    throw std::logic_error("Planner: the map's cost map changed after the Planner was built");
  }
  PlanResult r;
  auto finite = [](const Pose2D& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw_rad);
  };
  if (!finite(start)) throw std::invalid_argument("start: pose is not finite");
  if (!finite(goal)) throw std::invalid_argument("goal: pose is not finite");
  for (std::size_t i = 0; i < via.size(); ++i) {
    if (!via[i].allFinite()) {
      throw std::invalid_argument("via[" + std::to_string(i) + "]: point is not finite");
    }
  }
  auto fail = [&](PlanStatus st, std::string msg) {
    r.status = st;
    r.message = std::move(msg);
    r.times.total_ms = ms_since(t_total);
    return r;
  };
  const GridGeometry& geo = map->cost.geometry;
  const Eigen::Vector2d ps(start.x, start.y), pg(goal.x, goal.y);
  auto fmt = [](const Eigen::Vector2d& p) {
    std::ostringstream os;
    os << "(" << p.x() << ", " << p.y() << ")";
    return os.str();
  };
  if (!geo.world_to_cell(ps.x(), ps.y())) {
    return fail(PlanStatus::kStartOutsideMap, "start " + fmt(ps) + " lies outside the map");
  }
  if (!geo.world_to_cell(pg.x(), pg.y())) {
    return fail(PlanStatus::kGoalOutsideMap, "goal " + fmt(pg) + " lies outside the map");
  }
  if (blocked_point(ps)) {
    return fail(PlanStatus::kStartOccupied,
                "start " + fmt(ps) + " is in an obstacle or unknown cell");
  }
  if (blocked_point(pg)) {
    return fail(PlanStatus::kGoalOccupied,
                "goal " + fmt(pg) + " is in an obstacle or unknown cell");
  }
  for (std::size_t i = 0; i < via.size(); ++i) {
    if (!geo.world_to_cell(via[i].x(), via[i].y())) {
      return fail(PlanStatus::kInvalidVia,
                  "via[" + std::to_string(i) + "] " + fmt(via[i]) + " lies outside the map");
    }
    if (blocked_point(via[i])) {
      return fail(PlanStatus::kInvalidVia, "via[" + std::to_string(i) + "] " + fmt(via[i]) +
                                               " is in an obstacle or unknown cell");
    }
  }

  std::vector<Eigen::Vector2d> points;
  points.push_back(ps);
  points.insert(points.end(), via.begin(), via.end());
  points.push_back(pg);
  const int n_legs = static_cast<int>(points.size()) - 1;
  Polyline2D route, piece;

  if (method == PlanMethod::kAStar || method == PlanMethod::kThetaStar) {
    const auto t0 = Clock::now();
    for (int leg = 0; leg < n_legs; ++leg) {
      // The baselines search the whole map for every leg.
      bool unknown = false;
      if (!grid_leg(points[leg], points[leg + 1], 1e9, method == PlanMethod::kAStar, true, &piece,
                    &unknown)) {
        r.times.grid_search_ms = ms_since(t0);
        return fail(PlanStatus::kNoValidPath,
                    std::string(to_string(method)) + ": no path for leg " + std::to_string(leg));
      }
      if (unknown) r.unknown_legs.push_back(leg);
      append(&route, piece);
    }
    r.times.grid_search_ms = ms_since(t0);
    const auto t1 = Clock::now();
    r.poses = resample_polyline(route, config.resample_step_m);  // no smoothing: the baseline
    r.times.smoothing_ms = ms_since(t1);
  } else if (method == PlanMethod::kRansac) {
    // The baseline sees the same obstacles as the grid baselines of this planner.
    RansacConfig rc;
    rc.resample_step_m = config.resample_step_m;
    rc.lethal_from = config.lethal_from;
    rc.allow_unknown = config.allow_unknown;
    PlanResult rr = ransac_midline_plan(*map, start, goal, via, rc);
    rr.times.total_ms = ms_since(t_total);
    return rr;
  } else {
    // 1. Snap every point to the graph (candidates: the nearest edge point and near-ties).
    auto t0 = Clock::now();
    std::vector<std::vector<Snap>> cands(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) cands[i] = snap(points[i]);
    r.times.snap_ms = ms_since(t0);
    const std::size_t last = points.size() - 1;
    auto on_graph = [&](std::size_t i) { return !cands[i].empty(); };

    // 2. Legs: Dijkstra on the graph where both ends are on one component, else the grid.
    std::vector<Snap> chosen(points.size());  // the snap each point was routed through
    std::vector<char> has_chosen(points.size(), 0);
    std::vector<Polyline2D> pieces(n_legs);
    bool need_entry = on_graph(0), need_exit = on_graph(last);
    for (int leg = 0; leg < n_legs; ++leg) {
      const std::size_t a = leg, b = leg + 1;
      bool served = false;
      if (on_graph(a) && on_graph(b)) {
        const std::vector<Snap> from = has_chosen[a] ? std::vector<Snap>{chosen[a]} : cands[a];
        std::vector<Snap> to;
        for (const Snap& c : cands[b]) {
          for (const Snap& f : from) {
            if (snap_component(f) == snap_component(c)) {
              to.push_back(c);
              break;
            }
          }
        }
        if (!to.empty()) {
          t0 = Clock::now();
          std::size_t ti = 0;
          served = graph_route(from, to, &pieces[leg], &ti);
          r.times.graph_search_ms += ms_since(t0);
          if (served) {
            if (!has_chosen[a]) {  // the source the route left from
              for (const Snap& f : from) {
                if ((f.point - pieces[leg].front()).norm() < 1e-12) chosen[a] = f;
              }
              has_chosen[a] = 1;
            }
            chosen[b] = to[ti];
            has_chosen[b] = 1;
          }
        }
      }
      if (!served) {
        // A grid leg from the point the previous leg reached (or the start itself) to b's snap
        // point (or b itself when it is off the graph, or the goal).
        if (a == 0) need_entry = false;
        if (b == last) need_exit = false;
        const Eigen::Vector2d pa = a == 0 ? ps : (has_chosen[a] ? chosen[a].point : points[a]);
        Eigen::Vector2d pb = points[b];
        if (b != last && on_graph(b)) {
          chosen[b] = cands[b].front();
          has_chosen[b] = 1;
          pb = chosen[b].point;
        }
        t0 = Clock::now();
        bool unknown = false;
        const bool ok =
            grid_leg(pa, pb, config.fallback_window_margin_m, false, true, &pieces[leg], &unknown);
        r.times.grid_search_ms += ms_since(t0);
        if (!ok) {
          return fail(PlanStatus::kNoValidPath,
                      "no path for leg " + std::to_string(leg) + " on the graph or the cost map");
        }
        r.fallback_legs.push_back(leg);
        if (unknown) r.unknown_legs.push_back(leg);
      }
    }

    // 3. Entry (start → its snap point) and exit (the goal's snap point → goal) by Theta*.
    t0 = Clock::now();
    Polyline2D entry{ps}, exit_piece{pg};
    if (need_entry &&
        !grid_leg(ps, chosen[0].point, config.entry_window_margin_m, false, false, &entry)) {
      r.times.entry_exit_ms = ms_since(t0);
      return fail(PlanStatus::kNoValidPath, "no path from the start to the graph");
    }
    if (need_exit && !grid_leg(chosen[last].point, pg, config.entry_window_margin_m, false, false,
                               &exit_piece)) {
      r.times.entry_exit_ms = ms_since(t0);
      return fail(PlanStatus::kNoValidPath, "no path from the graph to the goal");
    }
    r.times.entry_exit_ms = ms_since(t0);
    append(&route, entry);
    for (const Polyline2D& p : pieces) append(&route, p);
    append(&route, exit_piece);

    // 4. Smoothing, resampling and the safety check.
    t0 = Clock::now();
    SmoothingReport rep;
    SmoothingConfig sc = smoothing;
    sc.allow_unknown = sc.allow_unknown || !r.unknown_legs.empty();
    r.poses = smooth_path(route, map->cost, sc, &rep);
    r.times.smoothing_ms = ms_since(t0);
    r.repair_iterations = rep.repair_iterations;
    r.local_fallbacks = rep.local_fallbacks;
    if (!rep.safe) {
      r.poses.clear();
      r.route = route;
      return fail(PlanStatus::kNoValidPath,
                  "the route touches an obstacle cell even unsmoothed (graph or cost map "
                  "inconsistent near it)");
    }
  }

  r.route = std::move(route);
  r.length_m = 0.0;
  for (std::size_t i = 1; i < r.poses.size(); ++i) {
    r.length_m +=
        std::sqrt(sq(r.poses[i].x - r.poses[i - 1].x) + sq(r.poses[i].y - r.poses[i - 1].y));
  }
  r.status = PlanStatus::kOk;
  std::ostringstream msg;
  msg << to_string(method) << ": " << r.poses.size() << " poses, " << r.length_m << " m";
  if (!r.fallback_legs.empty()) {
    msg << "; legs planned on the cost map (not served by the graph):";
    for (const int l : r.fallback_legs) msg << " " << l;
  }
  if (!r.unknown_legs.empty()) {
    msg << "; legs crossing unknown (unmapped) cells:";
    for (const int l : r.unknown_legs) msg << " " << l;
  }
  if (r.local_fallbacks > 0) {
    msg << "; smoothing kept the unsmoothed route on " << r.local_fallbacks
        << " stretch(es) near obstacles";
  } else if (r.repair_iterations > 0) {
    msg << "; smoothing refined " << r.repair_iterations << " time(s) near obstacles";
  }
  r.message = msg.str();
  r.times.total_ms = ms_since(t_total);
  return r;
}

Planner::Planner(std::shared_ptr<const OrchardMap> map, PlannerConfig config)
    : impl_(std::make_unique<Impl>(std::move(map), config)) {}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

PlanResult Planner::plan(const Pose2D& start, const Pose2D& goal,
                         const std::vector<Eigen::Vector2d>& via, PlanMethod method) const {
  return impl_->plan(start, goal, via, method);
}

const OrchardMap& Planner::map() const { return *impl_->map; }
const PlannerConfig& Planner::config() const { return impl_->config; }
std::size_t Planner::usable_edges() const { return impl_->n_usable; }
std::size_t Planner::blocked_edges() const { return impl_->graph().edges.size() - impl_->n_usable; }

}  // namespace agronav
