// SPDX-License-Identifier: Apache-2.0
// The online stage: snap to the graph, Dijkstra leg by leg through the via points, Theta* on the
// cost map for the entry, the exit and the legs the graph cannot serve, then B-spline smoothing
// with a safety check and uniform resampling. The parts are the route graph, the edge index,
// the route search, the grid legs and the smoother; plan() strings them together.
#include "agronav/planning/planner.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "agronav/core/util.hpp"
#include "agronav/planning/clearance.hpp"
#include "agronav/planning/edge_index.hpp"
#include "agronav/planning/grid_leg.hpp"
#include "agronav/planning/route_graph.hpp"
#include "agronav/planning/route_search.hpp"

namespace agronav {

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
  non_negative(c.max_snap_distance_m, "max_snap_distance_m");
  non_negative(c.entry_window_margin_m, "entry_window_margin_m");
  non_negative(c.fallback_window_margin_m, "fallback_window_margin_m");
  positive(c.smoothing.resample_step_m, "smoothing.resample_step_m");
  positive(c.smoothing.control_spacing_m, "smoothing.control_spacing_m");
  non_negative(c.smoothing.simplify_tolerance_m, "smoothing.simplify_tolerance_m");
  if (c.smoothing.cost_margin < 0) {
    throw std::invalid_argument("PlannerConfig.smoothing.cost_margin must be >= 0");
  }
  if (c.smoothing.max_repair_iterations < 0 || c.smoothing.max_repair_iterations > 10) {
    throw std::invalid_argument("PlannerConfig.smoothing.max_repair_iterations must be in [0, 10]");
  }
  if (c.obstacles.lethal_from < 1) {
    throw std::invalid_argument("PlannerConfig.obstacles.lethal_from must be >= 1");
  }
  non_negative(c.theta_star.w_euc_cost, "theta_star.w_euc_cost");
  non_negative(c.theta_star.w_traversal_cost, "theta_star.w_traversal_cost");
}

namespace {

using detail::Clock;
using detail::ms_since;

const CostMap& checked_cost(const std::shared_ptr<const OrchardMap>& map,
                            const PlannerConfig& config) {
  if (!map) throw std::invalid_argument("Planner: map is null");
  validate(config);
  const CostMap& cost = map->cost;
  if (cost.geometry.width <= 0 || cost.geometry.height <= 0 ||
      cost.data.size() != cost.geometry.size()) {
    throw std::invalid_argument("Planner: the map's cost map is empty or inconsistent");
  }
  return cost;
}

void append(Polyline2D* route, const Polyline2D& piece) {
  for (const auto& p : piece) {
    if (route->empty() || (p - route->back()).norm() > 1e-9) route->push_back(p);
  }
}

/// One query's working state: the points in order (start, via…, goal), each one's snap
/// candidates, the snap each was routed through, and each leg's piece.
struct Query {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::vector<Snap>> cands;
  std::vector<Snap> chosen;
  std::vector<char> has_chosen;
  std::vector<Polyline2D> pieces;
  bool need_entry = false, need_exit = false;

  std::size_t last() const { return points.size() - 1; }
  bool on_graph(std::size_t i) const { return !cands[i].empty(); }
};

}  // namespace

struct Planner::Impl {
  std::shared_ptr<const OrchardMap> map;
  PlannerConfig config;
  GridLegPlanner grid;
  RouteGraph route_graph;
  EdgeIndex edges;
  /// The cost map's geometry and size at construction: everything above was derived from them.
  GridGeometry cost_geometry;
  std::size_t cost_cells = 0;
  /// The smoother's safety check looks up clearances here (see smooth()).
  SmootherFields smoother_fields;

  Impl(std::shared_ptr<const OrchardMap> m, const PlannerConfig& c)
      : map(std::move(m)),
        config(c),
        grid(checked_cost(map, config), config.obstacles, config.theta_star,
             config.fallback_allow_unknown),
        route_graph(map->graph, grid),
        edges(route_graph),
        cost_geometry(map->cost.geometry),
        cost_cells(map->cost.data.size()),
        smoother_fields(map->cost, config.obstacles) {}

