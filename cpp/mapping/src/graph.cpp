// SPDX-License-Identifier: Apache-2.0
// The topological graph of an orchard (the paper's Algorithm 1, Sec. III-C): corridors between
// adjacent tree rows, nodes along their centerlines, headland connectors, bisection to L_max.
#include "agronav/mapping/graph.hpp"
#include "agronav/core/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace agronav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


/// A polyline with arc-length parametrisation, extended straight beyond both ends.
class Path {
 public:
  explicit Path(Polyline2D pts) : pts_(std::move(pts)), cum_(pts_.size(), 0.0) {
    for (std::size_t k = 1; k < pts_.size(); ++k)
      cum_[k] = cum_[k - 1] + (pts_[k] - pts_[k - 1]).norm();
    for (std::size_t k = 0; k + 1 < pts_.size(); ++k) {
      const double l = cum_[k + 1] - cum_[k];
      seg_t_.push_back(l > 0 ? Eigen::Vector2d((pts_[k + 1] - pts_[k]) / l)
                             : Eigen::Vector2d::Zero());
      seg_lo_.push_back(pts_[k].cwiseMin(pts_[k + 1]));
      seg_hi_.push_back(pts_[k].cwiseMax(pts_[k + 1]));
    }
  }
  double length() const { return cum_.back(); }
  const Polyline2D& points() const { return pts_; }

  Eigen::Vector2d tangent(std::size_t seg) const {
    return (pts_[seg + 1] - pts_[seg]).normalized();
  }
  Eigen::Vector2d start_tangent() const { return tangent(0); }
  Eigen::Vector2d end_tangent() const { return tangent(pts_.size() - 2); }

  /// The point at arc length s; beyond [0, length] the end segments continue straight.
  Eigen::Vector2d at(double s) const {
    if (s <= 0.0) return pts_.front() + s * start_tangent();
    if (s >= length()) return pts_.back() + (s - length()) * end_tangent();
    const auto it = std::upper_bound(cum_.begin(), cum_.end(), s);
    const std::size_t k = static_cast<std::size_t>(it - cum_.begin()) - 1;
    const double seg = cum_[k + 1] - cum_[k];
    const double t = seg > 0 ? (s - cum_[k]) / seg : 0.0;
    return pts_[k] + t * (pts_[k + 1] - pts_[k]);
  }
  Eigen::Vector2d tangent_at(double s) const {
    if (s <= 0.0) return start_tangent();
    if (s >= length()) return end_tangent();
    const auto it = std::upper_bound(cum_.begin(), cum_.end(), s);
    return tangent(std::min(static_cast<std::size_t>(it - cum_.begin()) - 1, pts_.size() - 2));
  }

  struct Projection {
    double s = 0.0;         ///< arc length of the foot (extended beyond the ends)
    double dist = kInf;     ///< distance to the (extended) polyline
    double lateral = 0.0;   ///< signed distance, > 0 on the left of the direction of travel
    bool interior = false;  ///< the foot lies strictly between the two ends
    Eigen::Vector2d foot = Eigen::Vector2d::Zero();
  };

  Projection project(const Eigen::Vector2d& p) const {
    Projection best;
    const std::size_t nseg = seg_t_.size();
    for (std::size_t k = 0; k < nseg; ++k) {
      const double l = cum_[k + 1] - cum_[k];
      if (l <= 0.0) continue;
      const bool first = k == 0, last = k + 1 == nseg;
      if (!first && !last) {  // a segment whose box is farther than the best so far cannot win
        const Eigen::Vector2d d = (seg_lo_[k] - p).cwiseMax(p - seg_hi_[k]).cwiseMax(0.0);
        if (d.squaredNorm() >= best.dist * best.dist) continue;
      }
      const Eigen::Vector2d& a = pts_[k];
      const Eigen::Vector2d& t = seg_t_[k];
      double u = (p - a).dot(t);
      if (!(first && u < 0.0) && !(last && u > l)) u = std::clamp(u, 0.0, l);
      const Eigen::Vector2d foot = a + u * t;
      const double dd = (p - foot).norm();
      if (dd < best.dist) {
        best.dist = dd;
        best.s = cum_[k] + u;
        best.lateral = cross2(t, p - foot);
        best.foot = foot;
        best.interior = best.s > 1e-9 && best.s < length() - 1e-9;
      }
    }
    return best;
  }

