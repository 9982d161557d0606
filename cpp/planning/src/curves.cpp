// SPDX-License-Identifier: Apache-2.0
#include "agronav/planning/curves.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <ompl/base/spaces/ReedsSheppStateSpace.h>

namespace agronav {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

double mod2pi(double a) {
  double m = std::fmod(a, kTwoPi);
  if (m < 0.0) m += kTwoPi;
  return m;
}

void check(const Pose2D& from, const Pose2D& to, double radius_m, const char* who) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument(std::string(who) + ": the turning radius must be positive");
  }
  for (const Pose2D& p : {from, to}) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw_rad)) {
      throw std::invalid_argument(std::string(who) + ": a pose is not finite");
    }
  }
}

/// One Dubins word in normalised form: pieces t, p, q (in units of the radius) of the given
/// steers, or nothing when the word has no solution for these poses.
struct Word {
  int s0, s1, s2;  ///< steers of the three pieces (+1 left, 0 straight, −1 right)
  bool ok;
  double t, p, q;
};

/// The six words for the normalised problem: the goal at distance d along the x axis, the start
/// heading a and the goal heading b relative to that axis (Shkel and Lumelsky's classification).
std::vector<Word> dubins_words(double d, double a, double b) {
  const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b);
  const double cab = std::cos(a - b);
  std::vector<Word> w;
  {  // LSL
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    const double tmp = std::atan2(cb - ca, d + sa - sb);
    w.push_back({1, 0, 1, p2 >= 0.0, mod2pi(tmp - a), std::sqrt(std::max(p2, 0.0)),
                 mod2pi(b - tmp)});
  }
  {  // RSR
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    const double tmp = std::atan2(ca - cb, d - sa + sb);
    w.push_back({-1, 0, -1, p2 >= 0.0, mod2pi(a - tmp), std::sqrt(std::max(p2, 0.0)),
                 mod2pi(tmp - b)});
  }
  {  // LSR
    const double p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    const double p = std::sqrt(std::max(p2, 0.0));
    const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    w.push_back({1, 0, -1, p2 >= 0.0, mod2pi(tmp - a), p, mod2pi(tmp - b)});
  }
  {  // RSL
    const double p2 = d * d - 2.0 + 2.0 * cab - 2.0 * d * (sa + sb);
    const double p = std::sqrt(std::max(p2, 0.0));
    const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    w.push_back({-1, 0, 1, p2 >= 0.0, mod2pi(a - tmp), p, mod2pi(b - tmp)});
  }
  {  // RLR
    const double c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    const bool ok = std::abs(c) <= 1.0;
    const double p = ok ? mod2pi(kTwoPi - std::acos(c)) : 0.0;
    const double t = mod2pi(a - std::atan2(ca - cb, d - sa + sb) + p / 2.0);
    w.push_back({-1, 1, -1, ok, t, p, mod2pi(a - b - t + p)});
  }
  {  // LRL
    const double c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    const bool ok = std::abs(c) <= 1.0;
    const double p = ok ? mod2pi(kTwoPi - std::acos(c)) : 0.0;
    const double t = mod2pi(-a - std::atan2(ca - cb, d + sa - sb) + p / 2.0);
    w.push_back({1, -1, 1, ok, t, p, mod2pi(b - a - t + p)});
  }
  return w;
}

/// The pose after driving `length` (signed) with a steer at radius r.
Pose2D drive(const Pose2D& p, int steer, double length, double r) {
  Pose2D q = p;
  if (steer == 0) {
    q.x += length * std::cos(p.yaw_rad);
    q.y += length * std::sin(p.yaw_rad);
    return q;
  }
  const double dphi = steer * length / r;
  // The arc around the centre r to the steer's side.
  q.x += steer * r * (std::sin(p.yaw_rad + dphi) - std::sin(p.yaw_rad));
  q.y += steer * r * (std::cos(p.yaw_rad) - std::cos(p.yaw_rad + dphi));
  q.yaw_rad = std::remainder(p.yaw_rad + dphi, kTwoPi);
  return q;
}

}  // namespace

