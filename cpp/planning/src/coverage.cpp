// SPDX-License-Identifier: Apache-2.0
// Planner::cover: the selected corridors as lanes (their node lines, driven end to end), an order
// over them (snake, skip, shortest or given, with the direction of each lane), and the joins:
// headland turns by Dubins or Reeds–Shepp curves checked against the planning cost map and every
// other corridor, or a transit over the graph (plan()) where no curve fits.
#include "agronav/planning/coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "agronav/core/geometry.hpp"
#include "agronav/core/util.hpp"
#include "agronav/planning/curves.hpp"
#include "agronav/planning/planner.hpp"
#include "agronav/planning/smoothing.hpp"

namespace agronav {

const char* to_string(CoverageOrder order) {
  switch (order) {
    case CoverageOrder::kSnake: return "snake";
    case CoverageOrder::kSkip: return "skip";
    case CoverageOrder::kShortest: return "shortest";
    case CoverageOrder::kGiven: return "given";
  }
  return "?";
}

CoverageOrder parse_coverage_order(const std::string& text, int* skip) {
  if (text == "snake") return CoverageOrder::kSnake;
  if (text == "shortest") return CoverageOrder::kShortest;
  if (text == "given") return CoverageOrder::kGiven;
  if (text.rfind("skip", 0) == 0) {
    int n = 1;
    if (text.size() > 4) {
      const std::string num = text.substr(text[4] == ':' ? 5 : 4);
      std::size_t used = 0;
      try {
        n = std::stoi(num, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (num.empty() || used != num.size() || n < 1 || n > 100) {
        throw std::invalid_argument("coverage order '" + text +
                                    "': skip takes a count of 1 to 100, as skip:1");
      }
    }
    if (skip) *skip = n;
    return CoverageOrder::kSkip;
  }
  throw std::invalid_argument("coverage order '" + text +
                              "' is not one of snake, skip:N, shortest, given");
}

const char* to_string(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::kRow: return "row";
    case SegmentKind::kTurn: return "turn";
    case SegmentKind::kTransit: return "transit";
  }
  return "?";
}

std::vector<std::vector<int>> corridor_blocks(const TopoGraph& graph) {
  const int n = static_cast<int>(graph.corridors.size());
  std::map<int, std::vector<int>> by_row;  // row → the corridors it bounds (at most two)
  for (int c = 0; c < n; ++c) {
    by_row[graph.corridors[c].row_a].push_back(c);
    by_row[graph.corridors[c].row_b].push_back(c);
  }
  std::vector<std::vector<int>> nbrs(n);
  for (const auto& [row, cs] : by_row) {
    for (std::size_t i = 0; i < cs.size(); ++i) {
      for (std::size_t j = i + 1; j < cs.size(); ++j) {
        nbrs[cs[i]].push_back(cs[j]);
        nbrs[cs[j]].push_back(cs[i]);
      }
    }
  }
  std::vector<char> seen(n, 0);
  std::vector<std::vector<int>> blocks;
  for (int c0 = 0; c0 < n; ++c0) {
    if (seen[c0]) continue;
    // Walk to one end of the run, then across it.
    int end = c0;
    std::vector<char> walked(n, 0);
    walked[end] = 1;
    for (bool moved = true; moved;) {
      moved = false;
      for (int m : nbrs[end]) {
        if (!walked[m] && !seen[m]) {
          end = m, walked[m] = 1, moved = true;
          break;
        }
      }
    }
    std::vector<int> block{end};
    seen[end] = 1;
    for (bool moved = true; moved;) {
      moved = false;
      for (int m : nbrs[block.back()]) {
        if (!seen[m]) {
          block.push_back(m), seen[m] = 1, moved = true;
          break;
        }
      }
    }
    blocks.push_back(std::move(block));
  }
  return blocks;
}

namespace {

using detail::Clock;
using detail::ms_since;

/// Held–Karp's table grows as 2^n · n: 16 corridors take 32 MB.
constexpr int kExactLimit = 16;

/// A selected corridor as the route drives it.
struct Lane {
  int id = -1;
  int block = 0, rank = 0;  ///< its block and its place across it
  std::vector<Pose2D> poses[2];  ///< driven along the node order (0) and against it (1)
  double length_m = 0.0;
  /// The pose it is entered at and left at when driven in direction +1 (index 0) or −1: the
  /// first and last of its poses.
  Pose2D entry[2], exit[2];
};

int dir_index(int dir) { return dir > 0 ? 0 : 1; }

std::string format_m(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

/// A corridor's interior for the "never enters another corridor" test: the polygon between its
/// two tree lines, with its bounding box.
struct Interior {
  Polyline2D polygon;
  Eigen::Vector2d lo, hi;
};

/// A join of one lane's exit to the next lane's entry, or of the start or goal to the route.
struct Join {
  bool ok = false;
  SegmentKind kind = SegmentKind::kTurn;
  std::vector<Pose2D> poses;
  double length_m = 0.0;
  std::string why;      ///< when not ok
  std::string warning;  ///< a transit from the start or to the goal tighter than the radius
};

class CoverageBuilder {
 public:
  CoverageBuilder(const Planner& planner, const CoverageRequest& req)
      : planner_(planner),
        req_(req),
        graph_(planner.map().graph),
        cost_(planner.planning_cost()),
        step_(planner.config().smoothing.resample_step_m) {
    radius_ = req.min_turning_radius_m >= 0.0 ? req.min_turning_radius_m
                                              : planner.config().min_turning_radius_m;
    for (const Corridor& c : graph_.corridors) interiors_.push_back(interior_of(c));
  }

  CoverageResult run(const Pose2D& start);

 private:
  Interior interior_of(const Corridor& c) const;
  bool in_a_corridor(const Eigen::Vector2d& p) const;
  bool poses_free(const std::vector<Pose2D>& poses) const;
  void select_lanes();
  double estimate(const Pose2D& from, const Pose2D& to) const;
  double& cost_slot(int i, int a, int j, int b);
  double pair_cost(int i, int a, int j, int b);
  std::vector<std::pair<int, int>> order_snake(const Pose2D& start) const;
  std::vector<std::pair<int, int>> order_given(const Pose2D& start);
  std::vector<std::pair<int, int>> order_shortest(const Pose2D& start);
  std::vector<std::pair<int, int>> exact_order(const Pose2D& start);
  std::vector<std::vector<int>> start_sequences(const Pose2D& start);
  std::vector<std::pair<int, int>> heuristic_order(const Pose2D& start);
  double best_directions(const std::vector<int>& seq, const Pose2D& start,
                         std::vector<std::pair<int, int>>* out);
  double start_cost(const Pose2D& start, int i, int a) const;
  double goal_cost(int i, int a) const;
  Join curve_join(const Pose2D& from, const Pose2D& to, bool exit_room, bool entry_room) const;
  Join join(int i, int a, int j, int b);
  Join transit(const Pose2D& from, const Pose2D& to, bool from_lane, bool to_lane,
               bool accept_tight = false) const;
  std::vector<std::pair<int, int>> repair(std::vector<std::pair<int, int>> order,
                                          const Pose2D& start, std::vector<std::string>* blocked);

  const Planner& planner_;
  CoverageRequest req_;
  const TopoGraph& graph_;
  const CostMap& cost_;
  double step_;
  double radius_ = 0.0;
  std::vector<Interior> interiors_;
  std::vector<Lane> lanes_;
  std::map<std::tuple<int, int, int, int>, Join> joins_;  ///< computed joins (i, a, j, b)
  /// The order search's cost of each pair (lane i in direction a, then lane j in direction b),
  /// (2 · lanes)² of them, NaN until estimated (cost_slot).
  std::vector<double> costs_;
  std::vector<int> warm_;  ///< the lanes of the last order, for heuristic_order's search again
};

Interior CoverageBuilder::interior_of(const Corridor& c) const {
  Interior in;
  const auto& rows = planner_.map().rows;
  if (c.row_a < 0 || c.row_b < 0 || c.row_a >= static_cast<int>(rows.size()) ||
      c.row_b >= static_cast<int>(rows.size())) {
    return in;
  }
  const Polyline2D& a = rows[c.row_a].line;
  Polyline2D b = rows[c.row_b].line;
  if (a.size() < 2 || b.size() < 2) return in;
  if ((a.back() - a.front()).dot(b.back() - b.front()) > 0) std::reverse(b.begin(), b.end());
  in.polygon = a;
  in.polygon.insert(in.polygon.end(), b.begin(), b.end());
  in.lo = in.hi = in.polygon.front();
  for (const auto& p : in.polygon) in.lo = in.lo.cwiseMin(p), in.hi = in.hi.cwiseMax(p);
  return in;
}

bool CoverageBuilder::in_a_corridor(const Eigen::Vector2d& p) const {
  for (const Interior& in : interiors_) {
    if (in.polygon.empty() || (p.array() < in.lo.array()).any() ||
        (p.array() > in.hi.array()).any()) {
      continue;
    }
    if (inside_polygon(p, in.polygon)) return true;
  }
  return false;
}

/// Every pose on a cell the obstacle model leaves free, and outside every corridor.
bool CoverageBuilder::poses_free(const std::vector<Pose2D>& poses) const {
  const ObstacleModel& model = planner_.config().obstacles;
  for (const Pose2D& q : poses) {
    const auto cell = cost_.geometry.world_to_cell(q.x, q.y);
    if (!cell || model.blocks(cost_.at(cell->x(), cell->y()))) return false;
    if (in_a_corridor({q.x, q.y})) return false;
  }
  return true;
}

void CoverageBuilder::select_lanes() {
  const int n = static_cast<int>(graph_.corridors.size());
  std::vector<int> ids;
  auto check_id = [&](int c, const char* what) {
    if (c < 0 || c >= n) {
      throw std::invalid_argument(std::string("cover: ") + what + " " + std::to_string(c) +
                                  " does not exist (the map has " + std::to_string(n) +
                                  " corridors, 0.." + std::to_string(n - 1) + ")");
    }
  };
  const std::vector<std::vector<int>> blocks = corridor_blocks(graph_);
  if (!req_.corridors.empty()) {
    for (int c : req_.corridors) {
      check_id(c, "corridor");
      if (std::find(ids.begin(), ids.end(), c) != ids.end()) {
        throw std::invalid_argument("cover: corridor " + std::to_string(c) + " is listed twice");
      }
      ids.push_back(c);
    }
  } else if (!req_.blocks.empty()) {
    for (int b : req_.blocks) {
      if (b < 0 || b >= static_cast<int>(blocks.size())) {
        throw std::invalid_argument("cover: block " + std::to_string(b) + " does not exist (the map has " +
                                    std::to_string(blocks.size()) + " blocks)");
      }
      if (std::count(req_.blocks.begin(), req_.blocks.end(), b) > 1) {
        throw std::invalid_argument("cover: block " + std::to_string(b) + " is listed twice");
      }
      ids.insert(ids.end(), blocks[b].begin(), blocks[b].end());
    }
  } else {
    for (int c = 0; c < n; ++c) {
      const Polyline2D& cl = graph_.corridors[c].centerline;
      if (!req_.region.empty() && (cl.empty() || !inside_polygon(point_at_fraction(cl, 0.5), req_.region))) {
        continue;
      }
      ids.push_back(c);
    }
    if (ids.empty()) throw std::invalid_argument("cover: no corridor's midpoint lies inside the region");
  }
  std::vector<int> block_of(n, 0), rank_of(n, 0);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    for (std::size_t k = 0; k < blocks[b].size(); ++k) {
      block_of[blocks[b][k]] = static_cast<int>(b);
      rank_of[blocks[b][k]] = static_cast<int>(k);
    }
  }
  for (int c : ids) {
    Lane l;
    l.id = c;
    l.block = block_of[c];
    l.rank = rank_of[c];
    Polyline2D line;  // its graph nodes in node order
    for (int node : graph_.corridors[c].nodes) {
      const Eigen::Vector2d p = graph_.nodes[node];
      if (line.empty() || (p - line.back()).norm() > 1e-9) line.push_back(p);
    }
    if (line.size() < 2) {
      throw std::invalid_argument("cover: corridor " + std::to_string(c) + " has fewer than 2 nodes");
    }
    // The corridor as the robot drives it: its node line, resampled once for both directions.
    l.poses[0] = resample_polyline(line, step_);
    l.poses[1].assign(l.poses[0].rbegin(), l.poses[0].rend());
    for (Pose2D& q : l.poses[1]) q.yaw_rad = std::remainder(q.yaw_rad + M_PI, 2.0 * M_PI);
    for (int d = 0; d < 2; ++d) {
      l.entry[d] = l.poses[d].front();
      l.exit[d] = l.poses[d].back();
    }
    for (std::size_t k = 1; k < l.poses[0].size(); ++k) {
      l.length_m += std::hypot(l.poses[0][k].x - l.poses[0][k - 1].x,
                               l.poses[0][k].y - l.poses[0][k - 1].y);
    }
    lanes_.push_back(std::move(l));
  }
  costs_.assign(4 * lanes_.size() * lanes_.size(), std::nan(""));
}

/// The headland travel from one corridor's exit to another's entry as the order search counts it
/// before the join is computed: the shortest curve's length when the two lie on one headland
/// (the exit heads out where the entry heads in: their headings are opposed), and that plus a
/// penalty when they lie on opposite headlands (the route would have to go round a block).
double CoverageBuilder::estimate(const Pose2D& from, const Pose2D& to) const {
  const Eigen::Vector2d a(from.x, from.y), b(to.x, to.y);
  double curve = (b - a).norm();
  if (radius_ > 0.0) {
    curve = req_.allow_reverse ? reeds_shepp_curve(from, to, radius_).length_m()
                               : dubins_curves(from, to, radius_).front().length_m();
  }
  const double opposed = std::cos(from.yaw_rad - to.yaw_rad);
  if (opposed < 0.0) return curve;
  return curve + 1000.0 + (b - a).norm();
}

double& CoverageBuilder::cost_slot(int i, int a, int j, int b) {
  const std::size_t states = 2 * lanes_.size();
  return costs_[static_cast<std::size_t>(2 * i + dir_index(a)) * states +
                static_cast<std::size_t>(2 * j + dir_index(b))];
}

double CoverageBuilder::pair_cost(int i, int a, int j, int b) {
  double& c = cost_slot(i, a, j, b);
  if (std::isnan(c)) c = estimate(lanes_[i].exit[dir_index(a)], lanes_[j].entry[dir_index(b)]);
  return c;
}

double CoverageBuilder::start_cost(const Pose2D& start, int i, int a) const {
  const Pose2D& e = lanes_[i].entry[dir_index(a)];
  return std::hypot(e.x - start.x, e.y - start.y);
}

double CoverageBuilder::goal_cost(int i, int a) const {
  if (!req_.goal) return 0.0;
  const Pose2D& e = lanes_[i].exit[dir_index(a)];
  return std::hypot(e.x - req_.goal->x, e.y - req_.goal->y);
}

/// The best directions for a sequence of lanes (dynamic programming over the two directions of
/// each), into *out; returns the total cost.
double CoverageBuilder::best_directions(const std::vector<int>& seq, const Pose2D& start,
                                        std::vector<std::pair<int, int>>* out) {
  const std::size_t n = seq.size();
  std::vector<std::array<double, 2>> best(n);
  std::vector<std::array<int, 2>> from(n, {0, 0});
  for (int d = 0; d < 2; ++d) best[0][d] = start_cost(start, seq[0], d == 0 ? 1 : -1);
  for (std::size_t k = 1; k < n; ++k) {
    for (int d = 0; d < 2; ++d) {
      best[k][d] = std::numeric_limits<double>::infinity();
      for (int e = 0; e < 2; ++e) {
        const double c = best[k - 1][e] + pair_cost(seq[k - 1], e == 0 ? 1 : -1, seq[k], d == 0 ? 1 : -1);
        if (c < best[k][d]) best[k][d] = c, from[k][d] = e;
      }
    }
  }
  int d = 0;
  double total = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 2; ++e) {
    const double c = best[n - 1][e] + goal_cost(seq[n - 1], e == 0 ? 1 : -1);
    if (c < total) total = c, d = e;
  }
  out->assign(n, {0, 0});
  for (std::size_t k = n; k-- > 0;) {
    (*out)[k] = {seq[k], d == 0 ? 1 : -1};
    d = from[k][d];
  }
  return total;
}

/// Blocks from the start onwards, each swept from its end nearer to where the route is.
std::vector<std::pair<int, int>> CoverageBuilder::order_snake(const Pose2D& start) const {
  std::map<int, std::vector<int>> blocks;  // block → lane indices by rank
  for (std::size_t i = 0; i < lanes_.size(); ++i) blocks[lanes_[i].block].push_back(static_cast<int>(i));
  for (auto& [b, v] : blocks) {
    std::sort(v.begin(), v.end(), [&](int x, int y) { return lanes_[x].rank < lanes_[y].rank; });
  }
  const int stride = req_.order == CoverageOrder::kSkip ? req_.skip + 1 : 1;
  std::vector<std::pair<int, int>> order;
  Eigen::Vector2d at(start.x, start.y);
  auto nearest_dir = [&](int lane) {
    const auto& l = lanes_[lane];
    return (Eigen::Vector2d(l.entry[0].x, l.entry[0].y) - at).norm() <=
                   (Eigen::Vector2d(l.entry[1].x, l.entry[1].y) - at).norm()
               ? 1
               : -1;
  };
  auto dist_to = [&](int lane) {
    const auto& l = lanes_[lane];
    return std::min((Eigen::Vector2d(l.entry[0].x, l.entry[0].y) - at).norm(),
                    (Eigen::Vector2d(l.entry[1].x, l.entry[1].y) - at).norm());
  };
  while (!blocks.empty()) {
    // The block with the end lane nearest to where the route is.
    auto pick = blocks.begin();
    bool reversed = false;
    double best = std::numeric_limits<double>::infinity();
    for (auto it = blocks.begin(); it != blocks.end(); ++it) {
      for (bool rev : {false, true}) {
        const double d = dist_to(rev ? it->second.back() : it->second.front());
        if (d < best) best = d, pick = it, reversed = rev;
      }
    }
    std::vector<int> v = pick->second;
    blocks.erase(pick);
    if (reversed) std::reverse(v.begin(), v.end());
    std::vector<int> seq;
    for (int pass = 0; pass < stride; ++pass) {
      std::vector<int> p;
      for (std::size_t k = pass; k < v.size(); k += stride) p.push_back(v[k]);
      if (pass % 2 == 1) std::reverse(p.begin(), p.end());
      seq.insert(seq.end(), p.begin(), p.end());
    }
    for (int lane : seq) {
      const int d = nearest_dir(lane);
      order.push_back({lane, d});
      const Pose2D& e = lanes_[lane].exit[dir_index(d)];
      at = {e.x, e.y};
    }
  }
  return order;
}

std::vector<std::pair<int, int>> CoverageBuilder::order_given(const Pose2D& start) {
  std::vector<int> seq(lanes_.size());
  std::iota(seq.begin(), seq.end(), 0);
  std::vector<std::pair<int, int>> out;
  best_directions(seq, start, &out);
  return out;
}

/// Held–Karp over (set of lanes driven, last lane, its direction).
std::vector<std::pair<int, int>> CoverageBuilder::exact_order(const Pose2D& start) {
  const int n = static_cast<int>(lanes_.size());
  const std::size_t states = (std::size_t{1} << n) * n * 2;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(states, inf);
  std::vector<int> prev(states, -1);
  auto idx = [n](std::size_t mask, int last, int d) { return (mask * n + last) * 2 + d; };
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 2; ++d) best[idx(std::size_t{1} << i, i, d)] = start_cost(start, i, d == 0 ? 1 : -1);
  }
  for (std::size_t mask = 1; mask < (std::size_t{1} << n); ++mask) {
    for (int i = 0; i < n; ++i) {
      if (!(mask >> i & 1)) continue;
      for (int d = 0; d < 2; ++d) {
        const double here = best[idx(mask, i, d)];
        if (!std::isfinite(here)) continue;
        for (int j = 0; j < n; ++j) {
          if (mask >> j & 1) continue;
          for (int e = 0; e < 2; ++e) {
            const double c = here + pair_cost(i, d == 0 ? 1 : -1, j, e == 0 ? 1 : -1);
            const std::size_t k = idx(mask | std::size_t{1} << j, j, e);
            if (c < best[k]) best[k] = c, prev[k] = static_cast<int>(idx(mask, i, d));
          }
        }
      }
    }
  }
  const std::size_t full = (std::size_t{1} << n) - 1;
  double total = inf;
  std::size_t at = 0;
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 2; ++d) {
      const double c = best[idx(full, i, d)] + goal_cost(i, d == 0 ? 1 : -1);
      if (c < total) total = c, at = idx(full, i, d);
    }
  }
  std::vector<std::pair<int, int>> order;
  if (!std::isfinite(total)) return order;  // no order joins them all
  for (long s = static_cast<long>(at); s >= 0; s = prev[static_cast<std::size_t>(s)]) {
    const int last = static_cast<int>((static_cast<std::size_t>(s) / 2) % n);
    order.push_back({last, static_cast<std::size_t>(s) % 2 == 0 ? 1 : -1});
  }
  std::reverse(order.begin(), order.end());
  return order;
}

