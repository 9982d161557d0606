// SPDX-License-Identifier: Apache-2.0
// The edge index: a uniform bucket grid over the route graph's usable edges, for snapping a
// query point to its nearest edges.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "agronav/planning/route_graph.hpp"

namespace agronav {

/// The nearest point of the graph to a query: on edge `edge` at fraction t from its node a.
struct Snap {
  int edge = -1;
  double t = 0.0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double distance = std::numeric_limits<double>::infinity();
};

class EdgeIndex {
 public:
  /// Points within this of the nearest edge point count as ties (overlapping or parallel edges).
  static constexpr double kSnapTie_m = 0.05;

  /// About two usable edges per bucket on average, buckets of at least 0.5 m. The route graph
  /// must outlive the index.
  explicit EdgeIndex(const RouteGraph& graph);

  /// The nearest point on the nearest usable edge within max_distance_m, and every other edge
  /// point within kSnapTie_m of that distance, best first, at most 8; empty when none is that
  /// near.
  std::vector<Snap> snap(const Eigen::Vector2d& p, double max_distance_m) const;

  /// snap_along keeps the edges within 30° of its direction (cos 30°).
  static constexpr double kAlongCos = 0.866;

  /// The nearest point within max_distance_m on a usable edge that runs within 30° of `dir`
  /// (either way along it); an empty Snap (edge −1) when there is none. A corridor's centerline
  /// counts, a headland edge that runs 60° across towards the next corridor does not.
  Snap snap_along(const Eigen::Vector2d& p, const Eigen::Vector2d& dir,
                  double max_distance_m) const;

 private:
  template <typename Keep>
  void scan_rings(const Eigen::Vector2d& p, double max_d, Keep&& keep, Snap* best,
                  std::vector<Snap>* found) const;
  int bucket_x(double x) const;
  int bucket_y(double y) const;
  template <typename F>
  void for_buckets(int e, F&& f) const;
  template <typename Keep>
  void scan_bucket(int x, int y, const Eigen::Vector2d& p, double max_d, Keep&& keep, Snap* best,
                   std::vector<Snap>* found) const;

  const RouteGraph& graph_;
  double bucket_m_ = 1.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int bx_ = 0, by_ = 0;
  std::vector<int> offsets_, edges_;
};

}  // namespace agronav