  PlanResult plan(const Pose2D& start, const Pose2D& goal,
                  const std::vector<Eigen::Vector2d>& via) const;
  void snap_points(Query* q, PlanResult* r) const;
  bool graph_leg(Query* q, std::size_t a, PlanResult* r) const;
  bool fallback_leg(Query* q, std::size_t a, PlanResult* r) const;
  bool entry_and_exit(const Query& q, Polyline2D* route, PlanResult* r) const;
  bool smooth(const Polyline2D& route, PlanResult* r) const;
};

PlanResult Planner::Impl::plan(const Pose2D& start, const Pose2D& goal,
                               const std::vector<Eigen::Vector2d>& via) const {
  const auto t_total = Clock::now();
  // The map is shared (Python can reach its members): a cost map resized or moved since
  // construction would be read out of bounds and no longer matches the precomputed graph.
  if (!(map->cost.geometry == cost_geometry) || map->cost.data.size() != cost_cells) {
    throw std::logic_error("Planner: the map's cost map changed after the Planner was built");
  }
  PlanResult r;
  auto done = [&](bool ok) {
    if (ok) finish_ok("agronav", &r);
    r.times.total_ms = ms_since(t_total);
    return r;
  };
  if (auto refused = check_query(map->cost, config.obstacles, start, goal, via)) {
    r = std::move(*refused);
    return done(false);
  }
  Query q;
  q.points.push_back({start.x, start.y});
  q.points.insert(q.points.end(), via.begin(), via.end());
  q.points.push_back({goal.x, goal.y});
  snap_points(&q, &r);
  for (std::size_t a = 0; a < q.last(); ++a) {
    if (!graph_leg(&q, a, &r) && !fallback_leg(&q, a, &r)) return done(false);
  }
  Polyline2D route;
  if (!entry_and_exit(q, &route, &r)) return done(false);
  return done(smooth(route, &r));
}

/// Snap candidates of every point: the nearest edge point and its near-ties.
void Planner::Impl::snap_points(Query* q, PlanResult* r) const {
  const auto t0 = Clock::now();
  const std::size_t n = q->points.size();
  q->cands.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    q->cands[i] = edges.snap(q->points[i], config.max_snap_distance_m);
  }
  r->times.snap_ms = ms_since(t0);
  q->chosen.resize(n);
  q->has_chosen.assign(n, 0);
  q->pieces.resize(n - 1);
  q->need_entry = q->on_graph(0);
  q->need_exit = q->on_graph(q->last());
}

/// Leg a → a + 1 by Dijkstra on the graph, when both ends are on one component.
bool Planner::Impl::graph_leg(Query* q, std::size_t a, PlanResult* r) const {
  const std::size_t b = a + 1;
  if (!q->on_graph(a) || !q->on_graph(b)) return false;
  const std::vector<Snap> from = q->has_chosen[a] ? std::vector<Snap>{q->chosen[a]} : q->cands[a];
  std::vector<Snap> to;
  for (const Snap& c : q->cands[b]) {
    for (const Snap& f : from) {
      if (route_graph.component(map->graph.edges[f.edge].a) ==
          route_graph.component(map->graph.edges[c.edge].a)) {
        to.push_back(c);
        break;
      }
    }
  }
  if (to.empty()) return false;
  const auto t0 = Clock::now();
  std::size_t ti = 0;
  const bool served = shortest_route(route_graph, from, to, &q->pieces[a], &ti);
  r->times.graph_search_ms += ms_since(t0);
  if (!served) return false;
  if (!q->has_chosen[a]) {  // the source the route left from
    for (const Snap& f : from) {
      if ((f.point - q->pieces[a].front()).norm() < 1e-12) q->chosen[a] = f;
    }
    q->has_chosen[a] = 1;
  }
  q->chosen[b] = to[ti];
  q->has_chosen[b] = 1;
  return true;
}

