// SPDX-License-Identifier: Apache-2.0
// The online stage: snap to the graph, Dijkstra leg by leg through the via points, Theta* on the
// cost map for the entry, the exit and the legs the graph cannot serve, then B-spline smoothing
// with a safety check and uniform resampling. The parts are the route graph, the edge index,
// the route search, the grid legs and the smoother; plan() strings them together.
#include "agronav/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <array>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <sstream>
#include <utility>

#include "agronav/core/geometry.hpp"
#include "agronav/core/util.hpp"
#include "agronav/planning/clearance.hpp"
#include "agronav/planning/edge_index.hpp"
#include "agronav/planning/grid_leg.hpp"
#include "agronav/planning/route_graph.hpp"
#include "agronav/mapping/cost_layers.hpp"
#include "agronav/planning/route_search.hpp"
#include "agronav/planning/through_route.hpp"
#include "agronav/planning/turns.hpp"

namespace agronav {

double inscribed_radius_m(const PlannerConfig& config) {
  const Polyline2D& f = config.footprint;
  if (f.empty()) return config.robot_radius_m;
  // Inside a simple polygon the origin lies on the same side of every edge (a convex outline, as
  // Nav2 footprints are); otherwise it is outside, and the radius is 0.
  double radius = std::numeric_limits<double>::infinity();
  int side = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector2d a = f[i], b = f[(i + 1) % f.size()];
    const double len = (b - a).norm();
    if (!(len > 0.0)) continue;
    const double c = cross2(b - a, -a) / len;  // signed distance of the origin from edge a→b
    const int s = c > 0.0 ? 1 : (c < 0.0 ? -1 : 0);
    if (s == 0 || (side != 0 && s != side)) return 0.0;
    side = s;
    radius = std::min(radius, std::abs(c));
  }
  return std::isfinite(radius) ? radius : 0.0;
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
  non_negative(c.max_snap_distance_m, "max_snap_distance_m");
  non_negative(c.entry_window_margin_m, "entry_window_margin_m");
  non_negative(c.fallback_window_margin_m, "fallback_window_margin_m");
  non_negative(c.robot_radius_m, "robot_radius_m");
  for (const auto& [v, name] : {std::pair{c.max_via_points, "max_via_points"},
                                std::pair{c.max_poses, "max_poses"},
                                std::pair{c.max_grid_expansions, "max_grid_expansions"}}) {
    if (v < 1) throw std::invalid_argument(std::string("PlannerConfig.") + name + " must be >= 1");
  }
  if (!c.footprint.empty()) {
    if (c.robot_radius_m > 0.0) {
      throw std::invalid_argument(
          "PlannerConfig: set robot_radius_m or footprint, not both (the footprint's inscribed "
          "radius is the robot radius)");
    }
    if (c.footprint.size() < 3) {
      throw std::invalid_argument("PlannerConfig.footprint must have at least 3 corners");
    }
    for (const auto& p : c.footprint) {
      if (!p.allFinite()) throw std::invalid_argument("PlannerConfig.footprint: a corner is not finite");
    }
    if (!(inscribed_radius_m(c) > 0.0)) {
      throw std::invalid_argument(
          "PlannerConfig.footprint must enclose the robot's origin (0, 0) with a non-zero area");
    }
  }
  non_negative(c.min_turning_radius_m, "min_turning_radius_m");
  non_negative(c.goal_tolerance_m, "goal_tolerance_m");
  non_negative(c.heading_lead_m, "heading_lead_m");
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

/// The map's cost map with the tree-row walls and the robot's inscribed radius drawn in; the
/// corridors narrower than the robot go to *notes.
CostMap make_planning_cost(const std::shared_ptr<const OrchardMap>& map,
                           const PlannerConfig& config, std::vector<std::string>* notes) {
  CostMap cost = checked_cost(map, config);
  if (config.rows_are_walls) draw_row_walls(map->rows, &cost);
  const double radius = inscribed_radius_m(config);
  if (radius > 0.0) {
    const std::vector<float> dist = lethal_distance_m(cost);
    inflate_inscribed(dist, radius, &cost);
    for (const NarrowCorridor& n : narrow_corridors(map->graph, cost, dist, radius)) {
      notes->push_back(n.describe(map->graph, radius));
    }
  }
  return cost;
}

void append(Polyline2D* route, const Polyline2D& piece) {
  for (const auto& p : piece) {
    if (route->empty() || (p - route->back()).squaredNorm() > 1e-18) route->push_back(p);
  }
}

/// Start and goal join the graph by an entry or exit leg up to this × max_snap_distance_m away.
constexpr double kEntrySnapFactor = 4.0;

Eigen::Vector2d heading(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }

/// The query after the endpoint rules: points on obstacle cells moved within goal_tolerance_m,
/// points on unknown cells accepted (and noted).
struct Ends {
  Pose2D start, goal;
  std::vector<Eigen::Vector2d> via;
  std::vector<double> via_yaw;  ///< NaN: a via point without a heading
  bool unknown = false;         ///< some point stands on an unknown cell
};

/// One query's working state: the points in order (lead-in point, via…, lead-out point), each
/// one's snap candidates, the snap each was routed through, and each leg's piece.
struct Query {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> yaws;  ///< heading at each point, NaN when none
  std::vector<std::vector<Snap>> cands;
  std::vector<Snap> chosen;
  std::vector<char> has_chosen;
  std::vector<Polyline2D> pieces;
  bool need_entry = false, need_exit = false;
  bool unknown = false;  ///< entry and exit may cross unknown cells
  mutable SearchBudget budget;  ///< the cells its grid legs may still expand (max_grid_expansions)

