// SPDX-License-Identifier: Apache-2.0
// Row fitting: trunks grouped into rows along their local row direction, each row fitted by PCA
// segments (one for a straight row, a polyline for a curved one).
#include "agronav/mapping/rows.hpp"
#include "agronav/core/geometry.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace agronav {
namespace {


/// A uniform grid of point indices for radius queries.
class SpatialHash {
 public:
  SpatialHash(const std::vector<Eigen::Vector2d>& pts, double cell) : pts_(pts), cell_(cell) {
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      buckets_[key(cell_of(pts[i]))].push_back(i);
  }

  /// Indices of the points within `r` of `p` (including a point at `p` itself).
  std::vector<int> within(const Eigen::Vector2d& p, double r) const {
    std::vector<int> out;
    const auto c0 = cell_of(p - Eigen::Vector2d(r, r));
    const auto c1 = cell_of(p + Eigen::Vector2d(r, r));
    for (long long cx = c0.first; cx <= c1.first; ++cx) {
      for (long long cy = c0.second; cy <= c1.second; ++cy) {
        const auto it = buckets_.find(key({cx, cy}));
        if (it == buckets_.end()) continue;
        for (int j : it->second) {
          if ((pts_[j] - p).squaredNorm() <= r * r) out.push_back(j);
        }
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::pair<long long, long long> cell_of(const Eigen::Vector2d& p) const {
    return {static_cast<long long>(std::floor(p.x() / cell_)),
            static_cast<long long>(std::floor(p.y() / cell_))};
  }
  static long long key(std::pair<long long, long long> c) {
    return c.first * 73856093LL ^ c.second * 19349663LL;
  }

  const std::vector<Eigen::Vector2d>& pts_;
  double cell_;
  std::unordered_map<long long, std::vector<int>> buckets_;
};


constexpr int kBins = 180;  // direction histogram over [0, π), 1° bins
using DirHistogram = std::array<double, kBins>;

struct DirPair {
  double angle;  // [0, π)
  double w;
};

/// The orientation of the vector from a to b with its weight 1/d², if it is up to `radius` long.
void append_pair(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius,
                 std::vector<DirPair>* pairs) {
  const Eigen::Vector2d v = b - a;
  const double d2 = v.squaredNorm();
  if (d2 < 1e-6 || d2 > radius * radius) return;
  double ang = std::atan2(v.y(), v.x());
  if (ang < 0) ang += kPi;
  if (ang >= kPi) ang -= kPi;
  pairs->push_back({ang, 1.0 / d2});
}

/// The orientations of the vectors between the trunks `nb` (pairs up to `radius` long), each
/// weighted by 1/d² so the short along-row spacing outvotes the longer cross-row one.
std::vector<DirPair> direction_pairs(const std::vector<Eigen::Vector2d>& pts,
                                     const std::vector<int>& nb, double radius) {
  std::vector<DirPair> pairs;
  pairs.reserve(nb.size() * nb.size() / 2);
  for (std::size_t a = 0; a < nb.size(); ++a) {
    for (std::size_t b = a + 1; b < nb.size(); ++b) append_pair(pts[nb[a]], pts[nb[b]], radius, &pairs);
  }
  return pairs;
}

DirHistogram histogram_of(const std::vector<DirPair>& pairs) {
  DirHistogram hist{};
  for (const auto& p : pairs) hist[static_cast<int>(p.angle / kPi * kBins) % kBins] += p.w;
  return hist;
}

/// A histogram smoothed by a triangle of ±2 bins, at bin k.
double smoothed(const DirHistogram& hist, int k) {
  double v = 0.0;
  for (int o = -2; o <= 2; ++o) v += (3 - std::abs(o)) * hist[(k + o + kBins) % kBins];
  return v;
}

/// The bin of the smoothed histogram's highest value within ±`half` bins of `center` (the
/// whole circle when half ≥ kBins / 2), and that value.
std::pair<int, double> peak_bin(const DirHistogram& hist, int center, int half) {
  int best = center;
  double best_v = -1.0;
  const int h = std::min(half, kBins / 2);
  for (int o = -h; o < (h == kBins / 2 ? h : h + 1); ++o) {
    const int k = (center + o + kBins) % kBins;
    const double v = smoothed(hist, k);
    if (v > best_v) {
      best_v = v;
      best = k;
    }
  }
  return {best, best_v};
}

/// The weighted mean direction of the pairs within ±4° of bin `peak` (doubled angles), as a unit
/// vector with an arbitrary sign.
Eigen::Vector2d refine_direction(const std::vector<DirPair>& pairs, int peak) {
  const double center = (peak + 0.5) * kPi / kBins;
  double sx = 0.0, sy = 0.0;
  for (const auto& p : pairs) {
    const double diff = std::remainder(p.angle - center, kPi);
    if (std::abs(diff) > 4.0 * kPi / 180.0) continue;
    sx += p.w * std::cos(2.0 * p.angle);
    sy += p.w * std::sin(2.0 * p.angle);
  }
  const double ang = (sx == 0.0 && sy == 0.0) ? center : 0.5 * std::atan2(sy, sx);
  return {std::cos(ang), std::sin(ang)};
}

/// The local row direction of every trunk. Each trunk's own neighbourhood (`radius`) votes, but
/// where the rows are sparse (a few missing trees, rows close) that vote alone may prefer the
/// direction across the rows. So the votes of all trunks within about 2.5 radii (the cells of
/// `radius` around it) are summed, and the trunk takes the best direction of its own vote
/// within 15° of the sum's, provided its own links (its pairs with its neighbours) give that
/// window at least a fifth of their strongest direction: the rows of an area outvote one trunk's
/// ambiguous neighbourhood, a pole on a cross line keeps its line, and the trunk's own pairs
/// still place the direction within the window (curved rows).
std::vector<Eigen::Vector2d> local_directions(const std::vector<Eigen::Vector2d>& pos,
                                              const SpatialHash& hash, double radius) {
  const int n = static_cast<int>(pos.size());
  // Sums of the trunks' histograms per cell of `radius` (the pairs themselves are not kept: a
  // dense block has thousands per trunk).
  using Cell = std::pair<long long, long long>;
  std::map<Cell, DirHistogram> cell_sum;
  auto cell_of = [&](const Eigen::Vector2d& p) {
    return Cell(static_cast<long long>(std::floor(p.x() / radius)),
                static_cast<long long>(std::floor(p.y() / radius)));
  };
  for (int i = 0; i < n; ++i) {
    const DirHistogram h = histogram_of(direction_pairs(pos, hash.within(pos[i], radius), radius));
    const auto c = cell_of(pos[i]);
    auto& sum = cell_sum.try_emplace(c, DirHistogram{}).first->second;
    for (int k = 0; k < kBins; ++k) sum[k] += h[k];
  }
  constexpr int kWindowBins = 15;  // ±15°
  constexpr double kOwnShare = 0.2;  // of its own links' strongest direction
  std::vector<Eigen::Vector2d> dir(n);
  for (int i = 0; i < n; ++i) {
    const std::vector<int> nb = hash.within(pos[i], radius);
    const std::vector<DirPair> pairs = direction_pairs(pos, nb, radius);
    if (pairs.empty()) {
      dir[i] = {1.0, 0.0};
      continue;
    }
    const DirHistogram hist = histogram_of(pairs);
    DirHistogram area{};
    const auto c = cell_of(pos[i]);
    for (long long dx = -2; dx <= 2; ++dx) {
      for (long long dy = -2; dy <= 2; ++dy) {
        const auto it = cell_sum.find(Cell(c.first + dx, c.second + dy));
        if (it == cell_sum.end()) continue;
        for (int k = 0; k < kBins; ++k) area[k] += it->second[k];
      }
    }
    const int area_peak = peak_bin(area, 0, kBins / 2).first;
    // The trunk's own links (its pairs with its neighbours) must support the area's direction:
    // a pole on a cross line between rows keeps the direction of its line.
    std::vector<DirPair> own_pairs;
    for (int j : nb) {
      if (j != i) append_pair(pos[i], pos[j], radius, &own_pairs);
    }
    const DirHistogram own = histogram_of(own_pairs);
    const double own_peak = peak_bin(own, 0, kBins / 2).second;
    const double own_near_area = peak_bin(own, area_peak, kWindowBins).second;
    const int use = own_near_area >= kOwnShare * own_peak
                        ? peak_bin(hist, area_peak, kWindowBins).first
                        : peak_bin(hist, 0, kBins / 2).first;
    dir[i] = refine_direction(pairs, use);
  }
  return dir;
}

struct LineFit {
  Eigen::Vector2d center;
  Eigen::Vector2d dir;
};

LineFit pca_fit(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  Eigen::Vector2d d = es.eigenvectors().col(1).normalized();
  if (d.dot(pts.back() - pts.front()) < 0) d = -d;
  return {c, d};
}

/// The largest distance between a quadratic fit of the lateral residuals and the PCA line: the
/// systematic bend of a segment, insensitive to the noise of single trunks.
double bend_of(const std::vector<Eigen::Vector2d>& pts, const LineFit& f) {
  const int n = static_cast<int>(pts.size());
  if (n < 4) return 0.0;
  std::vector<double> t(n), e(n);
  double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d v = pts[k] - f.center;
    t[k] = v.dot(f.dir);
    e[k] = cross2(f.dir, v);
    tmin = std::min(tmin, t[k]);
    tmax = std::max(tmax, t[k]);
  }
  const double half = std::max(0.5 * (tmax - tmin), 1e-9);
  const double mid = 0.5 * (tmax + tmin);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const double s = (t[k] - mid) / half;
    const Eigen::Vector3d phi(1.0, s, s * s);
    A += phi * phi.transpose();
    b += phi * e[k];
  }
  const Eigen::Vector3d c = A.ldlt().solve(b);
  auto q = [&](double s) { return c(0) + c(1) * s + c(2) * s * s; };
  double dev = std::max(std::abs(q(-1.0)), std::abs(q(1.0)));
  if (std::abs(c(2)) > 1e-12) {
    const double sv = -c(1) / (2.0 * c(2));
    if (sv > -1.0 && sv < 1.0) dev = std::max(dev, std::abs(q(sv)));
  }
  return dev;
}

Eigen::Vector2d project(const Eigen::Vector2d& p, const LineFit& f) {
  return f.center + f.dir * (p - f.center).dot(f.dir);
}

/// The point of a locally fitted quadratic at chain arc length t: the trunks within `window` of t
/// (at least 4, nearest first) are fitted in their PCA frame by e = c0 + c1·s + c2·s² (tricube
/// weights), and the curve is evaluated where the chain itself is at t.
Eigen::Vector2d smooth_point(const std::vector<Eigen::Vector2d>& pts,
                             const std::vector<double>& arc, double t, double window) {
  const int n = static_cast<int>(pts.size());
  std::vector<std::pair<double, int>> near;
  for (int k = 0; k < n; ++k) near.push_back({std::abs(arc[k] - t), k});
  std::sort(near.begin(), near.end());
  std::vector<int> use;
  double w_eff = window;
  for (const auto& [d, k] : near) {
    if (d <= window || static_cast<int>(use.size()) < 5) {
      use.push_back(k);
      w_eff = std::max(w_eff, d);
    }
  }
  w_eff *= 1.05;
  std::vector<Eigen::Vector2d> sub;
  for (int k : use) sub.push_back(pts[k]);
  LineFit f = pca_fit(sub);
  // Where the chain is at t (linear between trunks).
  const auto it = std::upper_bound(arc.begin(), arc.end(), t);
  const int k1 = std::clamp(static_cast<int>(it - arc.begin()), 1, n - 1);
  const double seg = arc[k1] - arc[k1 - 1];
  const double a = seg > 0 ? std::clamp((t - arc[k1 - 1]) / seg, 0.0, 1.0) : 0.0;
  const Eigen::Vector2d at = pts[k1 - 1] + a * (pts[k1] - pts[k1 - 1]);
  const double s_at = (at - f.center).dot(f.dir);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  const double scale = std::max(window, 1.0);
  for (int k : use) {
    const Eigen::Vector2d v = pts[k] - f.center;
    const double s = (v.dot(f.dir) - s_at) / scale;
    const double r = std::min(1.0, std::abs(arc[k] - t) / w_eff);
    const double w = std::pow(1.0 - r * r * r, 3) + 1e-3;
    const Eigen::Vector3d phi(1.0, s, s * s);
    A += w * phi * phi.transpose();
    b += w * phi * cross2(f.dir, v);
  }
  A += 1e-9 * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d c = A.ldlt().solve(b);
  return f.center + s_at * f.dir + c(0) * perp(f.dir);
}

/// Fits an ordered chain of trunk positions into a polyline: one PCA segment when the chain does
/// not bend by more than max_err, else the points of a local quadratic fit every metre,
/// simplified to a polyline within max_err / 4 of that curve (so corridor centerlines midway
/// between two such rows stay within a few centimetres of the true one).
Polyline2D fit_chain(const std::vector<Eigen::Vector2d>& pts, double max_err) {
  const LineFit all = pca_fit(pts);
  if (bend_of(pts, all) <= max_err || pts.size() < 5) {
    return {project(pts.front(), all), project(pts.back(), all)};
  }
  std::vector<double> arc(pts.size(), 0.0);
  for (std::size_t k = 1; k < pts.size(); ++k) arc[k] = arc[k - 1] + (pts[k] - pts[k - 1]).norm();
  const double total = arc.back();
  const int m = std::max(2, static_cast<int>(std::ceil(total / 1.0)));
  constexpr double kWindow = 8.0;  // half-width of the local fit [m]
  std::vector<Eigen::Vector2d> curve;
  for (int k = 0; k <= m; ++k) curve.push_back(smooth_point(pts, arc, total * k / m, kWindow));
  return simplify_polyline(curve, 0.25 * max_err);
}

struct ChainEnd {
  Eigen::Vector2d p;
  Eigen::Vector2d out;    // unit tangent pointing out of the chain
  double curvature = 0;   // signed [1/m], positive turning left of `out`
};

/// A chain's end: its last trunk, the tangent there and the row's curvature, from a quadratic fit
/// of the chain's last trunks (up to 10 within 30 m) in their PCA frame, so a curved row is
/// followed along its arc across a gap instead of along a chord. Tails too short or too few to
/// show a bend (fewer than 5 trunks or 8 m) are taken as straight, with the PCA direction of the
/// last 5 trunks; the curvature is capped at 1/20 m.
ChainEnd chain_end(const std::vector<Eigen::Vector2d>& pos, const std::vector<int>& chain,
                   bool back, const Eigen::Vector2d& single_dir) {
  const int n = static_cast<int>(chain.size());
  auto at = [&](int k) { return pos[back ? chain[n - 1 - k] : chain[k]]; };  // k = 0: the end
  const Eigen::Vector2d p = at(0);
  if (n == 1) return {p, back ? single_dir : Eigen::Vector2d(-single_dir)};
  const int m = std::min(n, 5);
  std::vector<Eigen::Vector2d> tail;
  for (int k = m - 1; k >= 0; --k) tail.push_back(at(k));
  const LineFit f = pca_fit(tail);  // oriented from inside towards the end
  ChainEnd end{p, f.dir};
  int t_count = 0;
  while (t_count < std::min(n, 10) && (at(t_count) - p).norm() <= 30.0) ++t_count;
  if (t_count < 5 || (at(t_count - 1) - p).norm() < 8.0) return end;
  // e(t) = c0 + c1·t + c2·t² in the frame at the end point (t ≤ 0 inside the chain).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int k = 0; k < t_count; ++k) {
    const Eigen::Vector2d v = at(k) - p;
    const double t = v.dot(f.dir);
    const Eigen::Vector3d phi(1.0, t, t * t);
    A += phi * phi.transpose();
    rhs += phi * cross2(f.dir, v);
  }
  A += 1e-9 * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d c = A.ldlt().solve(rhs);
  end.out = (f.dir + c(1) * perp(f.dir)).normalized();
  const double kappa = 2.0 * c(2) / std::pow(1.0 + c(1) * c(1), 1.5);
  end.curvature = std::clamp(kappa, -1.0 / 20.0, 1.0 / 20.0);
  return end;
}

/// How far off the line ahead a trunk `along` metres away may be: max_lateral_m, plus 3° for
/// direction error and curvature over long gaps.
double lateral_tolerance(const RowFitConfig& c, double along) {
  return c.max_lateral_m + 0.05 * std::abs(along);
}

/// A chain end's partner across a gap: another chain's end that lies on its extension. A chain
/// of fewer than kSureTrunks trunks has no direction of its own worth testing (its trunks'
/// local directions may point across the rows); it may join a longer chain that it extends.
constexpr int kSureTrunks = 3;

/// Whether the point `g` away from a chain end lies on the row's continuation: ahead of the end,
/// within `tol` of the arc the end's tangent and curvature describe.
bool lies_ahead(const ChainEnd& e, const Eigen::Vector2d& g, double tol) {
  const double along = g.dot(e.out);
  if (along <= 0.0) return false;
  return std::abs(cross2(e.out, g) - 0.5 * e.curvature * along * along) <= tol;
}

/// The row's tangent `g` beyond a chain end, following its curvature.
Eigen::Vector2d tangent_at(const ChainEnd& e, const Eigen::Vector2d& g) {
  const double turn = e.curvature * std::max(0.0, g.dot(e.out));
  return std::cos(turn) * e.out + std::sin(turn) * perp(e.out);
}

struct EndRef {
  int chain = -1;
  bool back = false;
};

/// The best partner of end (a, back) among `ends`, or chain −1: the nearest end within max_gap
/// that lines up with it (both ways when both chains are sure of their direction).
EndRef best_partner(const std::vector<std::vector<int>>& chains,
                    const std::vector<std::array<ChainEnd, 2>>& ends, int a, bool a_back,
                    const RowFitConfig& config) {
  const double cos_join = std::cos(15.0 * kPi / 180.0);
  const bool a_sure = static_cast<int>(chains[a].size()) >= kSureTrunks;
  const ChainEnd& A = ends[a][a_back ? 1 : 0];
  EndRef best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (int b = 0; b < static_cast<int>(chains.size()); ++b) {
    if (b == a || chains[b].empty()) continue;
    const bool b_sure = static_cast<int>(chains[b].size()) >= kSureTrunks;
    if (!a_sure && !b_sure) continue;
    for (int eb = 0; eb < 2; ++eb) {
      const ChainEnd& B = ends[b][eb];
      const Eigen::Vector2d g = B.p - A.p;
      const double gap = g.norm();
      if (gap > config.max_gap_m || gap < 1e-6 || gap >= best_gap) continue;
      const double tol = lateral_tolerance(config, gap);
      if (a_sure && !lies_ahead(A, g, tol)) continue;
      if (b_sure && !lies_ahead(B, -g, tol)) continue;
      if (a_sure && b_sure && tangent_at(A, g).dot(-B.out) < cos_join) continue;
      best_gap = gap;
      best = {b, eb == 1};
    }
  }
  return best;
}

/// The chain as its ends are judged for joining: without the trunks at each end that stand
/// beside the row (a trunk among its first two more than `max_offset` off the line of the four
/// after it, where at least three of those lie within half of that of their line; up to three at
/// each end), so that a sucker or weed clump at a row's end neither tilts the end's direction
/// nor places it off the row. The trunks stay in the chain.
std::vector<int> without_offset_ends(const std::vector<Eigen::Vector2d>& pos,
                                     std::vector<int> chain, double max_offset) {
  for (int side = 0; side < 2; ++side) {
    for (int dropped = 0; dropped < 3 && chain.size() >= 4; ++dropped) {
      int off_at = -1;
      for (int j = 0; j < 2 && j + 3 < static_cast<int>(chain.size()) && off_at < 0; ++j) {
        // The line of the (up to four) trunks after it: through the two that most of them lie
        // within half of max_offset of (at least three), refitted on those.
        std::vector<Eigen::Vector2d> next;
        for (int q = j + 1; q <= j + 4 && q < static_cast<int>(chain.size()); ++q) {
          next.push_back(pos[chain[q]]);
        }
        std::vector<Eigen::Vector2d> best;
        for (std::size_t a = 0; a < next.size(); ++a) {
          for (std::size_t b = a + 1; b < next.size(); ++b) {
            const Eigen::Vector2d d = next[b] - next[a];
            if (d.norm() < 1e-9) continue;
            const Eigen::Vector2d u = d.normalized();
            std::vector<Eigen::Vector2d> in;
            for (const auto& q : next) {
              if (std::abs(cross2(u, q - next[a])) <= 0.5 * max_offset) in.push_back(q);
            }
            if (in.size() > best.size()) best = std::move(in);
          }
        }
        if (best.size() < 3) continue;
        const LineFit f = pca_fit(best);
        if (std::abs(cross2(f.dir, pos[chain[j]] - f.center)) > max_offset) off_at = j;
      }
      if (off_at < 0) break;
      chain.erase(chain.begin() + off_at);
    }
    std::reverse(chain.begin(), chain.end());
  }
  return chain;
}

double offset_from_neighbours(const std::vector<Eigen::Vector2d>& pos,
                              const std::vector<int>& chain, int k, double max_offset);

/// Whether the row's curve runs on through the junction of a chain joined at index `at` (its
/// first trunk of the second part): of the trunks within four of the junction that
/// offset_from_neighbours judges, at most half lie farther than `max_offset` from the curve of
/// their neighbours, and on each side of the junction one at least lies on it.
bool junction_fits(const std::vector<Eigen::Vector2d>& pos, const std::vector<int>& chain, int at,
                   double max_offset) {
  const int n = static_cast<int>(chain.size());
  int judged = 0, off = 0, on_before = 0, on_after = 0;
  for (int k = std::max(0, at - 4); k < std::min(n, at + 4); ++k) {
    const double o = offset_from_neighbours(pos, chain, k, max_offset);
    if (!std::isfinite(o)) continue;
    ++judged;
    if (o > max_offset) {
      ++off;
    } else {
      (k < at ? on_before : on_after) += 1;
    }
  }
  return judged > 0 && 2 * off <= judged && on_before >= 1 && on_after >= 1;
}

/// Joins chains end to end while some two ends are each other's best partner. Where two chains
/// find no partner so, their ends are tried again without the trunks beside the row at each end
/// (`without_offset_ends`): such a join is kept only where the row's curve runs on through the
/// junction (`junction_fits`), so that a sucker or weed clump at the place where a row broke in
/// two does not keep it broken.
void join_chains(const std::vector<Eigen::Vector2d>& pos, const std::vector<Eigen::Vector2d>& dir,
                 const RowFitConfig& config, std::vector<std::vector<int>>* chains_io) {
  auto& chains = *chains_io;
  auto ends_of = [&](const std::vector<int>& c) {
    return std::array<ChainEnd, 2>{chain_end(pos, c, false, dir[c.front()]),
                                   chain_end(pos, c, true, dir[c.front()])};
  };
  std::vector<std::array<ChainEnd, 2>> ends, trimmed;
  for (const auto& c : chains) {
    ends.push_back(ends_of(c));
    trimmed.push_back(ends_of(without_offset_ends(pos, c, config.max_offset_m)));
  }
  for (bool merged = true; merged;) {
    merged = false;
    for (int a = 0; a < static_cast<int>(chains.size()); ++a) {
      for (int ea = 0; ea < 2 && !chains[a].empty(); ++ea) {
        for (const auto* e : {&ends, &trimmed}) {
          const EndRef p = best_partner(chains, *e, a, ea == 1, config);
          if (p.chain < 0) continue;
          const EndRef back = best_partner(chains, *e, p.chain, p.back, config);
          if (back.chain != a || back.back != (ea == 1)) continue;
          std::vector<int> A = chains[a], B = chains[p.chain];
          if (ea == 0) std::reverse(A.begin(), A.end());
          if (p.back) std::reverse(B.begin(), B.end());
          const int at = static_cast<int>(A.size());
          A.insert(A.end(), B.begin(), B.end());
          if (e == &trimmed && !junction_fits(pos, A, at, config.max_offset_m)) continue;
          chains[a] = std::move(A);
          ends[a] = ends_of(chains[a]);
          trimmed[a] = ends_of(without_offset_ends(pos, chains[a], config.max_offset_m));
          chains[p.chain].clear();
          merged = true;
          break;
        }
      }
    }
  }
  chains.erase(std::remove_if(chains.begin(), chains.end(),
                              [](const std::vector<int>& c) { return c.empty(); }),
               chains.end());
}

/// Splits into single trunks every chain shorter than kSureTrunks (a link of two trunks may run
/// across the rows), and every chain whose direction differs by more than 30° from the
/// direction the surrounding chains agree on (each trunk within `radius` votes with its chain's
/// direction, weighted by that chain's size: the rows of a block outvote a chain across them).
void dissolve_cross_chains(const std::vector<Eigen::Vector2d>& pos, const SpatialHash& hash,
                           double radius, std::vector<std::vector<int>>* chains_io) {
  auto& chains = *chains_io;
  const int n = static_cast<int>(pos.size());
  std::vector<int> chain_of(n, -1);
  std::vector<Eigen::Vector2d> cdir(chains.size(), Eigen::Vector2d::Zero());
  for (std::size_t c = 0; c < chains.size(); ++c) {
    for (int i : chains[c]) chain_of[i] = static_cast<int>(c);
    if (static_cast<int>(chains[c].size()) < kSureTrunks) continue;
    std::vector<Eigen::Vector2d> pts;
    for (int i : chains[c]) pts.push_back(pos[i]);
    cdir[c] = pca_fit(pts).dir;
  }
  const double cos_max = std::cos(30.0 * kPi / 180.0);
  std::vector<std::vector<int>> out;
  for (std::size_t c = 0; c < chains.size(); ++c) {
    if (cdir[c].isZero()) {  // too short to trust its links: its trunks join one by one
      for (int i : chains[c]) out.push_back({i});
      continue;
    }
    double sx = 0.0, sy = 0.0;  // doubled-angle sum of the other chains' votes
    for (int i : chains[c]) {
      for (int j : hash.within(pos[i], radius)) {
        const int cj = chain_of[j];
        if (cj < 0 || cj == static_cast<int>(c) || cdir[cj].isZero()) continue;
        const double a = 2.0 * std::atan2(cdir[cj].y(), cdir[cj].x());
        const double w = static_cast<double>(chains[cj].size());
        sx += w * std::cos(a);
        sy += w * std::sin(a);
      }
    }
    const double mean = 0.5 * std::atan2(sy, sx);
    const Eigen::Vector2d m(std::cos(mean), std::sin(mean));
    const bool across = (sx != 0.0 || sy != 0.0) && std::abs(m.dot(cdir[c])) < cos_max;
    if (!across) {
      out.push_back(chains[c]);
      continue;
    }
    for (int i : chains[c]) out.push_back({i});
  }
  chains = std::move(out);
}

/// e = c(0) + c(1)·t + c(2)·t².
double curve_at(const Eigen::Vector3d& c, double t) { return c(0) + c(1) * t + c(2) * t * t; }

/// The least-squares quadratic through (t, e) of the points `use` marks.
Eigen::Vector3d fit_curve(const std::vector<double>& t, const std::vector<double>& e,
                          const std::vector<char>& use) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d phi(1.0, t[i], t[i] * t[i]);
    a += phi * phi.transpose();
    b += phi * e[i];
  }
  return a.ldlt().solve(b);
}

