// SPDX-License-Identifier: Apache-2.0
// Grid A* (NavFn cost model) and Lazy Theta* (nav2_theta_star_planner semantics) on flat arrays
// with a binary heap. Scratch buffers are per thread and reused across calls; a generation stamp
// marks which entries belong to the current search, so nothing is cleared between queries.
#include "agronav/core/grid_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "agronav/core/util.hpp"

namespace agronav {
namespace {

/// x² (std::hypot is exact against overflow but several times slower; grid distances do not
/// overflow).
constexpr double sq(double v) { return v * v; }

constexpr double kSqrt2 = 1.4142135623730951;
constexpr std::array<int, 8> kDc = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr std::array<int, 8> kDr = {0, 0, 1, -1, 1, -1, 1, -1};

struct HeapItem {
  double f;
  std::int32_t idx;
  bool operator>(const HeapItem& o) const { return f > o.f; }
};

/// Per-thread search state over a window; entries are valid only where stamp == generation.
struct Scratch {
  std::vector<double> g;
  std::vector<std::int32_t> parent;
  std::vector<std::uint32_t> seen;    // == generation: g and parent valid
  std::vector<std::uint32_t> closed;  // == generation: expanded
  detail::MinHeap<HeapItem> heap;
  std::uint32_t generation = 0;

