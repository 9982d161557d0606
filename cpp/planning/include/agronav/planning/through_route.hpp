// SPDX-License-Identifier: Apache-2.0
// The through route: a route along the route graph through snap points in order that never
// reverses inside a chain. At every point the route goes on in the direction it arrived, and the
// direction of travel at each point is chosen (dynamic programming over the two directions of
// each point's chain) so that the whole route is shortest.
#pragma once

#include <vector>

#include "agronav/core/types.hpp"
#include "agronav/planning/edge_index.hpp"
#include "agronav/planning/route_graph.hpp"

namespace agronav {

/// The direction of travel along a point's chain: +1 from its node u towards v, −1 the other way,
/// 0 either.
using ChainDirection = int;

/// The direction along the chain of snap `s` that a heading of `yaw_rad` follows: ±1 when the
/// heading is within 60° of the chain's tangent there (or its reverse), 0 otherwise.
ChainDirection direction_of_heading(const RouteGraph& graph, const Snap& s, double yaw_rad);

/// The shortest route from points[0] through every point in order to the last one that never
/// reverses inside a chain (it may loop around to pass a point again in the same direction);
/// `dirs[i]` (same size as points, or empty) fixes the direction at point i when non-zero.
/// False when no such route exists (e.g. a dead end) — the caller then has to reverse somewhere.
bool through_route(const RouteGraph& graph, const std::vector<Snap>& points,
                   const std::vector<ChainDirection>& dirs, Polyline2D* out);

}  // namespace agronav