 private:
  Polyline2D pts_;
  std::vector<double> cum_;
  std::vector<Eigen::Vector2d> seg_t_, seg_lo_, seg_hi_;
};

/// Points along a polyline every `step` metres, its vertices included.
std::vector<Eigen::Vector2d> sample(const Polyline2D& line, double step) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Eigen::Vector2d a = line[k], b = line[k + 1];
    const int m = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int i = 0; i < m; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / m));
  }
  out.push_back(line.back());
  return out;
}

double median(std::vector<double> v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
}

struct RowInfo {
  Path path;
  Eigen::Vector2d u;
  std::vector<Eigen::Vector2d> samples;
  Eigen::Vector2d lo, hi;               // bounding box
  std::vector<Eigen::Vector2d> coarse;  // a dozen of the samples, for quick rejection
};

/// Cheap test: some coarse sample of one row lies beside the other within `dmax`.
bool maybe_beside(const RowInfo& a, const RowInfo& b, double dmax) {
  for (const auto& p : b.coarse) {
    const auto pr = a.path.project(p);
    if (pr.interior && pr.dist <= dmax) return true;
  }
  for (const auto& p : a.coarse) {
    const auto pr = b.path.project(p);
    if (pr.interior && pr.dist <= dmax) return true;
  }
  return false;
}

/// How row j lies beside row i: over their overlap, the separation and the side.
struct Relation {
  bool ok = false;
  double separation = 0.0;  // median perpendicular distance [m]
  int side = 0;             // side of j seen from i: +1 left of u_i, −1 right
};

constexpr double kSampleStep = 0.5;  // [m]

Relation relate(const RowInfo& ri, const RowInfo& rj) {
  std::vector<double> ij, ji;
  for (const auto& p : rj.samples) {
    const auto pr = ri.path.project(p);
    if (pr.interior) ij.push_back(pr.lateral);
  }
  for (const auto& p : ri.samples) {
    const auto pr = rj.path.project(p);
    if (pr.interior) ji.push_back(pr.lateral);
  }
  Relation rel;
  const double overlap = 0.5 * (ij.size() + ji.size()) * kSampleStep;
  if (ij.size() + ji.size() < 4 || overlap < 1.0) return rel;
  std::vector<double> all;
  for (double v : ij) all.push_back(std::abs(v));
  for (double v : ji) all.push_back(std::abs(v));
  rel.separation = median(all);
  if (!ij.empty()) {
    rel.side = median(ij) > 0 ? 1 : -1;
  } else {
    const int side_i_from_j = median(ji) > 0 ? 1 : -1;
    rel.side = -side_i_from_j * (ri.u.dot(rj.u) >= 0 ? 1 : -1);
  }
  rel.ok = true;
  return rel;
}

bool boxes_near(const RowInfo& a, const RowInfo& b, double d) {
  return a.lo.x() - d <= b.hi.x() && b.lo.x() - d <= a.hi.x() && a.lo.y() - d <= b.hi.y() &&
         b.lo.y() - d <= a.hi.y();
}

/// True when the box of segment p0–p1 meets the row's box (a cheap pre-test for intersection).
bool box_overlaps(const RowInfo& r, const Eigen::Vector2d& p0, const Eigen::Vector2d& p1) {
  const Eigen::Vector2d lo = p0.cwiseMin(p1), hi = p0.cwiseMax(p1);
  return lo.x() <= r.hi.x() && r.lo.x() <= hi.x() && lo.y() <= r.hi.y() && r.lo.y() <= hi.y();
}

