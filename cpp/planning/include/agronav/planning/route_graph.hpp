// SPDX-License-Identifier: Apache-2.0
// The route graph: the map's topological graph as the planner searches it. Edges through an
// obstacle cell are left out, blocked stretches are bridged on the cost map, and every run of
// degree-2 nodes is contracted into one chain, so Dijkstra settles junctions only.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agronav/core/types.hpp"
#include "agronav/mapping/graph.hpp"
#include "agronav/planning/grid_leg.hpp"

namespace agronav {

class RouteGraph {
 public:
  /// A run of graph edges between two junction nodes (or a loop), with its points and the arc
  /// length of each point from u.
  struct Chain {
    int u = -1, v = -1;
    double length = 0.0;
    Polyline2D pts;         ///< from u to v
    std::vector<double> s;  ///< arc length of each point from u [m]
  };

  /// Checks every edge against the cost map under the grid planner's obstacle model, bridges
  /// blocked stretches by Theta* paths computed once, and contracts the chains. Throws
  /// std::invalid_argument for a node that is not finite or an edge naming a missing node or
  /// joining a node to itself. The graph must outlive the RouteGraph.
  RouteGraph(const TopoGraph& graph, const GridLegPlanner& grid);

  const TopoGraph& graph() const { return graph_; }
  /// Whether graph edge e is routed over (it touches no blocked cell).
  bool usable(int e) const { return edge_ok_[e] != 0; }
  std::size_t usable_edges() const { return n_usable_; }
  /// Some connector edge is routed over unknown cells: the map joined its parts across ground
  /// the survey did not see, and the grid planner lets legs cross it (retries_unknown).
  bool crosses_unknown() const { return crosses_unknown_; }
  /// Connected component of a graph node (bridges included).
  int component(int node) const { return component_[node]; }

  const std::vector<Chain>& chains() const { return chains_; }
  /// The chain a usable edge lies on.
  int chain_of(int e) const { return edge_chain_[e]; }
  /// Position along its chain of the point at fraction t of edge e from its node a [m].
  double chain_position(int e, double t) const;
  /// Appends the points of chain ci strictly between positions s0 and s1 (either order), then
  /// the point at s1.
  void append_chain(int ci, double s0, double s1, Polyline2D* out) const;

  /// The chain graph as CSR over node ids: arcs k in [offset(u), offset(u + 1)) lead from u to
  /// head(k) along chain chain_of_arc(k), of length weight(k).
  int offset(int u) const { return offsets_[u]; }
  int head(int k) const { return nbr_[k]; }
  int chain_of_arc(int k) const { return nbr_chain_[k]; }
  double weight(int k) const { return weight_[k]; }
  /// The node whose CSR row holds arc k.
  int tail(int k) const;

 private:
  struct Arc {
    int a, b;
    double w;
    int id;  ///< graph edge id, or edges.size() + i for bridge i
  };
  struct Bridge {
    int from;
    Polyline2D line;
  };
  void check_nodes_and_edges() const;
  std::vector<Arc> usable_arcs(const GridLegPlanner& grid);
  void add_bridges(const GridLegPlanner& grid, std::vector<Arc>* arcs);
  void build_csr(const std::vector<Arc>& arcs);
  void label_components();
  void contract_chains();
  void walk_chain(int u, int k, const std::vector<char>& junction, std::vector<char>* used);
  void chains_to_csr();

  const TopoGraph& graph_;
  std::vector<char> edge_ok_;
  std::size_t n_usable_ = 0;
  bool crosses_unknown_ = false;
  std::vector<int> component_;
  std::vector<Bridge> bridges_;
  std::vector<Chain> chains_;
  std::vector<int> edge_chain_;  ///< chain of each usable edge
  std::vector<double> edge_sa_;  ///< chain position of the edge's node a
  std::vector<int> edge_dir_;    ///< +1: node b lies further along the chain
  std::vector<int> offsets_, nbr_, nbr_chain_;
  std::vector<double> weight_;
};

}  // namespace agronav