  std::size_t last() const { return points.size() - 1; }
  bool on_graph(std::size_t i) const { return !cands[i].empty(); }
};

/// This thread's buffer for the straight runs of a query's poses (smooth() fills it,
/// report_path() reads it), kept across queries. Not inlined (see grid_search.cpp's scratch()).
[[gnu::noinline]] std::vector<StraightRun>& straight_runs() {
  thread_local std::vector<StraightRun> runs;
  return runs;
}

std::string format_m(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

}  // namespace

struct Planner::Impl {
  std::shared_ptr<const OrchardMap> map;
  PlannerConfig config;
  std::vector<std::string> notes;
  CostMap plan_cost;  ///< the map's cost map, rows as walls, the robot's inscribed radius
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
        plan_cost(make_planning_cost(map, config, &notes)),
        grid(plan_cost, config.obstacles, config.theta_star, config.fallback_allow_unknown),
        route_graph(map->graph, grid),
        edges(route_graph),
        cost_geometry(map->cost.geometry),
        cost_cells(map->cost.data.size()),
        smoother_fields(plan_cost, config.obstacles) {}

  PlanResult plan(Ends ends) const;
  void resolve_ends(Ends* e, PlanResult* r) const;
  bool resolve_point(const char* name, Eigen::Vector2d* p, bool* unknown, PlanResult* r) const;
  Eigen::Vector2d lead_point(const Pose2D& p, double sign, const char* name, PlanResult* r) const;
  void snap_points(Query* q, PlanResult* r) const;
  bool through_legs(Query* q, PlanResult* r) const;
  bool graph_leg(Query* q, std::size_t a, PlanResult* r) const;
  bool fallback_leg(Query* q, std::size_t a, PlanResult* r) const;
  bool graph_legs_over_unknown(const Query& q, PlanResult* r) const;
  bool budget_spent(const Query& q, const std::string& leg, PlanResult* r) const;
  void round_turns(const ObstacleModel& model, Polyline2D* route, PlanResult* r) const;
  bool entry_and_exit(const Query& q, Polyline2D* route, PlanResult* r) const;
  bool smooth(Polyline2D full, const Ends& e, bool unknown, std::vector<StraightRun>* straight,
              PlanResult* r) const;
  void report_path(const std::vector<StraightRun>& straight, PlanResult* r) const;
  int component_of(const Snap& s) const { return route_graph.component(map->graph.edges[s.edge].a); }
};

PlanResult Planner::Impl::plan(Ends ends) const {
  const auto t_total = Clock::now();
  // The map is shared (Python can reach its members): a cost map resized or moved since
  // construction would be read out of bounds and no longer matches the precomputed graph.
  if (!(map->cost.geometry == cost_geometry) || map->cost.data.size() != cost_cells) {
    throw std::logic_error("Planner: the map's cost map changed after the Planner was built");
  }
  PlanResult r;
  auto done = [&](bool ok) {
    if (ok) finish_ok("agronav", r.length_m, &r);  // report_path summed the length
    r.times.total_ms = ms_since(t_total);
    return std::move(r);  // (a copy of the poses otherwise: r is captured, not a local)
  };
  if (ends.via.size() > static_cast<std::size_t>(config.max_via_points)) {
    r.status = PlanStatus::kLimitExceeded;
    r.message = std::to_string(ends.via.size()) + " via points, over PlannerConfig.max_via_points = " +
                std::to_string(config.max_via_points);
    return done(false);
  }
  const ObstacleModel blocks_nothing{cost::kUnknown, true};  // finite and inside the map?
  if (auto refused = check_query(plan_cost, blocks_nothing, ends.start, ends.goal, ends.via)) {
    r = std::move(*refused);
    return done(false);
  }
  resolve_ends(&ends, &r);
  ObstacleModel accept_unknown = config.obstacles;
  accept_unknown.allow_unknown = true;  // resolve_ends accepted unknown end cells
  if (auto refused = check_query(plan_cost, accept_unknown, ends.start, ends.goal, ends.via)) {
    refused->warnings = r.warnings;
    r = std::move(*refused);
    return done(false);
  }
  Query q;
  q.unknown = ends.unknown;
  q.budget.max_expansions = static_cast<std::size_t>(config.max_grid_expansions);
  q.points.push_back(lead_point(ends.start, 1.0, "start", &r));
  q.points.insert(q.points.end(), ends.via.begin(), ends.via.end());
  q.points.push_back(lead_point(ends.goal, -1.0, "goal", &r));
  q.yaws.push_back(ends.start.yaw_rad);
  q.yaws.insert(q.yaws.end(), ends.via_yaw.begin(), ends.via_yaw.end());
  q.yaws.push_back(ends.goal.yaw_rad);
  snap_points(&q, &r);
  if (!through_legs(&q, &r)) {
    for (std::size_t a = 0; a < q.last(); ++a) {
      if (!graph_leg(&q, a, &r) && !fallback_leg(&q, a, &r)) return done(false);
    }
  }
  const bool over_unknown = graph_legs_over_unknown(q, &r);
  // The route runs from the start to the lead-in point, … the lead-out point, to the goal.
  Polyline2D route{Eigen::Vector2d(ends.start.x, ends.start.y)};
  if (!entry_and_exit(q, &route, &r)) return done(false);
  std::vector<StraightRun>& straight = straight_runs();
  if (!smooth(std::move(route), ends, q.unknown || over_unknown || !r.unknown_legs.empty(),
              &straight, &r)) {
    return done(false);
  }
  report_path(straight, &r);
  return done(true);
}

/// The endpoint rules for the start, the goal and every via point.
void Planner::Impl::resolve_ends(Ends* e, PlanResult* r) const {
  Eigen::Vector2d s(e->start.x, e->start.y), g(e->goal.x, e->goal.y);
  if (resolve_point("start", &s, &e->unknown, r)) e->start.x = s.x(), e->start.y = s.y();
  if (resolve_point("goal", &g, &e->unknown, r)) e->goal.x = g.x(), e->goal.y = g.y();
  for (std::size_t i = 0; i < e->via.size(); ++i) {
    const std::string name = "via[" + std::to_string(i) + "]";
    resolve_point(name.c_str(), &e->via[i], &e->unknown, r);
  }
}

/// A point on an unknown cell: accepted, with a warning. On an obstacle cell: moved to the
/// nearest free cell within goal_tolerance_m (a warning; true), else left for check_query to
/// refuse.
bool Planner::Impl::resolve_point(const char* name, Eigen::Vector2d* p, bool* unknown,
                                  PlanResult* r) const {
  const GridGeometry& geo = plan_cost.geometry;
  const auto cell = geo.world_to_cell(p->x(), p->y());
  const std::uint8_t v = plan_cost.at(cell->x(), cell->y());
  if (v == cost::kUnknown) {
    if (!config.obstacles.allow_unknown) {
      r->warnings.push_back(std::string(name) + " " + format_point(*p) +
                            " is on an unknown (unseen) cell: accepted");
      *unknown = true;
    }
    return false;
  }
  if (!config.obstacles.blocks(v) || !(config.goal_tolerance_m > 0.0)) return false;
  const int reach = static_cast<int>(std::ceil(config.goal_tolerance_m / geo.resolution_m));
  double best = config.goal_tolerance_m;
  std::optional<Eigen::Vector2d> found;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int c = cell->x() + dx, w = cell->y() + dy;
      if (!geo.in_bounds(c, w) || config.obstacles.blocks(plan_cost.at(c, w)) ||
          plan_cost.at(c, w) == cost::kUnknown) {
        continue;
      }
      const Eigen::Vector2d q = geo.cell_center(c, w);
      if ((q - *p).norm() <= best) best = (q - *p).norm(), found = q;
    }
  }
  if (!found) return false;
  r->warnings.push_back(std::string(name) + " " + format_point(*p) +
                        " is on an obstacle cell: moved " + format_m(best) + " m to " +
                        format_point(*found) + " (goal_tolerance_m)");
  *p = *found;
  return true;
}

