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
#include "agronav/smoothing.hpp"

// The RANSAC midline baseline belongs to the evaluation stage; without it, method kRansac says so.
#if __has_include("agronav/ransac.hpp")
#include "agronav/ransac.hpp"
#define AGRONAV_HAVE_RANSAC 1
#endif

namespace agronav {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk: return "OK";
    case PlanStatus::kStartOutsideMap: return "START_OUTSIDE_MAP";
    case PlanStatus::kGoalOutsideMap: return "GOAL_OUTSIDE_MAP";
    case PlanStatus::kStartOccupied: return "START_OCCUPIED";
    case PlanStatus::kGoalOccupied: return "GOAL_OCCUPIED";
    case PlanStatus::kInvalidVia: return "INVALID_VIA";
    case PlanStatus::kNoValidPath: return "NO_VALID_PATH";
  }
  return "UNKNOWN";
}

const char* to_string(PlanMethod method) {
  switch (method) {
    case PlanMethod::kAgronav: return "agronav";
    case PlanMethod::kAStar: return "astar";
    case PlanMethod::kThetaStar: return "thetastar";
    case PlanMethod::kRansac: return "ransac";
  }
  return "unknown";
}

PlanMethod plan_method_from_string(const std::string& s) {
  if (s == "agronav") return PlanMethod::kAgronav;
  if (s == "astar") return PlanMethod::kAStar;
  if (s == "thetastar" || s == "theta_star") return PlanMethod::kThetaStar;
  if (s == "ransac") return PlanMethod::kRansac;
  throw std::invalid_argument("method '" + s +
                              "' is not one of agronav, astar, thetastar, ransac");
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

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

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
    edge_ok.assign(g.edges.size(), 0);
    std::vector<int> degree(n, 0);
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      const auto& ed = g.edges[e];
      if (ed.a < 0 || ed.b < 0 || ed.a >= n || ed.b >= n || ed.a == ed.b) {
        throw std::invalid_argument("Planner: graph edge " + std::to_string(e) +
                                    " names a node that does not exist");
      }
      const bool free = segment_is_free(map->cost, g.nodes[ed.a], g.nodes[ed.b],
                                        config.lethal_from, config.allow_unknown);
      if (!free) continue;
      edge_ok[e] = 1;
      ++n_usable;
      ++degree[ed.a];
      ++degree[ed.b];
    }
    offsets.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + degree[i];
    nbr.resize(offsets[n]);
    nbr_edge.resize(offsets[n]);
    weight.resize(offsets[n]);
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      if (!edge_ok[e]) continue;
      const auto& ed = g.edges[e];
      const double len = (g.nodes[ed.a] - g.nodes[ed.b]).norm();  // weight = Euclidean length
      nbr[fill[ed.a]] = ed.b;
      nbr_edge[fill[ed.a]] = static_cast<int>(e);
      weight[fill[ed.a]++] = len;
      nbr[fill[ed.b]] = ed.a;
      nbr_edge[fill[ed.b]] = static_cast<int>(e);
      weight[fill[ed.b]++] = len;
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

  /// Nearest point on the nearest usable edge within max_snap_distance_m.
  Snap snap(const Eigen::Vector2d& p) const {
    Snap best;
    if (n_usable == 0) return best;
    const TopoGraph& g = graph();
    const double max_d = config.max_snap_distance_m;
    // Distance from p to the bucket grid's box (0 inside).
    const Eigen::Vector2d box_hi = bucket_origin + Eigen::Vector2d(bx, by) * bucket_m;
    const double outside = (p - p.cwiseMax(bucket_origin).cwiseMin(box_hi)).norm();
    if (outside > max_d) return best;
    const double fx = (p.x() - bucket_origin.x()) / bucket_m;
    const double fy = (p.y() - bucket_origin.y()) / bucket_m;
    const int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
    const int max_ring = std::max(bx, by) + std::abs(cx) + std::abs(cy) + 1;
    for (int ring = 0; ring <= max_ring; ++ring) {
      // Every bucket not yet visited is at least (ring − 1)·bucket_m + in-bucket offset away.
      const double ring_min = std::max(0.0, (ring - 1) * bucket_m);
      if (ring_min > std::min(best.distance, max_d)) break;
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
              if (dist < best.distance) best = {e, t, q, dist};
            }
          }
          if (ring == 0) break;
        }
      }
    }
    if (best.distance > max_d) return Snap{};
    return best;
  }

  int snap_component(const Snap& s) const { return component[graph().edges[s.edge].a]; }

  /// Shortest route along the graph between two snap points (virtual nodes on their edges).
  bool graph_route(const Snap& from, const Snap& to, Polyline2D* out) const {
    const TopoGraph& g = graph();
    const auto& ef = g.edges[from.edge];
    const auto& et = g.edges[to.edge];
    const double lf = (g.nodes[ef.b] - g.nodes[ef.a]).norm();
    const double lt = (g.nodes[et.b] - g.nodes[et.a]).norm();
    double best = std::numeric_limits<double>::infinity();
    int best_end = -2;  // −1: along the shared edge directly
    if (from.edge == to.edge) {
      best = std::abs(from.t - to.t) * lf;
      best_end = -1;
    }
    GraphScratch& s = graph_scratch();
    s.ensure(g.nodes.size());
    auto relax = [&](int v, double d, int p) {
      if (d < s.dist[v]) {
        if (!std::isfinite(s.dist[v])) s.touched.push_back(v);
        s.dist[v] = d;
        s.prev[v] = p;
        s.heap.push_back({d, v});
        std::push_heap(s.heap.begin(), s.heap.end(), std::greater<HeapItem>());
      }
    };
    relax(ef.a, from.t * lf, -1);
    relax(ef.b, (1.0 - from.t) * lf, -1);
    while (!s.heap.empty()) {
      std::pop_heap(s.heap.begin(), s.heap.end(), std::greater<HeapItem>());
      const HeapItem top = s.heap.back();
      s.heap.pop_back();
      if (top.d > s.dist[top.node]) continue;
      if (top.d >= best) break;  // early exit: nothing left can improve the target
      const int u = top.node;
      if (u == et.a && top.d + to.t * lt < best) {
        best = top.d + to.t * lt;
        best_end = u;
      }
      if (u == et.b && top.d + (1.0 - to.t) * lt < best) {
        best = top.d + (1.0 - to.t) * lt;
        best_end = u;
      }
      for (int k = offsets[u]; k < offsets[u + 1]; ++k) relax(nbr[k], top.d + weight[k], u);
    }
    const bool found = best_end != -2;
    if (found) {
      out->clear();
      out->push_back(from.point);
      if (best_end >= 0) {
        const std::size_t first = out->size();
        for (int v = best_end; v >= 0; v = s.prev[v]) out->push_back(g.nodes[v]);
        std::reverse(out->begin() + static_cast<std::ptrdiff_t>(first), out->end());
      }
      out->push_back(to.point);
    }
    s.reset();
    return found;
  }

  /// Theta* between two map points, in a window around them that grows on failure.
  bool grid_leg(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin_m, bool use_astar,
                Polyline2D* out) const {
    const GridGeometry& geo = map->cost.geometry;
    const auto ca = geo.world_to_cell(a.x(), a.y());
    const auto cb = geo.world_to_cell(b.x(), b.y());
    if (!ca || !cb) return false;
    std::optional<CellPath> cells;
    const int full = std::max(geo.width, geo.height);
    int margin = static_cast<int>(std::min<double>(full, std::ceil(margin_m / geo.resolution_m)));
    for (int attempt = 0; attempt < 3 && !cells; ++attempt) {
      const CellWindow w = attempt == 2 ? full_window(geo) : window_around(geo, *ca, *cb, margin);
      cells = use_astar ? astar(map->cost, *ca, *cb, astar_cfg, w)
                        : theta_star(map->cost, *ca, *cb, theta, w);
      if (margin >= full) break;
      margin *= 4;
    }
    if (!cells) return false;
    Polyline2D raw{a};
    for (std::size_t i = 1; i + 1 < cells->size(); ++i) {
      raw.push_back(geo.cell_center((*cells)[i].x(), (*cells)[i].y()));
    }
    raw.push_back(b);
    *out = safe_simplify(raw, 0.75 * geo.resolution_m);
    return true;
  }

  /// Douglas–Peucker that also splits wherever the shortcut would touch an obstacle cell: it
  /// removes the cell-centre staircase and the sub-cell jogs at the exact end points of a grid
  /// path without ever making it less safe.
  Polyline2D safe_simplify(const Polyline2D& line, double tol) const {
    if (line.size() <= 2) return line;
    std::vector<char> keep(line.size(), 0);
    keep.front() = keep.back() = 1;
    std::vector<std::pair<std::size_t, std::size_t>> stack{{0, line.size() - 1}};
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      if (j <= i + 1) continue;
      const Eigen::Vector2d pa = line[i], ab = line[j] - line[i];
      const double l2 = ab.squaredNorm();
      double worst = -1.0;
      std::size_t wi = i + 1;
      for (std::size_t k = i + 1; k < j; ++k) {
        const Eigen::Vector2d ap = line[k] - pa;
        const double t = l2 > 0.0 ? std::clamp(ap.dot(ab) / l2, 0.0, 1.0) : 0.0;
        const double d = (ap - t * ab).norm();
        if (d > worst) {
          worst = d;
          wi = k;
        }
      }
      if (worst > tol ||
          !segment_is_free(map->cost, line[i], line[j], config.lethal_from, config.allow_unknown)) {
        keep[wi] = 1;
        stack.push_back({i, wi});
        stack.push_back({wi, j});
      }
    }
    Polyline2D out;
    for (std::size_t k = 0; k < line.size(); ++k) {
      if (keep[k]) out.push_back(line[k]);
    }
    return out;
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
    return fail(PlanStatus::kStartOccupied, "start " + fmt(ps) + " is in an obstacle or unknown cell");
  }
  if (blocked_point(pg)) {
    return fail(PlanStatus::kGoalOccupied, "goal " + fmt(pg) + " is in an obstacle or unknown cell");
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
      if (!grid_leg(points[leg], points[leg + 1], 1e9, method == PlanMethod::kAStar, &piece)) {
        r.times.grid_search_ms = ms_since(t0);
        return fail(PlanStatus::kNoValidPath,
                    std::string(to_string(method)) + ": no path for leg " + std::to_string(leg));
      }
      append(&route, piece);
    }
    r.times.grid_search_ms = ms_since(t0);
    const auto t1 = Clock::now();
    r.poses = resample_polyline(route, config.resample_step_m);  // no smoothing: the baseline
    r.times.smoothing_ms = ms_since(t1);
  } else if (method == PlanMethod::kRansac) {
#ifdef AGRONAV_HAVE_RANSAC
    RansacConfig rc;
    rc.resample_step_m = config.resample_step_m;
    PlanResult rr = ransac_midline_plan(*map, start, goal, via, rc);
    rr.times.total_ms = ms_since(t_total);
    return rr;
#else
    return fail(PlanStatus::kNoValidPath, "ransac baseline not available");
#endif
  } else {
    // 1. Snap every point to the graph.
    auto t0 = Clock::now();
    std::vector<Snap> snaps(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) snaps[i] = snap(points[i]);
    r.times.snap_ms = ms_since(t0);
    auto on_graph = [&](std::size_t i) { return snaps[i].edge >= 0; };

    // 2. Entry: start → its snap point.
    t0 = Clock::now();
    Polyline2D entry, exit_piece;
    if (on_graph(0) && !grid_leg(ps, snaps[0].point, config.entry_window_margin_m, false, &entry)) {
      r.times.entry_exit_ms = ms_since(t0);
      return fail(PlanStatus::kNoValidPath, "no path from the start to the graph");
    }
    if (on_graph(points.size() - 1) &&
        !grid_leg(snaps.back().point, pg, config.entry_window_margin_m, false, &exit_piece)) {
      r.times.entry_exit_ms = ms_since(t0);
      return fail(PlanStatus::kNoValidPath, "no path from the graph to the goal");
    }
    r.times.entry_exit_ms = ms_since(t0);
    append(&route, entry.empty() ? Polyline2D{ps} : entry);

    // 3. Legs: Dijkstra on the graph where both ends are on the same component, else grid.
    auto anchor = [&](std::size_t i) -> Eigen::Vector2d {
      return on_graph(i) ? snaps[i].point : points[i];
    };
    for (int leg = 0; leg < n_legs; ++leg) {
      const std::size_t a = leg, b = leg + 1;
      bool served = false;
      if (on_graph(a) && on_graph(b) && snap_component(snaps[a]) == snap_component(snaps[b])) {
        t0 = Clock::now();
        served = graph_route(snaps[a], snaps[b], &piece);
        r.times.graph_search_ms += ms_since(t0);
      }
      if (!served) {
        t0 = Clock::now();
        const bool ok = grid_leg(anchor(a), anchor(b), config.fallback_window_margin_m, false, &piece);
        r.times.grid_search_ms += ms_since(t0);
        if (!ok) {
          return fail(PlanStatus::kNoValidPath,
                      "no path for leg " + std::to_string(leg) + " on the graph or the cost map");
        }
        r.fallback_legs.push_back(leg);
      }
      append(&route, piece);
    }
    append(&route, exit_piece.empty() ? Polyline2D{pg} : exit_piece);

    // 4. Smoothing, resampling and the safety check.
    t0 = Clock::now();
    SmoothingReport rep;
    r.poses = smooth_path(route, map->cost, smoothing, &rep);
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
    r.length_m += std::hypot(r.poses[i].x - r.poses[i - 1].x, r.poses[i].y - r.poses[i - 1].y);
  }
  r.status = PlanStatus::kOk;
  std::ostringstream msg;
  msg << to_string(method) << ": " << r.poses.size() << " poses, " << r.length_m << " m";
  if (!r.fallback_legs.empty()) {
    msg << "; legs planned on the cost map (not served by the graph):";
    for (const int l : r.fallback_legs) msg << " " << l;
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