  void begin(std::size_t n) {
    if (seen.size() < n) {
      g.resize(n);
      parent.resize(n);
      seen.resize(n, 0);
      closed.resize(n, 0);
    }
    if (++generation == 0) {  // wrapped: clear once every 2^32 searches
      std::fill(seen.begin(), seen.end(), 0);
      std::fill(closed.begin(), closed.end(), 0);
      generation = 1;
    }
    heap.clear();
  }
  void push(double f, std::int32_t i) { heap.push({f, i}); }
  HeapItem pop() { return heap.pop(); }
};

// Not inlined: inlined, gcc re-derives the thread-local address (a __tls_get_addr call in a
// shared library) at many of its uses instead of keeping the reference.
[[gnu::noinline]] Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

/// Window geometry: local index ↔ (col, row).
struct Win {
  int c0, r0, w, h;
  int full_width;
  std::int32_t local(int c, int r) const { return (r - r0) * w + (c - c0); }
  int col(std::int32_t i) const { return c0 + i % w; }
  int row(std::int32_t i) const { return r0 + i / w; }
  bool inside(int c, int r) const { return c >= c0 && r >= r0 && c < c0 + w && r < r0 + h; }
  std::size_t global(int c, int r) const { return static_cast<std::size_t>(r) * full_width + c; }
};

Win make_win(const CostMap& cost, const CellWindow& window, const Eigen::Vector2i& start,
             const Eigen::Vector2i& goal, const char* who) {
  const GridGeometry& g = cost.geometry;
  if (g.width <= 0 || g.height <= 0 || cost.data.size() != g.size()) {
    throw std::invalid_argument(std::string(who) + ": cost map is empty or inconsistent");
  }
  CellWindow w = window;
  w.col_min = std::max(w.col_min, 0);
  w.row_min = std::max(w.row_min, 0);
  w.col_max = std::min(w.col_max, g.width - 1);
  w.row_max = std::min(w.row_max, g.height - 1);
  if (w.col_max < w.col_min || w.row_max < w.row_min) {
    throw std::invalid_argument(std::string(who) + ": window is empty");
  }
  Win win{w.col_min, w.row_min, w.col_max - w.col_min + 1, w.row_max - w.row_min + 1, g.width};
  // Cells of the window are indexed by int32 (scratch arrays, heap entries, parents).
  if (static_cast<long long>(win.w) * win.h > std::numeric_limits<std::int32_t>::max()) {
    throw std::invalid_argument(std::string(who) + ": search window of " + std::to_string(win.w) +
                                " x " + std::to_string(win.h) +
                                " cells is larger than 2^31 - 1 cells");
  }
  auto check = [&](const Eigen::Vector2i& p, const char* name) {
    if (!g.in_bounds(p.x(), p.y()) || !win.inside(p.x(), p.y())) {
      throw std::invalid_argument(std::string(who) + ": " + name + " cell (" +
                                  std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                                  ") lies outside the grid or the search window");
    }
  };
  check(start, "start");
  check(goal, "goal");
  return win;
}

CellPath trace(const Scratch& s, const Win& win, std::int32_t goal) {
  CellPath path;
  for (std::int32_t i = goal; i >= 0; i = s.parent[i]) path.emplace_back(win.col(i), win.row(i));
  std::reverse(path.begin(), path.end());
  return path;
}

/// NavFn cell cost normalised by COST_NEUTRAL, or −1 for a blocked cell.
std::array<double, 256> navfn_table(const ObstacleModel& config) {
  std::array<double, 256> t{};
  for (int c = 0; c < 256; ++c) {
    if (c == cost::kUnknown) {
      t[c] = config.allow_unknown ? 253.0 / 50.0 : -1.0;
    } else if (c >= config.lethal_from || c >= cost::kInscribed) {
      t[c] = -1.0;
    } else {
      const int v = std::min(static_cast<int>(50 + 0.8 * c), 253);
      t[c] = v / 50.0;
    }
  }
  return t;
}

/// Theta* traversal cost per entered cell, or −1 for a blocked cell.
std::array<double, 256> theta_table(const ThetaStarConfig& config, const ObstacleModel& obstacles) {
  std::array<double, 256> t{};
  for (int c = 0; c < 256; ++c) {
    double v;
    if (c == cost::kUnknown) {
      v = obstacles.allow_unknown ? 253.0 : -1.0;
    } else if (c >= obstacles.lethal_from || c >= cost::kInscribed) {
      v = -1.0;
    } else {
      v = c;
    }
    t[c] = v < 0.0 ? -1.0 : config.w_traversal_cost * (v / 252.0) * (v / 252.0);
  }
  return t;
}

double octile(int dc, int dr) {
  const int a = std::abs(dc), b = std::abs(dr);
  return std::max(a, b) + (kSqrt2 - 1.0) * std::min(a, b);
}

/// This thread's scratch, set up for a search over the window from local cell `is` with
/// heuristic value h0 there.
Scratch& begin_search(const Win& win, std::int32_t is, double h0) {
  Scratch& s = scratch();
  s.begin(static_cast<std::size_t>(win.w) * win.h);
  s.g[is] = 0.0;
  s.parent[is] = -1;
  s.seen[is] = s.generation;
  s.push(h0, is);
  return s;
}

/// Relaxes the 8 neighbours of the expanded cell u: a diagonal step only where both orthogonal
/// neighbours are passable; step(col, row, diagonal) is the cost of entering a cell and
/// heuristic(col, row) its estimate to the goal.
template <typename Passable, typename Step, typename Heuristic>
void relax_neighbours(Scratch& s, const Win& win, std::int32_t u, Passable&& passable, Step&& step,
                      Heuristic&& heuristic) {
  const std::uint32_t gen = s.generation;
  const int uc = win.col(u), ur = win.row(u);
  const double gu = s.g[u];
  for (int k = 0; k < 8; ++k) {
    const int nc = uc + kDc[k], nr = ur + kDr[k];
    if (!passable(nc, nr)) continue;
    const bool diagonal = k >= 4;
    if (diagonal && (!passable(nc, ur) || !passable(uc, nr))) continue;
    const std::int32_t v = win.local(nc, nr);
    if (s.closed[v] == gen) continue;
    const double gv = gu + step(nc, nr, diagonal);
    if (s.seen[v] != gen || gv < s.g[v]) {
      s.seen[v] = gen;
      s.g[v] = gv;
      s.parent[v] = u;
      s.push(gv + heuristic(nc, nr), v);
    }
  }
}

}  // namespace

CellWindow full_window(const GridGeometry& g) { return {0, 0, g.width - 1, g.height - 1}; }

CellWindow window_around(const GridGeometry& g, const Eigen::Vector2i& a, const Eigen::Vector2i& b,
                         int margin_cells) {
  CellWindow w;
  w.col_min = std::max(0, std::min(a.x(), b.x()) - margin_cells);
  w.row_min = std::max(0, std::min(a.y(), b.y()) - margin_cells);
  w.col_max = std::min(g.width - 1, std::max(a.x(), b.x()) + margin_cells);
  w.row_max = std::min(g.height - 1, std::max(a.y(), b.y()) + margin_cells);
  return w;
}

double astar_step_cost(std::uint8_t c, bool diagonal, const ObstacleModel& config) {
  const double v = navfn_table(config)[c];
  if (v < 0.0) return -1.0;
  return (diagonal ? kSqrt2 : 1.0) * v;
}

double astar_path_cost(const CostMap& cost, const CellPath& path,
                       const ObstacleModel& config) {
  const auto table = navfn_table(config);
  double total = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2i d = path[i] - path[i - 1];
    if (std::abs(d.x()) > 1 || std::abs(d.y()) > 1 || (d.x() == 0 && d.y() == 0)) {
      throw std::invalid_argument("astar_path_cost: path cells " + std::to_string(i - 1) + " and " +
                                  std::to_string(i) + " are not 8-neighbours");
    }
    const double v = table[cost.at(path[i].x(), path[i].y())];
    if (v < 0.0) return std::numeric_limits<double>::infinity();
    total += (d.x() != 0 && d.y() != 0 ? kSqrt2 : 1.0) * v;
  }
  return total;
}