/// The point heading_lead_m ahead of the start along its yaw (sign +1), or behind the goal
/// (sign −1), when the straight piece to it is free; the pose's own point (and a warning)
/// otherwise.
Eigen::Vector2d Planner::Impl::lead_point(const Pose2D& p, double sign, const char* name,
                                          PlanResult* r) const {
  const Eigen::Vector2d at(p.x, p.y);
  if (!(config.heading_lead_m > 0.0)) return at;
  const Eigen::Vector2d lead = at + sign * config.heading_lead_m * heading(p.yaw_rad);
  ObstacleModel model = config.obstacles;
  const auto c = plan_cost.geometry.world_to_cell(at.x(), at.y());
  model.allow_unknown = model.allow_unknown || plan_cost.at(c->x(), c->y()) == cost::kUnknown;
  if (segment_is_free(plan_cost, at, lead, model)) return lead;
  r->warnings.push_back(std::string("the ") + name + "'s yaw points into an obstacle within " +
                        format_m(config.heading_lead_m) + " m: the path " +
                        (sign > 0 ? "does not leave along it" : "does not arrive along it"));
  return at;
}

/// Snap candidates of every point: the nearest edge point and its near-ties.
void Planner::Impl::snap_points(Query* q, PlanResult* r) const {
  const auto t0 = Clock::now();
  const std::size_t n = q->points.size();
  q->cands.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    q->cands[i] = edges.snap(q->points[i], config.max_snap_distance_m);
  }
  // A start or goal farther off joins the graph by a local entry or exit grid leg (round the
  // row ends when a row lies between) rather than by one grid leg across the whole orchard.
  for (const std::size_t i : {std::size_t{0}, n - 1}) {
    if (q->cands[i].empty()) {
      q->cands[i] = edges.snap(q->points[i], kEntrySnapFactor * config.max_snap_distance_m);
    }
  }
  r->times.snap_ms = ms_since(t0);
  q->chosen.resize(n);
  q->has_chosen.assign(n, 0);
  q->pieces.resize(n - 1);
  q->need_entry = q->on_graph(0);
  q->need_exit = q->on_graph(q->last());
}