/// The snake, skip:1, skip:2 and nearest-neighbour sequences of the lanes.
std::vector<std::vector<int>> CoverageBuilder::start_sequences(const Pose2D& start) {
  std::vector<std::vector<int>> seeds;
  const CoverageRequest saved = req_;
  for (int stride : {0, 1, 2}) {
    req_.order = stride == 0 ? CoverageOrder::kSnake : CoverageOrder::kSkip;
    req_.skip = stride;
    std::vector<int> s;
    for (const auto& [lane, d] : order_snake(start)) s.push_back(lane);
    seeds.push_back(s);
  }
  req_ = saved;
  std::vector<char> used(lanes_.size(), 0);
  std::vector<int> s;
  int last = -1, last_d = 1;
  for (std::size_t k = 0; k < lanes_.size(); ++k) {
    double best = std::numeric_limits<double>::infinity();
    int pick = -1, pick_d = 1;
    for (std::size_t j = 0; j < lanes_.size(); ++j) {
      if (used[j]) continue;
      for (int d : {1, -1}) {
        const double c = k == 0 ? start_cost(start, static_cast<int>(j), d)
                                : pair_cost(last, last_d, static_cast<int>(j), d);
        if (c < best || pick < 0) best = c, pick = static_cast<int>(j), pick_d = d;
      }
    }
    used[pick] = 1;
    s.push_back(pick);
    last = pick, last_d = pick_d;
  }
  seeds.push_back(s);
  return seeds;
}