std::optional<CellPath> astar(const CostMap& cost, const Eigen::Vector2i& start,
                              const Eigen::Vector2i& goal, const ObstacleModel& config) {
  return astar(cost, start, goal, config, full_window(cost.geometry));
}

std::optional<CellPath> astar(const CostMap& cost, const Eigen::Vector2i& start,
                              const Eigen::Vector2i& goal, const ObstacleModel& config,
                              const CellWindow& window, SearchBudget* budget) {
  const Win win = make_win(cost, window, start, goal, "astar");
  const auto table = navfn_table(config);
  const std::uint8_t* data = cost.data.data();
  if (table[data[win.global(goal.x(), goal.y())]] < 0.0) return std::nullopt;

  const std::int32_t is = win.local(start.x(), start.y());
  const std::int32_t ig = win.local(goal.x(), goal.y());
  Scratch& s = begin_search(win, is, octile(start.x() - goal.x(), start.y() - goal.y()));
  const std::uint32_t gen = s.generation;

  auto passable = [&](int c, int r) {
    return win.inside(c, r) && table[data[win.global(c, r)]] >= 0.0;
  };
  auto step = [&](int c, int r, bool diagonal) {
    return (diagonal ? kSqrt2 : 1.0) * table[data[win.global(c, r)]];
  };
  auto heuristic = [&](int c, int r) { return octile(c - goal.x(), r - goal.y()); };
  while (!s.heap.empty()) {
    const HeapItem top = s.pop();
    const std::int32_t u = top.idx;
    if (s.closed[u] == gen) continue;
    s.closed[u] = gen;
    if (u == ig) return trace(s, win, ig);
    if (budget && !budget->spend()) return std::nullopt;
    relax_neighbours(s, win, u, passable, step, heuristic);
  }
  return std::nullopt;
}

std::optional<CellPath> theta_star(const CostMap& cost, const Eigen::Vector2i& start,
                                   const Eigen::Vector2i& goal, const ThetaStarConfig& config,
                                   const ObstacleModel& obstacles) {
  return theta_star(cost, start, goal, config, obstacles, full_window(cost.geometry));
}