/// True when some row other than i and j, about parallel to i (|cos| ≥ cos_max), runs between
/// them over their common stretch. Rows across the pair (headland lines) do not block it.
bool blocked(const std::vector<RowInfo>& rows, int i, int j, const Relation& rel, double cos_max) {
  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    if (k == i || k == j || std::abs(rows[k].u.dot(rows[i].u)) < cos_max) continue;
    if (!boxes_near(rows[k], rows[i], rel.separation) ||
        !boxes_near(rows[k], rows[j], rel.separation)) {
      continue;
    }
    int between = 0;
    for (const auto& p : rows[k].samples) {
      const auto pi = rows[i].path.project(p);
      if (!pi.interior) continue;
      const double lat = pi.lateral * rel.side;
      if (lat <= 0.15 * rel.separation || lat >= 0.85 * rel.separation) continue;
      if (!rows[j].path.project(p).interior) continue;
      if (++between >= 2) return true;
    }
  }
  return false;
}

struct CorridorBuild {
  Corridor corridor;
  Path center{Polyline2D{Eigen::Vector2d::Zero(), Eigen::Vector2d::UnitX()}};
  Eigen::Vector2d u;           // the paper's direction u_i
  double s_lo = 0.0;           // farthest row start along the extended centerline
  double s_hi = 0.0;           // farthest row end
  std::vector<double> node_s;  // arc positions of the (pre-bisection) nodes
  std::vector<int> node_ids;   // their graph indices
};

/// Midway between two rows over their overlap: midpoints of every sample and its foot on the
/// other row, ordered along row a.
Polyline2D centerline_of(const RowInfo& a, const RowInfo& b) {
  std::vector<std::pair<double, Eigen::Vector2d>> mids;
  for (const auto& p : a.samples) {
    const auto pr = b.path.project(p);
    if (pr.interior) mids.push_back({0.0, 0.5 * (p + pr.foot)});
  }
  for (const auto& p : b.samples) {
    const auto pr = a.path.project(p);
    if (pr.interior) mids.push_back({0.0, 0.5 * (p + pr.foot)});
  }
  for (auto& m : mids) m.first = a.path.project(m.second).s;
  std::sort(mids.begin(), mids.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  Polyline2D pts;
  for (const auto& m : mids) {
    if (pts.empty() || (m.second - pts.back()).norm() > 1e-6) pts.push_back(m.second);
  }
  return simplify_polyline(pts, 0.005);
}

void validate(const std::vector<TreeRow>& rows, const GraphConfig& c) {
  const std::string stage = "build_graph: ";
  if (!(c.max_angle_deg > 0.0 && c.max_angle_deg <= 90.0)) {
    throw std::invalid_argument(stage + "max_angle_deg must lie in (0, 90]");
  }
  if (!(c.min_separation_m >= 0.0 && c.max_separation_m > c.min_separation_m)) {
    throw std::invalid_argument(stage + "need 0 <= min_separation_m < max_separation_m");
  }
  if (!(c.max_spacing_ratio >= 1.0)) {
    throw std::invalid_argument(stage + "max_spacing_ratio must be >= 1");
  }
  if (!(c.d_node_m > 0.0)) throw std::invalid_argument(stage + "d_node_m must be positive");
  if (!(c.omega_margin_m >= 0.0))
    throw std::invalid_argument(stage + "omega_margin_m must be >= 0");
  if (!(c.tau_row_m >= 0.0))
    throw std::invalid_argument(stage + "tau_row_m must be >= 0 (0 derives it)");
  if (!(c.l_max_m > 0.0)) throw std::invalid_argument(stage + "l_max_m must be positive");
  if (!c.driving_region.empty() && c.driving_region.size() < 3) {
    throw std::invalid_argument(stage + "driving_region needs at least 3 vertices");
  }
  for (const auto& p : c.driving_region) {
    if (!p.allFinite())
      throw std::invalid_argument(stage + "driving_region has a non-finite vertex");
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& l = rows[r].line;
    if (l.size() < 2) {
      throw std::invalid_argument(stage + "tree row " + std::to_string(r) +
                                  " has fewer than 2 points");
    }
    for (const auto& p : l) {
      if (!p.allFinite()) {
        throw std::invalid_argument(stage + "tree row " + std::to_string(r) +
                                    " has a non-finite point");
      }
    }
    if (polyline_length(l) <= 1e-6 || (l.back() - l.front()).norm() <= 1e-6) {
      throw std::invalid_argument(stage + "tree row " + std::to_string(r) + " has zero length");
    }
  }
}

}  // namespace