/// How far trunk k of `chain` lies off the curve of its neighbours in the chain (up to four on
/// each side within 10 m, itself left out; on a side with none within 10 m, the two nearest
/// there in the chain, so that a trunk a join brought in from far off the row is judged too):
/// a quadratic in their PCA frame, through three of the
/// neighbours that most others lie within half of `max_offset` of, refitted on those, so other
/// trunks beside the row do not drag it. Infinity (not judged) unless that curve rests on
/// neighbours on both sides of k: a row's end trunk is never judged by an extrapolation, so a
/// fitted row still reaches its last tree.
double offset_from_neighbours(const std::vector<Eigen::Vector2d>& pos,
                              const std::vector<int>& chain, int k, double max_offset) {
  const int n = static_cast<int>(chain.size());
  std::vector<Eigen::Vector2d> nb;
  int before = 0;
  for (int side : {-1, 1}) {
    std::vector<Eigen::Vector2d> near;
    for (int step = 1; step <= 4; ++step) {
      const int j = k + side * step;
      if (j < 0 || j >= n) break;
      if ((pos[chain[j]] - pos[chain[k]]).norm() <= 10.0) near.push_back(pos[chain[j]]);
    }
    if (near.empty()) {
      for (int step = 1; step <= 2; ++step) {
        const int j = k + side * step;
        if (j >= 0 && j < n) near.push_back(pos[chain[j]]);
      }
    }
    if (side < 0) {
      std::reverse(near.begin(), near.end());  // in chain order
      before = static_cast<int>(near.size());
    }
    nb.insert(nb.end(), near.begin(), near.end());
  }
  const int m = static_cast<int>(nb.size());
  if (before < 1 || m - before < 1 || m < 4) return std::numeric_limits<double>::infinity();
  const LineFit f = pca_fit(nb);  // only the frame
  std::vector<double> t(m), e(m);
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector2d v = nb[i] - f.center;
    t[i] = v.dot(f.dir);
    e[i] = cross2(f.dir, v);
  }
  const double tol = 0.5 * max_offset;
  std::vector<char> best_use(m, 1), use(m);
  int best_count = -1;
  double best_sum = 0.0;
  auto consider = [&](const Eigen::Vector3d& c) {
    int count = 0;
    double sum = 0.0;
    for (int i = 0; i < m; ++i) {
      const double r = std::abs(e[i] - curve_at(c, t[i]));
      use[i] = r <= tol ? 1 : 0;
      if (use[i]) ++count, sum += r;
    }
    if (count > best_count || (count == best_count && sum < best_sum)) {
      best_count = count;
      best_sum = sum;
      best_use = use;
    }
  };
  for (int a = 0; a < m; ++a) {
    for (int b = a + 1; b < m; ++b) {
      for (int c = b + 1; c < m; ++c) {
        Eigen::Matrix3d v;
        v << 1.0, t[a], t[a] * t[a], 1.0, t[b], t[b] * t[b], 1.0, t[c], t[c] * t[c];
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(v);
        if (!lu.isInvertible()) continue;
        consider(lu.solve(Eigen::Vector3d(e[a], e[b], e[c])));
      }
    }
  }
  // The curve must rest on neighbours on both sides: k is judged between them, never by an
  // extrapolation.
  bool left = false, right = false;
  for (int i = 0; i < m; ++i) {
    if (best_use[i]) (i < before ? left : right) = true;
  }
  if (best_count < 3 || !left || !right) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d c = fit_curve(t, e, best_use);
  const Eigen::Vector2d v = pos[chain[k]] - f.center;
  return std::abs(cross2(f.dir, v) - curve_at(c, v.dot(f.dir)));
}