/// The best of the start sequences with their best directions, each improved by reversing
/// stretches of it (2-opt) while that pays; a search again (warm_ set by repair) starts from the
/// last order alone.
std::vector<std::pair<int, int>> CoverageBuilder::heuristic_order(const Pose2D& start) {
  std::vector<std::vector<int>> seeds;
  if (!warm_.empty()) {
    seeds.push_back(warm_);
    warm_.clear();
  } else {
    seeds = start_sequences(start);
  }
  std::vector<std::pair<int, int>> best_order;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& seed : seeds) {
    std::vector<int> seq = seed;
    std::vector<std::pair<int, int>> o;
    double cost = best_directions(seq, start, &o);
    for (bool improved = true; improved;) {
      improved = false;
      for (std::size_t i = 0; i + 1 < seq.size(); ++i) {
        for (std::size_t j = i + 1; j < seq.size(); ++j) {
          std::vector<int> t = seq;
          std::reverse(t.begin() + static_cast<long>(i), t.begin() + static_cast<long>(j) + 1);
          std::vector<std::pair<int, int>> to;
          const double c = best_directions(t, start, &to);
          if (c < cost - 1e-9) seq = t, o = to, cost = c, improved = true;
        }
      }
    }
    if (cost < best) best = cost, best_order = o;
  }
  if (!std::isfinite(best)) best_order.clear();  // no order joins them all
  return best_order;
}

