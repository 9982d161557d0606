// SPDX-License-Identifier: Apache-2.0
// agronav's own segment tests and edge index next to Boost.Geometry (which comes with PCL), on
// the default synthetic orchard's map, in the same run:
//  1. segment against tree rows: agronav::segment_hits_polyline (the graph's line-of-sight test)
//     against boost::geometry::intersects(segment, linestring), on random segments;
//  2. nearest graph edge: agronav::EdgeIndex (a bucket grid) against a boost::geometry R-tree
//     of the same usable edges, on random points.
// Prints the median of 5 repetitions of each, the ratio Boost / agronav, and whether the answers
// agree. Built with -DAGRONAV_BUILD_BENCHMARKS=ON:  build/agronav_bench_geometry
#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <chrono>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/eval/synthetic.hpp"
#include "agronav/mapping/orchard_map.hpp"
#include "agronav/planning/edge_index.hpp"
#include "agronav/planning/grid_leg.hpp"
#include "agronav/planning/route_graph.hpp"

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::d2::point_xy<double>;
using BSegment = bg::model::segment<BPoint>;
using BLine = bg::model::linestring<BPoint>;

namespace {

template <typename F>
double median_ms(F&& f) {
  std::vector<double> ms;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  std::nth_element(ms.begin(), ms.begin() + 2, ms.end());
  return ms[2];
}

BPoint bp(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace

int main() {
  using namespace agronav;
  const SyntheticOrchard orchard = simulate_orchard(orchard_preset("default"));
  const OrchardMap map = build_map(orchard.cloud);
  const GridGeometry& geo = map.cost.geometry;
  std::mt19937 rng(1);
  const double w = geo.width * geo.resolution_m, h = geo.height * geo.resolution_m;
  std::uniform_real_distribution<double> ux(geo.origin_x_m, geo.origin_x_m + w);
  std::uniform_real_distribution<double> uy(geo.origin_y_m, geo.origin_y_m + h);
  std::uniform_real_distribution<double> ulen(0.2, 10.0), uang(-3.14159, 3.14159);

  // 1. Segments against the rows.
  constexpr int kSegments = 200000;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segs;
  for (int i = 0; i < kSegments; ++i) {
    const Eigen::Vector2d a(ux(rng), uy(rng));
    const double len = ulen(rng), ang = uang(rng);
    segs.emplace_back(a, a + len * Eigen::Vector2d(std::cos(ang), std::sin(ang)));
  }
  std::vector<BLine> blines;
  for (const TreeRow& r : map.rows) {
    BLine l;
    for (const auto& p : r.line) l.push_back(bp(p));
    blines.push_back(l);
  }
  std::vector<char> ours(segs.size()), theirs(segs.size());
  const double own_ms = median_ms([&] {
    for (std::size_t i = 0; i < segs.size(); ++i) {
      bool hit = false;
      for (const TreeRow& r : map.rows) {
        hit = hit || segment_hits_polyline(segs[i].first, segs[i].second, r.line);
      }
      ours[i] = hit;
    }
  });
  const double boost_ms = median_ms([&] {
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const BSegment s(bp(segs[i].first), bp(segs[i].second));
      bool hit = false;
      for (const BLine& l : blines) hit = hit || bg::intersects(s, l);
      theirs[i] = hit;
    }
  });
  int disagree = 0, hits = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    disagree += ours[i] != theirs[i];
    hits += ours[i];
  }
  std::printf("segment vs %zu tree rows, %d random segments (%d hit a row)\n", map.rows.size(),
              kSegments, hits);
  std::printf("  agronav segment_hits_polyline  %8.2f ms\n", own_ms);
  std::printf("  boost::geometry::intersects    %8.2f ms   ratio boost/agronav %.2f, %d disagree\n",
              boost_ms, boost_ms / own_ms, disagree);

  // 2. Nearest usable edge of the route graph.
  const GridLegPlanner grid(map.cost, {}, {}, true);
  const RouteGraph rg(map.graph, grid);
  const TopoGraph& g = rg.graph();
  constexpr int kPoints = 100000;
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < kPoints; ++i) pts.emplace_back(ux(rng), uy(rng));
  using Value = std::pair<BSegment, int>;
  const double own_build = median_ms([&] { const EdgeIndex index(rg); });
  const EdgeIndex index(rg);
  std::vector<Value> values;
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    if (!rg.usable(static_cast<int>(e))) continue;
    values.emplace_back(BSegment(bp(g.nodes[g.edges[e].a]), bp(g.nodes[g.edges[e].b])),
                        static_cast<int>(e));
  }
  const double boost_build =
      median_ms([&] { const bgi::rtree<Value, bgi::quadratic<16>> t(values); });
  const bgi::rtree<Value, bgi::quadratic<16>> tree(values);
  // Points anywhere on the grid, and points within 3 m of a graph node (where a robot asks).
  std::vector<Eigen::Vector2d> near;
  std::uniform_int_distribution<std::size_t> un(0, g.nodes.size() - 1);
  std::uniform_real_distribution<double> uoff(-3.0, 3.0);
  for (int i = 0; i < kPoints; ++i) {
    near.push_back(g.nodes[un(rng)] + Eigen::Vector2d(uoff(rng), uoff(rng)));
  }
  std::printf("nearest of %zu usable edges (index build: agronav %.2f ms, boost R-tree %.2f ms)\n",
              values.size(), own_build, boost_build);
  for (const auto& [name, queries] : {std::pair<const char*, const std::vector<Eigen::Vector2d>*>{
                                          "anywhere on the grid", &pts},
                                      {"within 3 m of a node", &near}}) {
    std::vector<double> d_own(queries->size()), d_boost(queries->size());
    const double snap_ms = median_ms([&] {
      for (std::size_t i = 0; i < queries->size(); ++i) {
        const auto s = index.snap((*queries)[i], 1e9);
        d_own[i] = s.empty() ? -1.0 : s.front().distance;
      }
    });
    const double rtree_ms = median_ms([&] {
      std::vector<Value> out;
      for (std::size_t i = 0; i < queries->size(); ++i) {
        out.clear();
        tree.query(bgi::nearest(bp((*queries)[i]), 1), std::back_inserter(out));
        d_boost[i] = out.empty() ? -1.0 : bg::distance(bp((*queries)[i]), out.front().first);
      }
    });
    int differ = 0;
    for (std::size_t i = 0; i < queries->size(); ++i) {
      differ += std::abs(d_own[i] - d_boost[i]) > 1e-9;
    }
    std::printf("  %d points %s: EdgeIndex::snap %7.2f ms, R-tree nearest %7.2f ms, ratio "
                "boost/agronav %.2f, %d nearest distances differ\n",
                kPoints, name, snap_ms, rtree_ms, rtree_ms / snap_ms, differ);
  }
  return 0;
}