std::vector<std::vector<int>> TopoGraph::components() const {
  const int n = static_cast<int>(nodes.size());
  std::vector<std::vector<int>> adj(n);
  for (const auto& e : edges) {
    if (e.a < 0 || e.b < 0 || e.a >= n || e.b >= n) continue;
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  std::vector<char> seen(n, 0);
  std::vector<std::vector<int>> out;
  for (int s = 0; s < n; ++s) {
    if (seen[s]) continue;
    std::vector<int> comp{s};
    seen[s] = 1;
    for (std::size_t k = 0; k < comp.size(); ++k) {
      for (int v : adj[comp[k]]) {
        if (!seen[v]) {
          seen[v] = 1;
          comp.push_back(v);
        }
      }
    }
    std::sort(comp.begin(), comp.end());
    out.push_back(std::move(comp));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

namespace {

/// The steps of build_graph over one set of rows (see graph.hpp for the method).
class GraphBuilder {
 public:
  GraphBuilder(const std::vector<TreeRow>& rows, const GraphConfig& config)
      : rows_(rows),
        c_(config),
        nr_(static_cast<int>(rows.size())),
        cos_max_(std::cos(config.max_angle_deg * kPi / 180.0)),
        reach_sep_(2.0 * config.max_separation_m) {
    info_.reserve(rows.size());
    for (const auto& r : rows) info_.push_back(row_info(r));
  }

  std::set<std::pair<int, int>> pair_rows();
  std::vector<CorridorBuild> corridors(const std::set<std::pair<int, int>>& pairs);
  TopoGraph graph(std::vector<CorridorBuild> cbs);

 private:
  struct Cand {
    int j;
    Relation rel;
  };

  static RowInfo row_info(const TreeRow& r);
  Relation related(int i, int j);
  std::vector<std::vector<Cand>> candidates();
  std::optional<CorridorBuild> corridor(int a, int b);
  bool centerline_clear(const CorridorBuild& cb, double s_from, double s_to) const;
  void place_nodes(CorridorBuild* cb) const;
  void longitudinal_edges(std::vector<CorridorBuild>* cbs, TopoGraph* g) const;
  double adjacency_spacing(const Corridor& A, const Corridor& B);
  void lateral_edges(const std::vector<CorridorBuild>& cbs, TopoGraph* g);
  int pieces_for(double len) const {
    int p = 1;
    while (len / p > c_.l_max_m) p *= 2;
    return p;
  }
  static int add_node(TopoGraph* g, const Eigen::Vector2d& p, int corridor) {
    g->nodes.push_back(p);
    g->node_corridor.push_back(corridor);
    return static_cast<int>(g->nodes.size()) - 1;
  }

  const std::vector<TreeRow>& rows_;
  const GraphConfig& c_;
  const int nr_;
  const double cos_max_;
  const double reach_sep_;  // rows this far apart may face each other across a lane [m]
  std::set<std::pair<int, int>> corridor_rows_;  // the row pairs that are corridors (min, max)
  std::vector<RowInfo> info_;
  std::map<std::pair<int, int>, Relation> relations_;  // computed once per ordered pair
};

RowInfo GraphBuilder::row_info(const TreeRow& r) {
  RowInfo ri{Path(r.line),   row_direction(r), sample(r.line, kSampleStep),
             r.line.front(), r.line.front(),   {}};
  for (const auto& p : r.line) {
    ri.lo = ri.lo.cwiseMin(p);
    ri.hi = ri.hi.cwiseMax(p);
  }
  const std::size_t ns = ri.samples.size();
  for (std::size_t k = 0; k < 12; ++k)
    ri.coarse.push_back(ri.samples[std::min(ns - 1, k * ns / 11)]);
  return ri;
}

Relation GraphBuilder::related(int i, int j) {
  const auto key = std::make_pair(i, j);
  const auto it = relations_.find(key);
  if (it != relations_.end()) return it->second;
  Relation rel;
  if (std::abs(info_[i].u.dot(info_[j].u)) >= cos_max_ &&
      boxes_near(info_[i], info_[j], reach_sep_) &&
      maybe_beside(info_[i], info_[j], reach_sep_ + 1.0)) {
    rel = relate(info_[i], info_[j]);
  }
  relations_[key] = rel;
  return rel;
}

/// Per row, the rows beside it (parallel, overlapping) within the absolute separation bounds.
std::vector<std::vector<GraphBuilder::Cand>> GraphBuilder::candidates() {
  std::vector<std::vector<Cand>> cands(nr_);
  for (int i = 0; i < nr_; ++i) {
    for (int j = 0; j < nr_; ++j) {
      if (i == j) continue;
      const Relation rel = related(i, j);
      if (!rel.ok || rel.separation < c_.min_separation_m ||
          rel.separation > c_.max_separation_m) {
        continue;
      }
      cands[i].push_back({j, rel});
    }
  }
  return cands;
}

/// Step 1, GroupAdjacentLines: each row pairs with its nearest neighbour on each side; a pair
/// whose separation exceeds max_spacing_ratio times the nearer spacing of either of its rows is
/// a lane between blocks (or a missing row), not a corridor. The spacing comes from the rows.
std::set<std::pair<int, int>> GraphBuilder::pair_rows() {
  const auto cands = candidates();
  auto nearest = [&](int i, int side) {
    int best = -1;
    double d = kInf;
    for (const auto& c : cands[i]) {
      if (c.rel.side == side && c.rel.separation < d) {
        d = c.rel.separation;
        best = c.j;
      }
    }
    return best;
  };
  // The spacing of each row: its nearest unblocked neighbour on either side.
  std::vector<double> own(nr_, kInf);
  for (int i = 0; i < nr_; ++i) {
    for (int side : {-1, 1}) {
      const int j = nearest(i, side);
      if (j < 0) continue;
      for (const auto& c : cands[i]) {
        if (c.j == j) own[i] = std::min(own[i], c.rel.separation);
      }
    }
  }
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i < nr_; ++i) {
    for (const auto& c : cands[i]) {
      const int a = std::min(i, c.j), b = std::max(i, c.j);
      if (pairs.count({a, b})) continue;
      bool nearest_either = nearest(i, c.rel.side) == c.j;
      for (const auto& back : cands[c.j]) {
        if (back.j == i && nearest(c.j, back.rel.side) == i) nearest_either = true;
      }
      if (!nearest_either) continue;
      if (c.rel.separation > c_.max_spacing_ratio * std::min(own[i], own[c.j])) continue;
      if (blocked(info_, i, c.j, c.rel, cos_max_)) continue;
      pairs.insert({a, b});
    }
  }
  return pairs;
}

/// True when the centerline between s_from and s_to crosses no tree line other than the
/// corridor's own (a headland row, a cross structure): nodes stop where it would.
bool GraphBuilder::centerline_clear(const CorridorBuild& cb, double s_from, double s_to) const {
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(s_to - s_from) / 1.0)));
  for (int q = 0; q < steps; ++q) {
    const Eigen::Vector2d p0 = cb.center.at(s_from + (s_to - s_from) * q / steps);
    const Eigen::Vector2d p1 = cb.center.at(s_from + (s_to - s_from) * (q + 1) / steps);
    for (int r = 0; r < nr_; ++r) {
      if (r == cb.corridor.row_a || r == cb.corridor.row_b || !box_overlaps(info_[r], p0, p1)) {
        continue;
      }
      if (segment_hits_polyline(p0, p1, rows_[r].line)) return false;
    }
  }
  return true;
}