std::vector<std::pair<int, int>> CoverageBuilder::order_shortest(const Pose2D& start) {
  if (static_cast<int>(lanes_.size()) <= std::min(req_.exact_max_corridors, kExactLimit)) return exact_order(start);
  return heuristic_order(start);
}

/// The shortest valid curve from one pose to the next, trying straight run-outs of 0–3 m beyond
/// a corridor's exit (exit_room) and before a corridor's entry (entry_room), so that a turn can
/// use the depth of the headland.
/// A robot that turns in place (radius 0) still gets a smooth turn where one fits: arcs of
/// 0.45, 0.3 and 0.15 times the distance between the poses, else the straight line.
Join CoverageBuilder::curve_join(const Pose2D& from, const Pose2D& to, bool exit_room,
                                 bool entry_room) const {
  Join best;
  const double gap = std::hypot(to.x - from.x, to.y - from.y);
  std::vector<double> radii{radius_};
  if (!(radius_ > 0.0)) radii = {0.45 * gap, 0.3 * gap, 0.15 * gap};
  struct Candidate {
    double length;
    double e1, e2;
    Curve curve;
  };
  const std::vector<double> runs{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> exit_runs = exit_room ? runs : std::vector<double>{0.0};
  const std::vector<double> entry_runs = entry_room ? runs : std::vector<double>{0.0};
  for (const double radius : radii) {
    if (!(radius > 0.01)) continue;
    std::vector<Candidate> cands;
    for (double e1 : exit_runs) {
      for (double e2 : entry_runs) {
        const Pose2D a{from.x + e1 * std::cos(from.yaw_rad), from.y + e1 * std::sin(from.yaw_rad),
                       from.yaw_rad};
        const Pose2D b{to.x - e2 * std::cos(to.yaw_rad), to.y - e2 * std::sin(to.yaw_rad), to.yaw_rad};
        for (const Curve& c : dubins_curves(a, b, radius)) {
          cands.push_back({c.length_m() + e1 + e2, e1, e2, c});
        }
        if (req_.allow_reverse) {
          const Curve c = reeds_shepp_curve(a, b, radius);
          cands.push_back({c.length_m() + e1 + e2, e1, e2, c});
        }
      }
    }
    std::stable_sort(cands.begin(), cands.end(),
                     [](const Candidate& x, const Candidate& y) { return x.length < y.length; });
    for (const Candidate& c : cands) {
      Curve full = c.curve;
      if (c.e1 > 0.0) full.segments.insert(full.segments.begin(), {0, c.e1});
      if (c.e2 > 0.0) full.segments.push_back({0, c.e2});
      std::vector<Pose2D> poses = sample_curve(full, from, step_);
      if (!poses_free(poses)) continue;
      poses.back() = to;  // the curve ends there up to rounding
      best.ok = true;
      best.poses = std::move(poses);
      best.length_m = c.length;
      return best;
    }
  }
  if (!(radius_ > 0.0)) {  // a robot that turns in place: the straight line, if free
    std::vector<Pose2D> poses = resample_polyline({{from.x, from.y}, {to.x, to.y}}, step_);
    if (poses_free(poses)) {
      best.ok = true;
      best.poses = std::move(poses);
      best.length_m = gap;
      return best;
    }
    best.why = "no free line or arc fits the headland";
    return best;
  }
  best.why = "no turn of radius " + format_m(radius_) + " m fits the headland";
  return best;
}

/// A route over the graph from one pose to another (plan()), accepted when it keeps the turning
/// radius and, unless reversing is allowed, does not reverse. A pose at a corridor's end
/// (from_lane, to_lane) is planned from heading_lead_m inside the corridor, so that the route
/// leaves and reaches it straight along the corridor rather than turning back at the graph's
/// dead end; the piece inside the corridor is cut off again (the corridor's own poses cover it).
/// With accept_tight (the start's and the goal's transits) a turn tighter than the radius is a
/// warning, not a refusal: those legs follow the planner's own min_turning_radius_m.
Join CoverageBuilder::transit(const Pose2D& from, const Pose2D& to, bool from_lane,
                              bool to_lane, bool accept_tight) const {
  Join j;
  j.kind = SegmentKind::kTransit;
  const double lead = planner_.config().heading_lead_m;
  auto moved = [](const Pose2D& p, double by) {
    return Pose2D{p.x + by * std::cos(p.yaw_rad), p.y + by * std::sin(p.yaw_rad), p.yaw_rad};
  };
  const Pose2D a = from_lane ? moved(from, -lead) : from, b = to_lane ? moved(to, lead) : to;
  PlanResult r = planner_.plan(a, b);
  if (!r.ok()) {
    j.why = "no route over the graph (" + r.message + ")";
    return j;
  }
  // Cut at the poses nearest to `from` and `to` within the lead's reach of the ends.
  auto nearest = [&](const Pose2D& p, std::size_t lo, std::size_t hi) {
    std::size_t best = lo;
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = lo; k < hi; ++k) {
      const double e = std::hypot(r.poses[k].x - p.x, r.poses[k].y - p.y);
      if (e < d) d = e, best = k;
    }
    return best;
  };
  const std::size_t reach = static_cast<std::size_t>(std::ceil((lead + 0.5) / step_)) + 1;
  const std::size_t n = r.poses.size();
  const std::size_t k0 = from_lane ? nearest(from, 0, std::min(n, reach)) : 0;
  const std::size_t k1 = to_lane ? nearest(to, n > reach ? n - reach : 0, n) : n - 1;
  if (k1 <= k0) {
    j.why = "the route over the graph does not pass the corridor's end";
    return j;
  }
  std::vector<Pose2D> poses(r.poses.begin() + static_cast<long>(k0),
                            r.poses.begin() + static_cast<long>(k1) + 1);
  poses.front() = from;
  poses.back() = to;
  if (!find_cusps(poses).empty() && !req_.allow_reverse) {
    j.why = "the route over the graph reverses";
    return j;
  }
  if (radius_ > 0.0) {
    const double tight = tightest_turn(poses).first;
    if (tight < 0.95 * radius_) {
      j.why = "the route over the graph turns at a radius of " + format_m(tight) + " m";
      if (!accept_tight) return j;
      j.warning = "the way " + std::string(from_lane ? "to the goal" : "from the start") +
                  " turns at a radius of " + format_m(tight) + " m, tighter than " +
                  format_m(radius_) + " m (PlannerConfig.min_turning_radius_m rounds its corners)";
    }
  }
  j.ok = true;
  j.poses = std::move(poses);
  for (std::size_t k = 1; k < j.poses.size(); ++k) {
    j.length_m += std::hypot(j.poses[k].x - j.poses[k - 1].x, j.poses[k].y - j.poses[k - 1].y);
  }
  return j;
}