/// Leaves out of each chain of at least five trunks the trunks farther than `max_offset` from the
/// curve of their neighbours (at most a quarter of the chain, the farthest first). The chain
/// closes over the trunks it loses; at a chain's end, the end moves back to the last trunk on the
/// row, so join_chains sees the row's own direction there. The trunks left out are in no chain,
/// so they join no row. Returns whether any trunk left its chain.
bool drop_offset_trunks(const std::vector<Eigen::Vector2d>& pos, double max_offset,
                        std::vector<std::vector<int>>* chains_io) {
  bool any = false;
  for (auto& chain : *chains_io) {
    if (chain.size() < 5) continue;
    std::vector<std::pair<double, int>> off;  // (−offset, index) of the trunks beside the row
    for (int k = 0; k < static_cast<int>(chain.size()); ++k) {
      const double o = offset_from_neighbours(pos, chain, k, max_offset);
      if (std::isfinite(o) && o > max_offset) off.emplace_back(-o, k);
    }
    if (off.empty()) continue;
    std::sort(off.begin(), off.end());
    off.resize(std::min(off.size(), chain.size() / 4));
    std::vector<char> drop(chain.size(), 0);
    for (const auto& [neg, k] : off) drop[static_cast<std::size_t>(k)] = 1;
    std::vector<int> kept;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      if (!drop[k]) kept.push_back(chain[k]);
    }
    any = any || kept.size() < chain.size();
    chain = std::move(kept);
  }
  return any;
}