/// Step 2, the nodes: s0 + k·d_node inside Ω from the seed outwards until they leave Ω, and the
/// guaranteed headland node at each end (trap b).
void GraphBuilder::place_nodes(CorridorBuild* cbp) const {
  CorridorBuild& cb = *cbp;
  const int a = cb.corridor.row_a, b = cb.corridor.row_b;
  // Ω: the user's polygon, or the row pair's box in the corridor frame grown by the margin.
  const Eigen::Vector2d n = perp(cb.u);
  double ulo = kInf, uhi = -kInf, nlo = kInf, nhi = -kInf;
  Eigen::Vector2d seed = Eigen::Vector2d::Zero();
  for (int r : {a, b}) {
    seed += 0.25 * (rows_[r].line.front() + rows_[r].line.back());
    for (const auto& p : rows_[r].line) {
      ulo = std::min(ulo, p.dot(cb.u));
      uhi = std::max(uhi, p.dot(cb.u));
      nlo = std::min(nlo, p.dot(n));
      nhi = std::max(nhi, p.dot(n));
    }
  }
  const double m = c_.omega_margin_m;
  const Polyline2D& region = c_.driving_region;
  auto in_omega = [&](const Eigen::Vector2d& p) {
    if (!region.empty()) return inside_polygon(p, region);
    const double pu = p.dot(cb.u), pn = p.dot(n);
    return pu >= ulo - m - 1e-9 && pu <= uhi + m + 1e-9 && pn >= nlo - m - 1e-9 &&
           pn <= nhi + m + 1e-9;
  };
  double reach = 2.0 * m + c_.d_node_m;  // how far beyond the row ends nodes may go
  if (!region.empty()) {
    Eigen::Vector2d plo = region.front(), phi = plo;
    for (const auto& p : region) {
      plo = plo.cwiseMin(p);
      phi = phi.cwiseMax(p);
    }
    reach = std::max(reach, (phi - plo).norm());
  }
  const double s0 = cb.center.project(seed).s;
  std::vector<double> ss;
  double reach_lo = s0, reach_hi = s0;  // the stretch reachable from the seed
  for (int dirn : {1, -1}) {
    double prev = s0;
    for (int k = dirn > 0 ? 0 : -1;; k += dirn) {
      const double s = s0 + k * c_.d_node_m;
      if (s < cb.s_lo - reach || s > cb.s_hi + reach) break;
      const bool in = in_omega(cb.center.at(s));
      if (!in && (s < cb.s_lo || s > cb.s_hi)) break;  // left Ω beyond the rows
      if (!centerline_clear(cb, prev, s)) break;
      prev = s;
      (dirn > 0 ? reach_hi : reach_lo) = s;
      if (in) ss.push_back(s);
    }
  }
  // Trap (b): omega_margin_m beyond the farther row end (the edge of the default Ω, clear of the
  // end trees' canopies), moved inwards into a user Ω.
  const double off = std::max(m, 0.05);
  for (int end : {-1, 1}) {
    const double row_end = end < 0 ? cb.s_lo : cb.s_hi;
    const double from = end < 0 ? reach_lo : reach_hi;
    for (double o = off; o > 1e-3; o -= 0.05) {
      const double s = row_end + end * o;
      if (in_omega(cb.center.at(s)) && centerline_clear(cb, from, s)) {
        ss.push_back(s);
        break;
      }
    }
  }
  std::sort(ss.begin(), ss.end());
  for (double s : ss) {
    if (cb.node_s.empty() || s - cb.node_s.back() > 0.01) cb.node_s.push_back(s);
  }
}