/// Leg a → a + 1 on the cost map, from the point the previous leg reached (or the start itself)
/// to b's snap point (or b itself when it is off the graph, or the goal). False (and the failed
/// result) when there is none.
bool Planner::Impl::fallback_leg(Query* q, std::size_t a, PlanResult* r) const {
  const std::size_t b = a + 1;
  if (a == 0) q->need_entry = false;
  if (b == q->last()) q->need_exit = false;
  const Eigen::Vector2d pa =
      a == 0 ? q->points[0] : (q->has_chosen[a] ? q->chosen[a].point : q->points[a]);
  Eigen::Vector2d pb = q->points[b];
  if (b != q->last() && q->on_graph(b)) {
    q->chosen[b] = q->cands[b].front();
    q->has_chosen[b] = 1;
    pb = q->chosen[b].point;
  }
  const auto t0 = Clock::now();
  const auto leg = grid.plan(pa, pb, config.fallback_window_margin_m, false, true);
  r->times.grid_search_ms += ms_since(t0);
  const int leg_id = static_cast<int>(a);
  if (!leg) {
    r->status = PlanStatus::kNoValidPath;
    r->message = "no path for leg " + std::to_string(leg_id) + " on the graph or the cost map";
    return false;
  }
  q->pieces[a] = leg->line;
  r->fallback_legs.push_back(leg_id);
  if (leg->used_unknown) r->unknown_legs.push_back(leg_id);
  return true;
}

/// Entry (start → its snap point) and exit (the goal's snap point → goal) by Theta*, joined with
/// the legs into *route.
bool Planner::Impl::entry_and_exit(const Query& q, Polyline2D* route, PlanResult* r) const {
  const auto t0 = Clock::now();
  const Eigen::Vector2d ps = q.points.front(), pg = q.points.back();
  const double margin = config.entry_window_margin_m;
  auto refuse = [&](const char* what) {
    r->times.entry_exit_ms = ms_since(t0);
    r->status = PlanStatus::kNoValidPath;
    r->message = what;
    return false;
  };
  Polyline2D entry{ps}, exit_piece{pg};
  if (q.need_entry) {
    const auto leg = grid.plan(ps, q.chosen[0].point, margin, false, false);
    if (!leg) return refuse("no path from the start to the graph");
    entry = leg->line;
  }
  if (q.need_exit) {
    const auto leg = grid.plan(q.chosen[q.last()].point, pg, margin, false, false);
    if (!leg) return refuse("no path from the graph to the goal");
    exit_piece = leg->line;
  }
  r->times.entry_exit_ms = ms_since(t0);
  append(route, entry);
  for (const Polyline2D& p : q.pieces) append(route, p);
  append(route, exit_piece);
  return true;
}

/// Smoothing, resampling and the safety check; legs that crossed unknown cells may be smoothed
/// over them too.
bool Planner::Impl::smooth(const Polyline2D& route, PlanResult* r) const {
  const auto t0 = Clock::now();
  SmoothingReport rep;
  ObstacleModel model = config.obstacles;
  model.allow_unknown = model.allow_unknown || !r->unknown_legs.empty();
  r->poses =
      smooth_path(route, map->cost, config.smoothing, model, &rep, smoother_fields.for_model(model));
  r->times.smoothing_ms = ms_since(t0);
  r->repair_iterations = rep.repair_iterations;
  r->local_fallbacks = rep.local_fallbacks;
  r->route = route;
  if (!rep.safe) {
    r->poses.clear();
    r->status = PlanStatus::kNoValidPath;
    r->message =
        "the route touches an obstacle cell even unsmoothed (graph or cost map inconsistent "
        "near it)";
    return false;
  }
  return true;
}

Planner::Planner(std::shared_ptr<const OrchardMap> map, PlannerConfig config)
    : impl_(std::make_unique<Impl>(std::move(map), config)) {}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

PlanResult Planner::plan(const Pose2D& start, const Pose2D& goal,
                         const std::vector<Eigen::Vector2d>& via) const {
  return impl_->plan(start, goal, via);
}

const OrchardMap& Planner::map() const { return *impl_->map; }
const PlannerConfig& Planner::config() const { return impl_->config; }
std::size_t Planner::usable_edges() const { return impl_->route_graph.usable_edges(); }
std::size_t Planner::blocked_edges() const {
  return impl_->map->graph.edges.size() - impl_->route_graph.usable_edges();
}

}  // namespace agronav