double Curve::length_m() const {
  double l = 0.0;
  for (const CurveSegment& s : segments) l += std::abs(s.length_m);
  return l;
}

bool Curve::reverses() const {
  return std::any_of(segments.begin(), segments.end(),
                     [](const CurveSegment& s) { return s.length_m < 0.0; });
}

std::string Curve::word() const {
  const bool signs = reverses();
  std::string w;
  for (const CurveSegment& s : segments) {
    w += s.steer > 0 ? 'L' : (s.steer < 0 ? 'R' : 'S');
    if (signs) w += s.length_m < 0.0 ? '-' : '+';
  }
  return w;
}

std::vector<Curve> dubins_curves(const Pose2D& from, const Pose2D& to, double radius_m) {
  check(from, to, radius_m, "dubins_curves");
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / radius_m;
  const double theta = d > 0.0 ? mod2pi(std::atan2(dy, dx)) : 0.0;
  const double a = mod2pi(from.yaw_rad - theta), b = mod2pi(to.yaw_rad - theta);
  std::vector<Curve> curves;
  for (const Word& w : dubins_words(d, a, b)) {
    if (!w.ok) continue;
    Curve c;
    c.radius_m = radius_m;
    const int steers[3] = {w.s0, w.s1, w.s2};
    const double lengths[3] = {w.t, w.p, w.q};
    for (int k = 0; k < 3; ++k) {
      if (lengths[k] * radius_m > 1e-12) c.segments.push_back({steers[k], lengths[k] * radius_m});
    }
    curves.push_back(std::move(c));
  }
  std::stable_sort(curves.begin(), curves.end(),
                   [](const Curve& x, const Curve& y) { return x.length_m() < y.length_m(); });
  return curves;
}

Curve reeds_shepp_curve(const Pose2D& from, const Pose2D& to, double radius_m) {
  check(from, to, radius_m, "reeds_shepp_curve");
  using Space = ompl::base::ReedsSheppStateSpace;
  Space space(radius_m);
  auto* a = space.allocState()->as<Space::StateType>();
  auto* b = space.allocState()->as<Space::StateType>();
  a->setXY(from.x, from.y);
  a->setYaw(from.yaw_rad);
  b->setXY(to.x, to.y);
  b->setYaw(to.yaw_rad);
  const Space::ReedsSheppPath path = space.reedsShepp(a, b);
  space.freeState(a);
  space.freeState(b);
  Curve c;
  c.radius_m = radius_m;
  for (int k = 0; k < 5; ++k) {
    const double len = path.length_[k] * radius_m;  // OMPL's lengths are in units of the radius
    if (path.type_[k] == Space::RS_NOP || std::abs(len) <= 1e-12) continue;
    const int steer = path.type_[k] == Space::RS_LEFT ? 1 : (path.type_[k] == Space::RS_RIGHT ? -1 : 0);
    c.segments.push_back({steer, len});
  }
  return c;
}

Pose2D curve_end(const Curve& curve, const Pose2D& from) {
  Pose2D p = from;
  for (const CurveSegment& s : curve.segments) p = drive(p, s.steer, s.length_m, curve.radius_m);
  return p;
}

std::vector<Pose2D> sample_curve(const Curve& curve, const Pose2D& from, double step_m,
                                 std::vector<signed char>* direction) {
  if (!(step_m > 0.0)) throw std::invalid_argument("sample_curve: step_m must be positive");
  std::vector<Pose2D> out{from};
  if (direction) direction->assign(1, curve.segments.empty() || curve.segments[0].length_m >= 0 ? 1 : -1);
  Pose2D p = from;
  for (const CurveSegment& s : curve.segments) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(s.length_m) / step_m - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      out.push_back(drive(p, s.steer, s.length_m * k / n, curve.radius_m));
      if (direction) direction->push_back(s.length_m < 0.0 ? -1 : 1);
    }
    p = out.back();
  }
  return out;
}

}  // namespace agronav