constexpr char kStage[] = "row fitting: ";

void validate(const std::vector<Trunk>& trunks, const RowFitConfig& config) {
  const std::string stage = kStage;
  if (!(config.max_gap_m > 0.0)) throw std::invalid_argument(stage + "max_gap_m must be positive");
  if (!(config.max_lateral_m > 0.0))
    throw std::invalid_argument(stage + "max_lateral_m must be positive");
  if (config.min_trunks < 2) throw std::invalid_argument(stage + "min_trunks must be at least 2");
  if (!(config.max_segment_error_m > 0.0)) {
    throw std::invalid_argument(stage + "max_segment_error_m must be positive");
  }
  if (!(config.min_trunk_distance_m >= 0.0)) {
    throw std::invalid_argument(stage + "min_trunk_distance_m must be >= 0");
  }
  if (!(config.direction_radius_m > 0.0)) {
    throw std::invalid_argument(stage + "direction_radius_m must be positive");
  }
  if (!(config.max_offset_m > 0.0)) {
    throw std::invalid_argument(stage + "max_offset_m must be positive");
  }
  if (trunks.empty()) throw std::invalid_argument(stage + "no tree rows found (no trunks given)");
  for (std::size_t i = 0; i < trunks.size(); ++i) {
    if (!trunks[i].center_m.allFinite()) {
      throw std::invalid_argument(stage + "trunk " + std::to_string(i) +
                                  " has a non-finite position");
    }
  }
}