/// Every leg at once by the through route, when every point is on one component of the graph:
/// the direction of travel at each point is chosen so that the route never reverses inside a
/// corridor (the start's, the goal's and a via pose's heading fix it where they lie along one).
bool Planner::Impl::through_legs(Query* q, PlanResult* r) const {
  std::vector<Snap> snaps;
  std::vector<ChainDirection> dirs;
  auto direction = [&](std::size_t i, const Snap& s) -> ChainDirection {
    const bool near = s.distance < 1.0 && std::isfinite(q->yaws[i]);
    return near ? direction_of_heading(route_graph, s, q->yaws[i]) : 0;
  };
  for (std::size_t i = 0; i < q->points.size(); ++i) {
    if (!q->on_graph(i)) return false;
    const Snap& s = q->cands[i].front();
    if (component_of(s) != component_of(q->cands[0].front())) return false;
    snaps.push_back(s);
    dirs.push_back(direction(i, s));
  }
  // A start in the headland that heads into a corridor can lie nearer a headland edge (at the
  // corridor's end, towards the next corridor) than the corridor itself; from that edge the
  // route, never reversing, may have to run through the next corridor first (200 m more on a
  // 100 m block). So the nearest edge within 30° of the yaw is tried as well (the same for the
  // goal), and the shortest route counting the snap distances is taken.
  const std::size_t n = snaps.size();
  std::array<std::vector<Snap>, 2> ends;
  for (int k = 0; k < 2; ++k) {
    const std::size_t i = k == 0 ? 0 : n - 1;
    ends[k].push_back(snaps[i]);
    if (!std::isfinite(q->yaws[i])) continue;
    const Snap a = edges.snap_along(q->points[i], heading(q->yaws[i]), config.max_snap_distance_m);
    // Not the nearest point again (on the same edge, or on its neighbour at a shared node).
    const bool same = (a.point - snaps[i].point).norm() <= EdgeIndex::kSnapTie_m;
    if (a.edge >= 0 && !same && direction(i, a) != 0 &&
        component_of(a) == component_of(snaps[0])) {
      ends[k].push_back(a);
    }
  }
  const auto t0 = Clock::now();
  bool found = false;
  double best = std::numeric_limits<double>::infinity();
  Polyline2D route;
  for (const Snap& first : ends[0]) {
    for (const Snap& last : ends[1]) {
      snaps.front() = first, snaps.back() = last;
      dirs.front() = direction(0, first), dirs.back() = direction(n - 1, last);
      if (!through_route(route_graph, snaps, dirs, &route)) continue;
      const double length = first.distance + polyline_length(route) + last.distance;
      if (length < best) {
        best = length, found = true;
        q->pieces[0].swap(route);
        q->chosen = snaps;
      }
    }
  }
  r->times.graph_search_ms += ms_since(t0);
  if (!found) return false;
  q->has_chosen.assign(snaps.size(), 1);
  return true;
}

