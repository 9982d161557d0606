// SPDX-License-Identifier: Apache-2.0
// DEV ONLY (not committed): minimal Theta* for local testing until the planner stage lands.
#include "agronav/grid_search.hpp"
#include <cmath>
#include <limits>
#include <queue>
#include <algorithm>
namespace agronav {
namespace {
bool blocked(const CostMap& c, int x, int y, std::uint8_t lethal) {
  return !c.geometry.in_bounds(x, y) || c.at(x, y) >= lethal;
}
bool los(const CostMap& c, Eigen::Vector2i a, Eigen::Vector2i b, std::uint8_t lethal) {
  int n = std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
  for (int i = 0; i <= n; ++i) {
    double t = n ? double(i) / n : 0;
    int x = int(std::lround(a.x() + t * (b.x() - a.x()))), y = int(std::lround(a.y() + t * (b.y() - a.y())));
    if (blocked(c, x, y, lethal)) return false;
  }
  return true;
}
}  // namespace
std::optional<CellPath> theta_star(const CostMap& c, const Eigen::Vector2i& s, const Eigen::Vector2i& g,
                                   const ThetaStarConfig& cfg) {
  const int W = c.geometry.width, H = c.geometry.height;
  auto id = [&](int x, int y) { return y * W + x; };
  std::vector<double> gs(size_t(W) * H, std::numeric_limits<double>::infinity());
  std::vector<int> par(size_t(W) * H, -1);
  using Q = std::pair<double, int>;
  std::priority_queue<Q, std::vector<Q>, std::greater<Q>> open;
  auto h = [&](int x, int y) { return std::hypot(x - g.x(), y - g.y()); };
  int si = id(s.x(), s.y()), gi = id(g.x(), g.y());
  gs[si] = 0; par[si] = si; open.push({h(s.x(), s.y()), si});
  std::vector<char> closed(size_t(W) * H, 0);
  while (!open.empty()) {
    int u = open.top().second; open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == gi) break;
    int ux = u % W, uy = u / W;
    for (int dy = -1; dy <= 1; ++dy) for (int dx = -1; dx <= 1; ++dx) {
      if (!dx && !dy) continue;
      int vx = ux + dx, vy = uy + dy;
      if (blocked(c, vx, vy, cfg.lethal_from)) continue;
      int v = id(vx, vy);
      if (closed[v]) continue;
      double tc = double(c.at(vx, vy)) / 252.0;
      double step = cfg.w_traversal_cost * tc * tc;
      int p = par[u];
      int px = p % W, py = p / W;
      double cand; int cp;
      if (los(c, {px, py}, {vx, vy}, cfg.lethal_from)) { cand = gs[p] + cfg.w_euc_cost * std::hypot(vx - px, vy - py) + step; cp = p; }
      else { cand = gs[u] + cfg.w_euc_cost * std::hypot(dx, dy) + step; cp = u; }
      if (cand < gs[v]) { gs[v] = cand; par[v] = cp; open.push({cand + h(vx, vy), v}); }
    }
  }
  if (par[gi] < 0) return std::nullopt;
  CellPath out;
  for (int v = gi;; v = par[v]) { out.emplace_back(v % W, v / W); if (v == si) break; }
  std::reverse(out.begin(), out.end());
  return out;
}
std::optional<CellPath> astar(const CostMap& c, const Eigen::Vector2i& s, const Eigen::Vector2i& g, const AStarConfig&) {
  return theta_star(c, s, g, {});
}
}  // namespace agronav