/// The trunks as row fitting sees them: each position stands for the input trunks `members`.
struct MergedTrunks {
  std::vector<Eigen::Vector2d> pos;
  std::vector<std::vector<int>> members;  // ascending indices into the input
};

/// Detections closer than min_trunk_distance_m are one trunk (a pole seen as two blobs).
MergedTrunks merge_close_trunks(const std::vector<Trunk>& trunks, double md) {
  const int n_in = static_cast<int>(trunks.size());
  MergedTrunks out;
  std::vector<Eigen::Vector2d> raw(n_in);
  for (int i = 0; i < n_in; ++i) raw[i] = trunks[i].center_m;
  const SpatialHash raw_hash(raw, std::max(md, 1e-3));
  std::vector<char> taken(n_in, 0);
  for (int i = 0; i < n_in; ++i) {
    if (taken[i]) continue;
    std::vector<int> group{i};
    taken[i] = 1;
    if (md > 0.0) {
      for (int j : raw_hash.within(raw[i], md)) {
        if (!taken[j]) {
          taken[j] = 1;
          group.push_back(j);
        }
      }
    }
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int j : group) c += raw[j];
    out.pos.push_back(c / static_cast<double>(group.size()));
    std::sort(group.begin(), group.end());
    out.members.push_back(std::move(group));
  }
  return out;
}