/// A corridor between rows a and b: its centerline, spacing, row-end span and nodes.
std::optional<CorridorBuild> GraphBuilder::corridor(int a, int b) {
  CorridorBuild cb;
  cb.corridor.row_a = a;
  cb.corridor.row_b = b;
  Polyline2D center = centerline_of(info_[a], info_[b]);
  if (center.size() < 2) return std::nullopt;
  if ((center.back() - center.front()).dot(info_[a].u) < 0)
    std::reverse(center.begin(), center.end());
  cb.center = Path(center);
  cb.corridor.centerline = center;
  cb.u = info_[a].u;
  std::vector<double> seps;
  for (const auto& p : info_[b].samples) {
    const auto pr = info_[a].path.project(p);
    if (pr.interior) seps.push_back(pr.dist);
  }
  for (const auto& p : info_[a].samples) {
    const auto pr = info_[b].path.project(p);
    if (pr.interior) seps.push_back(pr.dist);
  }
  cb.corridor.spacing_m = median(seps);
  cb.s_lo = kInf;
  cb.s_hi = -kInf;
  for (const auto& e : {rows_[a].line.front(), rows_[a].line.back(), rows_[b].line.front(),
                        rows_[b].line.back()}) {
    const double s = cb.center.project(e).s;
    cb.s_lo = std::min(cb.s_lo, s);
    cb.s_hi = std::max(cb.s_hi, s);
  }
  place_nodes(&cb);
  if (cb.node_s.empty()) return std::nullopt;
  return cb;
}