/// Leg a → a + 1 by Dijkstra on the graph, when both ends are on one component.
bool Planner::Impl::graph_leg(Query* q, std::size_t a, PlanResult* r) const {
  const std::size_t b = a + 1;
  if (!q->on_graph(a) || !q->on_graph(b)) return false;
  const std::vector<Snap> from = q->has_chosen[a] ? std::vector<Snap>{q->chosen[a]} : q->cands[a];
  std::vector<Snap> to;
  for (const Snap& c : q->cands[b]) {
    for (const Snap& f : from) {
      if (component_of(f) == component_of(c)) {
        to.push_back(c);
        break;
      }
    }
  }
  if (to.empty()) {
    r->warnings.push_back("leg " + std::to_string(a) + ": its ends lie on different components of "
                          "the graph (" + std::to_string(component_of(from.front())) + " and " +
                          std::to_string(component_of(q->cands[b].front())) + ")");
    return false;
  }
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

/// The failed result of a query whose grid legs spent max_grid_expansions, naming the leg.
bool Planner::Impl::budget_spent(const Query& q, const std::string& leg, PlanResult* r) const {
  r->status = PlanStatus::kLimitExceeded;
  r->message = "the grid search for " + leg + " stopped after " + std::to_string(q.budget.used - 1) +
               " cell expansions (PlannerConfig.max_grid_expansions = " +
               std::to_string(config.max_grid_expansions) + ")";
  return false;
}

/// Whether the graph legs follow a connector over unknown cells (RouteGraph::crosses_unknown);
/// if so, a warning gives how far.
bool Planner::Impl::graph_legs_over_unknown(const Query& q, PlanResult* r) const {
  if (!route_graph.crosses_unknown()) return false;
  double unknown_m = 0.0;
  for (std::size_t a = 0; a < q.pieces.size(); ++a) {
    const int leg = static_cast<int>(a);
    if (std::find(r->fallback_legs.begin(), r->fallback_legs.end(), leg) !=
        r->fallback_legs.end()) {
      continue;  // grid legs report unknown cells themselves
    }
    unknown_m += unknown_length_m(plan_cost, q.pieces[a]);
  }
  if (unknown_m <= 0.0) return false;
  char metres[32];
  std::snprintf(metres, sizeof metres, "%.1f", unknown_m);
  r->warnings.push_back(std::string("the route follows a connector between parts of the graph over ") +
                        metres + " m of ground the survey did not see");
  return true;
}

/// Leg a → a + 1 on the planning cost map, from the point the previous leg reached (or the
/// lead-in point itself) to b's snap point (or b itself when it is off the graph, or the
/// lead-out point). False (and the failed result naming the leg) when there is none.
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
  const auto leg = grid.plan(pa, pb, config.fallback_window_margin_m, false, true, &q->budget);
  r->times.grid_search_ms += ms_since(t0);
  const int leg_id = static_cast<int>(a);
  if (!leg && q->budget.exceeded) return budget_spent(*q, "leg " + std::to_string(leg_id), r);
  if (!leg) {
    r->status = PlanStatus::kNoValidPath;
    r->message = "no path for leg " + std::to_string(leg_id) + " from " + format_point(pa) +
                 " to " + format_point(pb) + " on the graph or the cost map" +
                 (config.rows_are_walls ? " without crossing a tree row" : "");
    return false;
  }
  q->pieces[a] = leg->line;
  r->fallback_legs.push_back(leg_id);
  if (leg->used_unknown) r->unknown_legs.push_back(leg_id);
  return true;
}