/// The links between trunks that are each other's nearest neighbour along the row.
std::vector<std::vector<int>> mutual_links(const std::vector<Eigen::Vector2d>& pos,
                                           const std::vector<Eigen::Vector2d>& dir,
                                           const SpatialHash& hash, const RowFitConfig& config) {
  const int n = static_cast<int>(pos.size());
  // 2. Nearest trunk ahead (+dir) and behind (−dir) of each trunk.
  std::vector<int> ahead(n, -1), behind(n, -1);
  for (int i = 0; i < n; ++i) {
    double best_a = std::numeric_limits<double>::infinity(), best_b = best_a;
    for (int j : hash.within(pos[i], config.max_gap_m)) {
      if (j == i) continue;
      const Eigen::Vector2d v = pos[j] - pos[i];
      const double along = v.dot(dir[i]);
      const double lat = std::abs(cross2(dir[i], v));
      if (lat > lateral_tolerance(config, along) || std::abs(along) < 1e-6) continue;
      const double score = std::abs(along) + lat;
      if (along > 0 && score < best_a) {
        best_a = score;
        ahead[i] = j;
      } else if (along < 0 && score < best_b) {
        best_b = score;
        behind[i] = j;
      }
    }
  }
  // 3. Mutual links (j ahead of i and i behind j, with j's direction oriented like i's).
  std::vector<std::vector<int>> links(n);
  auto add_link = [&](int a, int b) {
    if (std::find(links[a].begin(), links[a].end(), b) == links[a].end()) {
      links[a].push_back(b);
      links[b].push_back(a);
    }
  };
  for (int i = 0; i < n; ++i) {
    const int j = ahead[i];
    if (j < 0) continue;
    const bool same = dir[i].dot(dir[j]) >= 0.0;
    if ((same ? behind[j] : ahead[j]) == i) add_link(i, j);
  }
  return links;
}