Join CoverageBuilder::join(int i, int a, int j, int b) {
  const auto key = std::make_tuple(i, a, j, b);
  auto it = joins_.find(key);
  if (it != joins_.end()) return it->second;
  const Pose2D& from = lanes_[i].exit[dir_index(a)];
  const Pose2D& to = lanes_[j].entry[dir_index(b)];
  Join out = curve_join(from, to, true, true);
  if (!out.ok) {
    Join t = transit(from, to, true, true);
    if (t.ok) {
      out = std::move(t);
    } else {
      out.why += "; " + t.why;
    }
  }
  joins_[key] = out;
  return out;
}

/// The order with every join computed. A join's length replaces its pair's estimate, a blocked
/// join makes its pair infinitely dear, and the order is searched again (shortest when a join was
/// dearer than estimated; skip when its pass pattern has a blocked turn), up to a bound.
/// *blocked lists the joins that stayed blocked.
std::vector<std::pair<int, int>> CoverageBuilder::repair(std::vector<std::pair<int, int>> order,
                                                         const Pose2D& start,
                                                         std::vector<std::string>* blocked) {
  const bool research = req_.order == CoverageOrder::kShortest || req_.order == CoverageOrder::kSkip;
  for (int round = 0; round < 12; ++round) {
    blocked->clear();
    bool changed = false;  // a join dearer than its estimate, or blocked
    for (std::size_t k = 0; k + 1 < order.size(); ++k) {
      const auto [i, a] = order[k];
      const auto [j, b] = order[k + 1];
      const Join jn = join(i, a, j, b);
      const double estimated = pair_cost(i, a, j, b);
      double& cost = cost_slot(i, a, j, b);
      if (jn.ok) {
        // The estimate becomes the join's true length; a dearer join than estimated sends the
        // order search round again.
        if (jn.length_m > estimated + 1e-6) changed = true;
        cost = jn.length_m;
        continue;
      }
      blocked->push_back("corridor " + std::to_string(lanes_[i].id) + " to corridor " +
                         std::to_string(lanes_[j].id) + ": " + jn.why);
      cost = std::numeric_limits<double>::infinity();
      changed = true;
    }
    // skip keeps its pattern unless a turn of it is blocked; shortest searches again whenever
    // a join proved dearer than estimated.
    if (!research || !changed || (req_.order == CoverageOrder::kSkip && blocked->empty())) {
      return order;
    }
    if (req_.order == CoverageOrder::kSkip) {
      // Keep skip's spirit: corridors driven one after another stay skip + 1 apart in a block.
      for (std::size_t x = 0; x < lanes_.size(); ++x) {
        for (std::size_t y = 0; y < lanes_.size(); ++y) {
          if (lanes_[x].block == lanes_[y].block && std::abs(lanes_[x].rank - lanes_[y].rank) <= req_.skip) {
            for (int a : {1, -1}) {
              for (int b : {1, -1}) {
                cost_slot(static_cast<int>(x), a, static_cast<int>(y), b) =
                    std::numeric_limits<double>::infinity();
              }
            }
          }
        }
      }
    }
    warm_.clear();
    if (req_.order == CoverageOrder::kShortest) {  // skip's blocked pattern is no good start
      for (const auto& [lane, d] : order) warm_.push_back(lane);
    }
    std::vector<std::pair<int, int>> next = order_shortest(start);
    if (next.empty() || next == order) return order;  // blocked stays as it is
    order = std::move(next);
  }
  return order;
}