std::vector<CorridorBuild> GraphBuilder::corridors(const std::set<std::pair<int, int>>& pairs) {
  std::vector<CorridorBuild> cbs;
  for (const auto& [a, b] : pairs) {
    auto cb = corridor(a, b);
    if (cb) cbs.push_back(std::move(*cb));
  }
  return cbs;
}

/// Steps 3 + 5: longitudinal edges between consecutive nodes, bisected along the centerline.
void GraphBuilder::longitudinal_edges(std::vector<CorridorBuild>* cbs, TopoGraph* g) const {
  for (std::size_t c = 0; c < cbs->size(); ++c) {
    auto& cb = (*cbs)[c];
    std::vector<int> ordered{cb.node_ids.front()};
    for (std::size_t k = 0; k + 1 < cb.node_s.size(); ++k) {
      const double s0 = cb.node_s[k], s1 = cb.node_s[k + 1];
      const int p = pieces_for(s1 - s0);
      int prev = cb.node_ids[k];
      for (int q = 1; q <= p; ++q) {
        const int next = q == p ? cb.node_ids[k + 1]
                                : add_node(g, cb.center.at(s0 + (s1 - s0) * q / p),
                                           static_cast<int>(c));
        g->edges.push_back({prev, next, (g->nodes[next] - g->nodes[prev]).norm(), false});
        ordered.push_back(next);
        prev = next;
      }
    }
    cb.corridor.nodes = ordered;
  }
}

/// The spacing across which two corridors are adjacent, or −1: they share a row, or a row of one
/// faces a row of the other across a lane that is no corridor, with no row in between.
double GraphBuilder::adjacency_spacing(const Corridor& A, const Corridor& B) {
  if (A.row_a == B.row_a || A.row_a == B.row_b || A.row_b == B.row_a || A.row_b == B.row_b) {
    return 0.5 * (A.spacing_m + B.spacing_m);
  }
  for (int ra : {A.row_a, A.row_b}) {
    for (int rb : {B.row_a, B.row_b}) {
      // Rows that face each other across a corridor (the one between these two) are no lane.
      if (corridor_rows_.count({std::min(ra, rb), std::max(ra, rb)})) continue;
      const Relation rel = related(ra, rb);
      if (!rel.ok || rel.separation > reach_sep_) continue;
      if (blocked(info_, ra, rb, rel, cos_max_)) continue;
      // Not across one of the two corridors: the other rows lie on the far sides.
      const int oa = ra == A.row_a ? A.row_b : A.row_a, ob = rb == B.row_a ? B.row_b : B.row_a;
      const auto pa = info_[ra].path.project(info_[oa].samples[info_[oa].samples.size() / 2]);
      const auto pb = info_[ra].path.project(info_[ob].samples[info_[ob].samples.size() / 2]);
      if ((pa.lateral > 0) == (pb.lateral > 0)) continue;
      return 0.5 * A.spacing_m + rel.separation + 0.5 * B.spacing_m;
    }
  }
  return -1.0;
}