/// The chains of linked trunks, in order along each (every trunk has at most one link each way,
/// so components are paths).
std::vector<std::vector<int>> chains_of(const std::vector<std::vector<int>>& links) {
  const int n = static_cast<int>(links.size());
  std::vector<char> seen(n, 0);
  std::vector<std::vector<int>> chains;
  auto walk = [&](int start) {
    std::vector<int> chain;
    int prev = -1, cur = start;
    while (cur >= 0 && !seen[cur]) {
      seen[cur] = 1;
      chain.push_back(cur);
      int next = -1;
      for (int l : links[cur]) {
        if (l != prev && !seen[l]) next = l;
      }
      prev = cur;
      cur = next;
    }
    chains.push_back(std::move(chain));
  };
  for (int i = 0; i < n; ++i) {
    if (!seen[i] && links[i].size() <= 1) walk(i);
  }
  for (int i = 0; i < n; ++i) {
    if (!seen[i]) walk(i);  // a cycle (degenerate layouts): cut anywhere
  }
  return chains;
}

/// The chain without its end trunks that stand beside the row's curve: at each end, up to two
/// of the first two trunks farther than `max_offset` from the quadratic (in the PCA frame) of
/// the six trunks after it, where those lie within half of that of it and the trunk stands
/// within 1.5 of their median steps of them. A curved row's end trunk lies on the quadratic,
/// unlike on the line without_offset_ends judges by.
std::vector<int> without_curve_offset_ends(const std::vector<Eigen::Vector2d>& pos,
                                           std::vector<int> chain, double max_offset) {
  for (int side = 0; side < 2; ++side) {
    for (int dropped = 0; dropped < 2 && chain.size() >= 8; ++dropped) {
      int off_at = -1;
      for (int j = 0; j < 2 && off_at < 0; ++j) {
        std::vector<Eigen::Vector2d> next;
        for (int q = j + 1; q <= j + 6; ++q) next.push_back(pos[chain[q]]);
        // Judged only next to the row (a sucker stands by its tree), never across a gap, where
        // the curve's extrapolation says little.
        std::vector<double> steps;
        for (std::size_t q = 1; q < next.size(); ++q) steps.push_back((next[q] - next[q - 1]).norm());
        std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
        if ((pos[chain[j]] - next.front()).norm() > 1.5 * steps[steps.size() / 2]) continue;
        const LineFit f = pca_fit(next);  // only the frame
        std::vector<double> t, e;
        for (const auto& q : next) {
          t.push_back((q - f.center).dot(f.dir));
          e.push_back(cross2(f.dir, q - f.center));
        }
        const Eigen::Vector3d c = fit_curve(t, e, std::vector<char>(next.size(), 1));
        bool fits = true;
        for (std::size_t i = 0; i < next.size(); ++i) {
          fits = fits && std::abs(e[i] - curve_at(c, t[i])) <= 0.5 * max_offset;
        }
        if (!fits) continue;
        const Eigen::Vector2d v = pos[chain[j]] - f.center;
        if (std::abs(cross2(f.dir, v) - curve_at(c, v.dot(f.dir))) > max_offset) off_at = j;
      }
      if (off_at < 0) break;
      chain.erase(chain.begin() + off_at);
    }
    std::reverse(chain.begin(), chain.end());
  }
  return chain;
}