/// Entry (lead-in point → its snap point) and exit (the lead-out point's snap point → the
/// lead-out point) by Theta*, appended with the legs to *route.
bool Planner::Impl::entry_and_exit(const Query& q, Polyline2D* route, PlanResult* r) const {
  const auto t0 = Clock::now();
  const Eigen::Vector2d ps = q.points.front(), pg = q.points.back();
  const double margin = config.entry_window_margin_m;
  const std::string walls = config.rows_are_walls ? " without crossing a tree row" : "";
  auto refuse = [&](const std::string& what) {
    r->times.entry_exit_ms = ms_since(t0);
    r->status = PlanStatus::kNoValidPath;
    r->message = what + walls;
    return false;
  };
  Polyline2D entry{ps}, exit_piece{pg};
  if (q.need_entry) {
    const auto leg = grid.plan(ps, q.chosen[0].point, margin, false, q.unknown, &q.budget);
    if (!leg && q.budget.exceeded) return budget_spent(q, "the entry", r);
    if (!leg) return refuse("no path for the entry from the start to the graph");
    entry = leg->line;
  }
  if (q.need_exit) {
    const auto leg = grid.plan(q.chosen[q.last()].point, pg, margin, false, q.unknown, &q.budget);
    if (!leg && q.budget.exceeded) return budget_spent(q, "the exit", r);
    if (!leg) return refuse("no path for the exit from the graph to the goal");
    exit_piece = leg->line;
  }
  r->times.entry_exit_ms = ms_since(t0);
  std::size_t points = entry.size() + exit_piece.size() + 2;  // + the start and the goal (smooth)
  for (const Polyline2D& p : q.pieces) points += p.size();
  route->reserve(points);
  append(route, entry);
  for (const Polyline2D& p : q.pieces) append(route, p);
  append(route, exit_piece);
  return true;
}