std::optional<CellPath> theta_star(const CostMap& cost, const Eigen::Vector2i& start,
                                   const Eigen::Vector2i& goal, const ThetaStarConfig& config,
                                   const ObstacleModel& obstacles, const CellWindow& window,
                                   SearchBudget* budget) {
  if (!(config.w_euc_cost >= 0.0) || !(config.w_traversal_cost >= 0.0)) {
    throw std::invalid_argument("theta_star: w_euc_cost and w_traversal_cost must be >= 0");
  }
  const Win win = make_win(cost, window, start, goal, "theta_star");
  const auto table = theta_table(config, obstacles);
  const std::uint8_t* data = cost.data.data();
  if (table[data[win.global(goal.x(), goal.y())]] < 0.0) return std::nullopt;
  const double w_euc = config.w_euc_cost;
  const double w_h = std::min(config.w_euc_cost, 1.0);

  auto passable = [&](int c, int r) {
    return win.inside(c, r) && table[data[win.global(c, r)]] >= 0.0;
  };
  // Line of sight between two cell centres: an exact supercover walk (a corner crossing checks
  // both orthogonal cells). Returns false on an obstacle; adds the traversal cost of every cell
  // it enters to *los_cost.
  auto line_of_sight = [&](int x0, int y0, int x1, int y1, double* los_cost) {
    const int nx = std::abs(x1 - x0), ny = std::abs(y1 - y0);
    const int sx = x1 > x0 ? 1 : -1, sy = y1 > y0 ? 1 : -1;
    int cx = x0, cy = y0;
    double acc = 0.0;
    for (int ix = 0, iy = 0; ix < nx || iy < ny;) {
      const long long decision = (1LL + 2LL * ix) * ny - (1LL + 2LL * iy) * nx;
      if (decision == 0) {
        if (!passable(cx + sx, cy) || !passable(cx, cy + sy)) return false;
        cx += sx;
        cy += sy;
        ++ix;
        ++iy;
      } else if (decision < 0) {
        cx += sx;
        ++ix;
      } else {
        cy += sy;
        ++iy;
      }
      if (!passable(cx, cy)) return false;
      acc += table[data[win.global(cx, cy)]];
    }
    *los_cost = acc;
    return true;
  };

  const std::int32_t is = win.local(start.x(), start.y());
  const std::int32_t ig = win.local(goal.x(), goal.y());
  Scratch& s =
      begin_search(win, is, w_h * std::sqrt(sq(start.x() - goal.x()) + sq(start.y() - goal.y())));
  const std::uint32_t gen = s.generation;
  auto step = [&](int c, int r, bool diagonal) {
    return w_euc * (diagonal ? kSqrt2 : 1.0) + table[data[win.global(c, r)]];
  };
  auto heuristic = [&](int c, int r) {
    return w_h * std::sqrt(sq(c - goal.x()) + sq(r - goal.y()));
  };

  while (!s.heap.empty()) {
    const HeapItem top = s.pop();
    const std::int32_t u = top.idx;
    if (s.closed[u] == gen) continue;
    s.closed[u] = gen;
    if (budget && !budget->spend()) return std::nullopt;
    const int uc = win.col(u), ur = win.row(u);
    // Lazy Theta*'s parent shortcut (Nav2's resetParent): try the grandparent.
    const std::int32_t p = s.parent[u];
    if (p >= 0 && s.parent[p] >= 0) {
      const std::int32_t pp = s.parent[p];
      const int pc = win.col(pp), pr = win.row(pp);
      double los = 0.0;
      if (line_of_sight(pc, pr, uc, ur, &los)) {
        const double g_alt = s.g[pp] + w_euc * std::sqrt(sq(uc - pc) + sq(ur - pr)) + los;
        if (g_alt < s.g[u]) {
          s.g[u] = g_alt;
          s.parent[u] = pp;
        }
      }
    }
    if (u == ig) return trace(s, win, ig);
    relax_neighbours(s, win, u, passable, step, heuristic);
  }
  return std::nullopt;
}

std::vector<Eigen::Vector2i> segment_cells(const GridGeometry& g, const Eigen::Vector2d& a,
                                           const Eigen::Vector2d& b) {
  std::vector<Eigen::Vector2i> cells;
  for_each_segment_cell(g, a, b, [&](int c, int r) {
    cells.emplace_back(c, r);
    return true;
  });
  return cells;
}

bool segment_is_free(const CostMap& cost, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const ObstacleModel& obstacles) {
  const GridGeometry& g = cost.geometry;
  // An end point outside the grid (or not finite) touches a cell outside it.
  if (!g.world_to_cell(a.x(), a.y()) || !g.world_to_cell(b.x(), b.y())) return false;
  return for_each_segment_cell(g, a, b, [&](int c, int r) {
    if (!g.in_bounds(c, r)) return false;
    return !obstacles.blocks(cost.at(c, r));
  });
}

}  // namespace agronav