/// Extends a polyline's ends along their last segments to the projections of `first` and `last`
/// where those lie beyond them.
void reach_ends(Polyline2D* line, const Eigen::Vector2d& first, const Eigen::Vector2d& last) {
  Polyline2D& l = *line;
  if (l.size() < 2) return;
  auto extend = [](Eigen::Vector2d* end, const Eigen::Vector2d& inner, const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = *end - inner;
    const double len = d.norm();
    if (len < 1e-9) return;
    const Eigen::Vector2d u = d / len;
    const double beyond = (p - *end).dot(u);
    if (beyond > 0.0) *end += beyond * u;
  };
  extend(&l.front(), l[1], first);
  extend(&l.back(), l[l.size() - 2], last);
}

/// A row fitted to each chain of at least min_trunks trunks.
std::vector<TreeRow> fit_long_chains(const std::vector<std::vector<int>>& chains,
                                     const MergedTrunks& trunks, const RowFitConfig& config) {
  std::vector<TreeRow> rows;
  for (const auto& chain : chains) {
    if (static_cast<int>(chain.size()) < config.min_trunks) continue;
    // The line follows the chain without the trunks beside the row at its ends (a sucker or weed
    // clump there would bend the row's end towards it), then runs on to where those trunks
    // stand along it, so the row still reaches its last trunk.
    const std::vector<int> core = without_curve_offset_ends(trunks.pos, chain, config.max_offset_m);
    std::vector<Eigen::Vector2d> pts;
    for (int i : core) pts.push_back(trunks.pos[i]);
    TreeRow row;
    row.line = fit_chain(pts, config.max_segment_error_m);
    reach_ends(&row.line, trunks.pos[chain.front()], trunks.pos[chain.back()]);
    for (int i : chain) {
      row.trunk_ids.insert(row.trunk_ids.end(), trunks.members[i].begin(),
                           trunks.members[i].end());
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Points every row like the longest one and sorts the rows across it.
void orient_and_order(std::vector<TreeRow>* rows_io) {
  std::vector<TreeRow>& rows = *rows_io;
  // Deterministic order: across the direction of the longest row.
  std::size_t longest = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (polyline_length(rows[k].line) > polyline_length(rows[longest].line)) longest = k;
  }
  // Orientation: the longest row gets a direction angle in (−90°, 90°], every other row follows it
  // (so rows of a block, even near-vertical ones, point the same way).
  auto flip = [](TreeRow& r) {
    std::reverse(r.line.begin(), r.line.end());
    std::reverse(r.trunk_ids.begin(), r.trunk_ids.end());
  };
  const Eigen::Vector2d d0 = row_direction(rows[longest]);
  if (d0.x() < 0.0 || (d0.x() == 0.0 && d0.y() < 0.0)) flip(rows[longest]);
  const Eigen::Vector2d ref = row_direction(rows[longest]);
  for (auto& r : rows) {
    if (row_direction(r).dot(ref) < 0.0) flip(r);
  }
  const Eigen::Vector2d nrm = perp(ref);
  auto key = [&](const TreeRow& r) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : r.line) c += p;
    c /= static_cast<double>(r.line.size());
    return std::make_pair(c.dot(nrm), c.dot(perp(nrm)));
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const TreeRow& a, const TreeRow& b) { return key(a) < key(b); });
}

}  // namespace

Eigen::Vector2d row_direction(const TreeRow& row) {
  if (row.line.size() < 2) throw std::invalid_argument("tree row: a row needs at least two points");
  const Eigen::Vector2d d = row.line.back() - row.line.front();
  if (d.norm() <= 0.0) throw std::invalid_argument("tree row: the first and last points coincide");
  return d.normalized();
}

std::vector<TreeRow> fit_rows(const std::vector<Trunk>& trunks, const RowFitConfig& config) {
  validate(trunks, config);
  const MergedTrunks merged = merge_close_trunks(trunks, config.min_trunk_distance_m);
  const std::vector<Eigen::Vector2d>& pos = merged.pos;
  const SpatialHash hash(pos, std::max(config.direction_radius_m, config.max_gap_m));

  // 1. Local row direction per trunk.
  const std::vector<Eigen::Vector2d> dir = local_directions(pos, hash, config.direction_radius_m);

  // 2.–4. Chains of trunks linked to their nearest neighbours along the row, both ways.
  std::vector<std::vector<int>> chains = chains_of(mutual_links(pos, dir, hash, config));

  // 4b. Dissolve chains that run across the rows around them (the end trunks of neighbouring rows
  // linked to each other where their local direction pointed across the rows).
  dissolve_cross_chains(pos, hash, config.direction_radius_m, &chains);

  // 4c. Trunks beside the row (suckers, weed clumps, blobs pulled off their tree) leave it.
  drop_offset_trunks(pos, config.max_offset_m, &chains);

  // 5. Join chains whose ends line up across a gap (the safety net for asymmetric links, and
  // for trunks whose local direction was wrong: sparse rows, row ends).
  join_chains(pos, dir, config, &chains);
  // The joins may bring a trunk beside the row in at a chain's end (a lone trunk far across a
  // gap, too): out again, and join anew, until no join brings one in (a last pass leaves out what
  // the third round's joins brought).
  for (int round = 0; round < 3 && drop_offset_trunks(pos, config.max_offset_m, &chains); ++round) {
    join_chains(pos, dir, config, &chains);
  }
  drop_offset_trunks(pos, config.max_offset_m, &chains);

  // 6. Fit the chains with enough trunks.
  std::vector<TreeRow> rows = fit_long_chains(chains, merged, config);
  if (rows.empty()) {
    throw std::invalid_argument(std::string(kStage) + "no tree rows found among " +
                                std::to_string(trunks.size()) + " trunks (no line of at least " +
                                std::to_string(config.min_trunks) + " trunks with gaps up to " +
                                std::to_string(config.max_gap_m) + " m)");
  }
  orient_and_order(&rows);
  return rows;
}

}  // namespace agronav
