// SPDX-License-Identifier: Apache-2.0
// The route search: Dijkstra over the route graph's chains between two sets of snap points.
#pragma once

#include <cstddef>
#include <vector>

#include "agronav/core/types.hpp"
#include "agronav/planning/edge_index.hpp"
#include "agronav/planning/route_graph.hpp"

namespace agronav {

/// The shortest route along the graph (edge weight = length) from any of the `from` snap points
/// to any of the `to` ones, entered as virtual nodes on their chains; Dijkstra with early exit,
/// on per-thread scratch (safe to call from several threads at once). On success *out is the
/// route from the chosen source point to the chosen target point and *to_index the target's
/// index in `to`; returns false when no target is reachable.
bool shortest_route(const RouteGraph& graph, const std::vector<Snap>& from,
                    const std::vector<Snap>& to, Polyline2D* out, std::size_t* to_index);

}  // namespace agronav