/// Step 4: lateral edges between adjacent corridors, headland nodes only (trap a): the outermost
/// node at each end of a corridor (beyond its rows' ends) to the nearest such node of the other
/// corridor that passes line of sight against every tree line and the τ_row test; bisected.
void GraphBuilder::lateral_edges(const std::vector<CorridorBuild>& cbs, TopoGraph* g) {
  const std::size_t nc = cbs.size();
  auto ends_of = [](const CorridorBuild& c) {
    std::vector<std::size_t> e;
    if (c.node_s.front() < c.s_lo - 1e-6) e.push_back(0);
    if (c.node_s.size() > 1 && c.node_s.back() > c.s_hi + 1e-6) e.push_back(c.node_s.size() - 1);
    return e;
  };
  auto sight = [&](const Eigen::Vector2d& va, const Eigen::Vector2d& vb) {
    for (int r = 0; r < nr_; ++r) {
      if (box_overlaps(info_[r], va, vb) && segment_hits_polyline(va, vb, rows_[r].line)) {
        return false;
      }
    }
    return true;
  };
  corridor_rows_.clear();
  for (const CorridorBuild& c : cbs) {
    corridor_rows_.insert({std::min(c.corridor.row_a, c.corridor.row_b),
                           std::max(c.corridor.row_a, c.corridor.row_b)});
  }
  std::set<std::pair<int, int>> lateral;
  for (std::size_t c1 = 0; c1 < nc; ++c1) {
    for (std::size_t c2 = c1 + 1; c2 < nc; ++c2) {
      const double sp = adjacency_spacing(cbs[c1].corridor, cbs[c2].corridor);
      if (sp < 0.0) continue;
      const double tau = c_.tau_row_m > 0.0 ? c_.tau_row_m : 1.25 * sp;
      for (const auto& [A, B] : {std::make_pair(&cbs[c1], &cbs[c2]),
                                 std::make_pair(&cbs[c2], &cbs[c1])}) {
        const Eigen::Vector2d nb = perp(B->u);
        for (const std::size_t ka : ends_of(*A)) {
          const Eigen::Vector2d va = g->nodes[A->node_ids[ka]];
          int best = -1;
          double best_d = kInf;
          for (const std::size_t kb : ends_of(*B)) {
            const Eigen::Vector2d vb = g->nodes[B->node_ids[kb]];
            const double d = (vb - va).norm();
            if (d >= best_d || std::abs(nb.dot(va - vb)) >= tau) continue;  // ‖Π⊥j(v_i−v_j)‖<τ
            if (!sight(va, vb)) continue;
            best_d = d;
            best = B->node_ids[kb];
          }
          const int from = A->node_ids[ka];
          if (best >= 0) lateral.insert({std::min(from, best), std::max(from, best)});
        }
      }
    }
  }
  for (const auto& [a, b] : lateral) {
    const Eigen::Vector2d pa = g->nodes[a], pb = g->nodes[b];
    const int p = pieces_for((pb - pa).norm());
    int prev = a;
    for (int q = 1; q <= p; ++q) {
      const int next = q == p ? b : add_node(g, pa + (pb - pa) * (static_cast<double>(q) / p), -1);
      g->edges.push_back({prev, next, (g->nodes[next] - g->nodes[prev]).norm(), true});
      prev = next;
    }
  }
}

TopoGraph GraphBuilder::graph(std::vector<CorridorBuild> cbs) {
  TopoGraph g;
  for (std::size_t c = 0; c < cbs.size(); ++c) {
    for (double s : cbs[c].node_s) {
      cbs[c].node_ids.push_back(add_node(&g, cbs[c].center.at(s), static_cast<int>(c)));
    }
  }
  longitudinal_edges(&cbs, &g);
  lateral_edges(cbs, &g);
  for (auto& cb : cbs) g.corridors.push_back(std::move(cb.corridor));
  return g;
}

}  // namespace

TopoGraph build_graph(const std::vector<TreeRow>& rows, const GraphConfig& config) {
  validate(rows, config);
  const int nr = static_cast<int>(rows.size());
  if (nr < 2) {
    throw std::invalid_argument("build_graph: no corridor: " + std::to_string(nr) +
                                " tree row(s) given, a corridor needs two adjacent rows");
  }
  GraphBuilder builder(rows, config);
  const auto pairs = builder.pair_rows();
  if (pairs.empty()) {
    throw std::invalid_argument(
        "build_graph: no corridor: no two of the " + std::to_string(nr) + " tree rows are within " +
        std::to_string(config.max_angle_deg) + " deg of each other and " +
        std::to_string(config.min_separation_m) + "-" + std::to_string(config.max_separation_m) +
        " m apart along a common stretch");
  }
  auto cbs = builder.corridors(pairs);
  if (cbs.empty()) {
    throw std::invalid_argument(
        "build_graph: no corridor: no row pair has a node inside the driving region");
  }
  return builder.graph(std::move(cbs));
}

}  // namespace agronav