CoverageResult CoverageBuilder::run(const Pose2D& start) {
  const auto t0 = Clock::now();
  CoverageResult r;
  select_lanes();
  std::vector<std::pair<int, int>> order;
  switch (req_.order) {
    case CoverageOrder::kSnake:
    case CoverageOrder::kSkip: order = order_snake(start); break;
    case CoverageOrder::kShortest: order = order_shortest(start); break;
    case CoverageOrder::kGiven: order = order_given(start); break;
  }
  std::vector<std::string> blocked;
  const std::vector<std::pair<int, int>> first = order;
  order = repair(order, start, &blocked);
  auto fail = [&](PlanStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    r.times.total_ms = ms_since(t0);
    return std::move(r);
  };
  if (!blocked.empty()) {
    std::string m = std::string("cover (") + to_string(req_.order) + "): " +
                    std::to_string(blocked.size()) + " turn(s) cannot be driven:";
    for (const auto& b : blocked) m += " [" + b + "]";
    if (req_.order == CoverageOrder::kSnake && radius_ > 0.0) {
      m += "; a wider order (skip:1) or allow_reverse may join them";
    }
    return fail(PlanStatus::kNoValidPath, m);
  }
  if (req_.order == CoverageOrder::kSkip && order != first) {
    r.warnings.push_back("skip:" + std::to_string(req_.skip) +
                         ": the pass pattern had a turn that cannot be driven; the corridors were "
                         "reordered, still skip + 1 apart within a block");
  }
  for (const auto& [lane, d] : order) {
    r.order.push_back(lanes_[lane].id);
    r.directions.push_back(d);
  }
  // The order's estimated cost, as the search counted it.
  double order_cost = start_cost(start, order[0].first, order[0].second);
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    order_cost += pair_cost(order[k].first, order[k].second, order[k + 1].first, order[k + 1].second);
  }
  order_cost += goal_cost(order.back().first, order.back().second);
  r.metrics.order_cost_m = order_cost;

  auto append = [&](const std::vector<Pose2D>& poses, SegmentKind kind, int corridor) {
    for (std::size_t k = 0; k < poses.size(); ++k) {
      if (!r.poses.empty() && k == 0 &&
          std::hypot(poses[0].x - r.poses.back().x, poses[0].y - r.poses.back().y) < 1e-6) {
        if (kind == SegmentKind::kRow) r.pose_kind.back() = kind, r.pose_corridor.back() = corridor;
        continue;  // a corridor's first pose is the turn's last one: it belongs to the corridor
      }
      r.poses.push_back(poses[k]);
      r.pose_kind.push_back(kind);
      r.pose_corridor.push_back(corridor);
    }
  };
  auto add_length = [&](SegmentKind kind, double len) {
    (kind == SegmentKind::kRow ? r.metrics.row_length_m
                               : kind == SegmentKind::kTurn ? r.metrics.turn_length_m
                                                            : r.metrics.transit_length_m) += len;
  };
  // From the start to the first corridor: a curve when one fits, else a route over the graph.
  const Pose2D& entry0 = lanes_[order[0].first].entry[dir_index(order[0].second)];
  if (std::hypot(entry0.x - start.x, entry0.y - start.y) > 1e-6) {
    Join s = curve_join(start, entry0, false, true);
    if (!s.ok) s = transit(start, entry0, false, true, true);
    if (!s.warning.empty()) r.warnings.push_back(s.warning);
    if (!s.ok) return fail(PlanStatus::kNoValidPath, "cover: no way from the start to corridor " +
                                                         std::to_string(lanes_[order[0].first].id) + ": " + s.why);
    append(s.poses, SegmentKind::kTransit, -1);
    add_length(SegmentKind::kTransit, s.length_m);
    ++r.metrics.transits;
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto [lane, d] = order[k];
    append(lanes_[lane].poses[dir_index(d)], SegmentKind::kRow, lanes_[lane].id);
    add_length(SegmentKind::kRow, lanes_[lane].length_m);
    if (k + 1 < order.size()) {
      const Join jn = join(lane, d, order[k + 1].first, order[k + 1].second);
      append(jn.poses, jn.kind, -1);
      add_length(jn.kind, jn.length_m);
      ++(jn.kind == SegmentKind::kTurn ? r.metrics.turns : r.metrics.transits);
    }
  }
  if (req_.goal) {
    const Pose2D& exit = lanes_[order.back().first].exit[dir_index(order.back().second)];
    Join g = curve_join(exit, *req_.goal, true, false);
    if (!g.ok) g = transit(exit, *req_.goal, true, false, true);
    if (!g.warning.empty()) r.warnings.push_back(g.warning);
    if (!g.ok) return fail(PlanStatus::kNoValidPath, "cover: no way from corridor " +
                                                         std::to_string(lanes_[order.back().first].id) +
                                                         " to the goal: " + g.why);
    append(g.poses, SegmentKind::kTransit, -1);
    add_length(SegmentKind::kTransit, g.length_m);
    ++r.metrics.transits;
  }
  if (r.poses.size() > static_cast<std::size_t>(planner_.config().max_poses)) {
    r.poses.clear(), r.pose_kind.clear(), r.pose_corridor.clear();
    return fail(PlanStatus::kLimitExceeded, "cover: the route holds more than PlannerConfig.max_poses = " +
                                                std::to_string(planner_.config().max_poses) + " poses");
  }
  const std::vector<Eigen::Vector2d> cusps = find_cusps(r.poses, &r.length_m);
  r.cusps = static_cast<int>(cusps.size());
  r.metrics.row_share = r.length_m > 0.0 ? r.metrics.row_length_m / r.length_m : 0.0;
  const auto [tightest, where] = tightest_turn(r.poses);
  r.metrics.min_turn_radius_m = tightest;
  if (radius_ > 0.0 && tightest < 0.95 * radius_) {
    r.warnings.push_back("the route turns at a radius of " + format_m(tightest) + " m at " +
                         format_point(where) + ", tighter than " + format_m(radius_) +
                         " m (a bend of the map's corridor line, or the way from the start or to "
                         "the goal)");
  }
  finish_ok("agronav cover", r.length_m, &r);
  r.message += "; " + std::to_string(order.size()) + " corridors, " +
               std::to_string(r.metrics.turns) + " turns, " + format_m(100.0 * r.metrics.row_share) +
               " % in rows";
  r.times.total_ms = ms_since(t0);
  return r;
}

}  // namespace

CoverageResult Planner::cover(const Pose2D& start, const CoverageRequest& request) const {
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw_rad)) {
    throw std::invalid_argument("cover: the start pose is not finite");
  }
  if (request.goal && (!std::isfinite(request.goal->x) || !std::isfinite(request.goal->y) ||
                       !std::isfinite(request.goal->yaw_rad))) {
    throw std::invalid_argument("cover: the goal pose is not finite");
  }
  if (request.order == CoverageOrder::kSkip && (request.skip < 1 || request.skip > 100)) {
    throw std::invalid_argument("cover: skip must lie in [1, 100]");
  }
  if (request.order == CoverageOrder::kGiven && request.corridors.empty()) {
    throw std::invalid_argument("cover: the given order needs the corridors listed");
  }
  if (!std::isfinite(request.min_turning_radius_m)) {
    throw std::invalid_argument("cover: min_turning_radius_m is not finite");
  }
  if (request.exact_max_corridors < 0) {
    throw std::invalid_argument("cover: exact_max_corridors must be >= 0");
  }
  if (map().graph.corridors.empty()) throw std::invalid_argument("cover: the map has no corridor");
  CoverageBuilder builder(*this, request);
  return builder.run(start);
}

}  // namespace agronav