/// Smoothing, resampling and the safety check of the route from the start through the lead-in
/// point … the lead-out point (`full`, the goal appended here); legs that crossed unknown cells
/// may be smoothed over them too. The poses' straight runs go to *straight (for report_path).
bool Planner::Impl::smooth(Polyline2D full, const Ends& e, bool unknown,
                           std::vector<StraightRun>* straight, PlanResult* r) const {
  const auto t0 = Clock::now();
  SmoothingReport rep;
  ObstacleModel model = config.obstacles;
  model.allow_unknown = model.allow_unknown || unknown;
  // The straight pieces from the start to the lead-in point and from the lead-out point to the
  // goal are part of the route: B-spline controls on them keep the path's ends along the yaws.
  append(&full, {Eigen::Vector2d(e.goal.x, e.goal.y)});
  if (config.min_turning_radius_m > 0.0) round_turns(model, &full, r);
  // The route's length bounds the poses. |dx| + |dy| over its pieces bounds the length (far
  // beyond the rounding: the 1e-9): the square roots of the exact length are taken only when
  // that bound is not clearly within max_poses.
  double bound = 0.0;
  for (std::size_t i = 1; i < full.size(); ++i) {
    bound += std::abs(full[i].x() - full[i - 1].x()) + std::abs(full[i].y() - full[i - 1].y());
  }
  const double step = config.smoothing.resample_step_m;
  const double max_poses = static_cast<double>(config.max_poses);
  const double length = bound * (1.0 + 1e-9) / step <= max_poses ? 0.0 : polyline_length(full);
  const double poses = length / step;
  if (!(poses <= max_poses)) {
    r->times.smoothing_ms = ms_since(t0);
    r->status = PlanStatus::kLimitExceeded;
    r->message = "the route is " + detail::format_double(std::round(length)) + " m long: about " +
                 detail::format_double(std::round(poses)) +
                 " poses, over PlannerConfig.max_poses = " + std::to_string(config.max_poses);
    return false;
  }
  straight->clear();  // (resample_polyline reports none)
  r->poses = full.size() > 1 ? smooth_path(full, plan_cost, config.smoothing, model, &rep,
                                           smoother_fields.for_model(model), straight)
                             : resample_polyline(full, config.smoothing.resample_step_m);
  r->times.smoothing_ms = ms_since(t0);
  r->repair_iterations = rep.repair_iterations;
  r->local_fallbacks = rep.local_fallbacks;
  r->route = std::move(full);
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

/// The route's corners rounded to min_turning_radius_m (round_corners, by the radius that keeps
/// the B-spline no tighter); the corners where no such turn fits, as warnings.
void Planner::Impl::round_turns(const ObstacleModel& model, Polyline2D* route,
                                PlanResult* r) const {
  std::vector<TightCorner> tight;
  const double rho = rounding_radius(config.min_turning_radius_m, config.smoothing.control_spacing_m);
  *route = round_corners(*route, rho, config.smoothing.control_spacing_m, 0.05, plan_cost, model,
                         &tight);
  for (const TightCorner& t : tight) {
    r->warnings.push_back(
        "the turn at " + format_point(t.at) + " cannot take min_turning_radius_m (" +
        format_m(config.min_turning_radius_m) + " m): " +
        (t.blocked ? std::string("the arc would pass an obstacle")
                   : "it has room for a radius of " + format_m(t.max_radius_m) + " m"));
  }
}

/// The path's length (the poses' straight runs spare find_cusps their tests); cusps, turns
/// tighter than min_turning_radius_m and narrow corridors, as warnings.
void Planner::Impl::report_path(const std::vector<StraightRun>& straight, PlanResult* r) const {
  const std::vector<Eigen::Vector2d> cusps = find_cusps(r->poses, straight, &r->length_m);
  r->cusps = static_cast<int>(cusps.size());
  for (const auto& c : cusps) {
    r->warnings.push_back("the path reverses its direction of travel (or turns in place by more "
                          "than 90 degrees) at " + format_point(c) +
                          " (no route without a reversal was found)");
  }
  if (config.min_turning_radius_m > 0.0) {
    const auto [radius, where] = tightest_turn(r->poses);
    if (radius < config.min_turning_radius_m) {
      r->warnings.push_back("the path turns tighter than min_turning_radius_m (" +
                            format_m(config.min_turning_radius_m) + " m): radius " +
                            format_m(radius) + " m at " + format_point(where));
    }
  }
  for (const std::string& n : notes) r->warnings.push_back(n);
}

Planner::Planner(std::shared_ptr<const OrchardMap> map, PlannerConfig config)
    : impl_(std::make_unique<Impl>(std::move(map), config)) {}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

PlanResult Planner::plan(const Pose2D& start, const Pose2D& goal,
                         const std::vector<Eigen::Vector2d>& via) const {
  Ends e{start, goal, via, std::vector<double>(via.size(), std::nan("")), false};
  return impl_->plan(std::move(e));
}

PlanResult Planner::plan_through(const Pose2D& start, const Pose2D& goal,
                                 const std::vector<Pose2D>& via) const {
  Ends e{start, goal, {}, {}, false};
  for (const Pose2D& p : via) {
    e.via.emplace_back(p.x, p.y);
    e.via_yaw.push_back(p.yaw_rad);
  }
  return impl_->plan(std::move(e));
}

const OrchardMap& Planner::map() const { return *impl_->map; }
const PlannerConfig& Planner::config() const { return impl_->config; }
const CostMap& Planner::planning_cost() const { return impl_->plan_cost; }
const std::vector<std::string>& Planner::notes() const { return impl_->notes; }
std::size_t Planner::usable_edges() const { return impl_->route_graph.usable_edges(); }
std::size_t Planner::blocked_edges() const {
  return impl_->map->graph.edges.size() - impl_->route_graph.usable_edges();
}

}  // namespace agronav
