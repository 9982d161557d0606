// SPDX-License-Identifier: Apache-2.0
// Shortest curves of bounded curvature between two poses: Dubins (forward only, every one of the
// six words) and Reeds–Shepp (forward and reverse, OMPL's ReedsSheppStateSpace), as sequences of
// arcs of the turning radius and straight pieces that can be sampled into poses.
#pragma once

#include <string>
#include <vector>

#include "agronav/core/types.hpp"

namespace agronav {

/// One piece of a curve: an arc of the curve's radius (steer +1 turns left, −1 right) or a
/// straight piece (steer 0), driven forward (length_m > 0) or in reverse (length_m < 0).
struct CurveSegment {
  int steer = 0;
  double length_m = 0.0;  ///< signed: negative in reverse [m]
};

/// A curve of pieces of one turning radius, from a start pose.
struct Curve {
  std::vector<CurveSegment> segments;
  double radius_m = 0.0;

  /// The distance driven, forward and reverse [m].
  double length_m() const;
  /// Whether some piece is driven in reverse.
  bool reverses() const;
  /// Its word, e.g. "LSR" or "L-R+L" (a sign before each piece once the curve reverses).
  std::string word() const;
};

/// The feasible Dubins curves (LSL, RSR, LSR, RSL, RLR, LRL) from `from` to `to` for a turning
/// radius, shortest first: the first one is the shortest forward-only path, the others the ways
/// round when it is blocked. Throws std::invalid_argument for a radius that is not positive or a
/// pose that is not finite.
std::vector<Curve> dubins_curves(const Pose2D& from, const Pose2D& to, double radius_m);

/// The shortest Reeds–Shepp curve (OMPL's ReedsSheppStateSpace) from `from` to `to`. Throws
/// std::invalid_argument as dubins_curves does.
Curve reeds_shepp_curve(const Pose2D& from, const Pose2D& to, double radius_m);

/// Where the curve ends when driven from `from`.
Pose2D curve_end(const Curve& curve, const Pose2D& from);

/// The curve driven from `from`, sampled at most step_m apart (each piece in equal steps, its
/// ends included once): the robot's pose (yaw its heading, also in reverse) and, in *direction
/// when given, +1 or −1 for the way each pose is driven into (the first pose takes its piece's).
std::vector<Pose2D> sample_curve(const Curve& curve, const Pose2D& from, double step_m,
                                 std::vector<signed char>* direction = nullptr);

}  // namespace agronav
