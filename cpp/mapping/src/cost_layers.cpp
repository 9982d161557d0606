// SPDX-License-Identifier: Apache-2.0
#include "agronav/mapping/cost_layers.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace agronav {

void draw_row_walls(const std::vector<TreeRow>& rows, CostMap* cost) {
  const GridGeometry& g = cost->geometry;
  const double step = 0.5 * g.resolution_m;
  for (const TreeRow& row : rows) {
    for (std::size_t i = 1; i < row.line.size(); ++i) {
      const Eigen::Vector2d a = row.line[i - 1], b = row.line[i];
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
        const auto cell = g.world_to_cell(p.x(), p.y());
        if (!cell) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (g.in_bounds(cell->x() + dx, cell->y() + dy)) {
              cost->at(cell->x() + dx, cell->y() + dy) = cost::kLethal;
            }
          }
        }
      }
    }
  }
}

std::vector<float> lethal_distance_m(const CostMap& cost) {
  const GridGeometry& g = cost.geometry;
  cv::Mat free(g.height, g.width, CV_8UC1);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      free.at<std::uint8_t>(r, c) = cost.at(c, r) == cost::kLethal ? 0 : 255;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  std::vector<float> out(g.size());
  const float res = static_cast<float>(g.resolution_m);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) out[g.index(c, r)] = dist.at<float>(r, c) * res;
  }
  return out;
}

void inflate_inscribed(const std::vector<float>& distance, double robot_radius_m, CostMap* cost) {
  if (!(robot_radius_m > 0.0)) return;
  for (std::size_t i = 0; i < cost->data.size(); ++i) {
    std::uint8_t& v = cost->data[i];
    if (v < cost::kInscribed && distance[i] <= robot_radius_m) v = cost::kInscribed;
  }
}

std::string NarrowCorridor::describe(const TopoGraph& graph, double robot_radius_m) const {
  std::ostringstream os;
  const Corridor& c = graph.corridors[static_cast<std::size_t>(corridor)];
  os << "corridor " << corridor << " (rows " << c.row_a << " and " << c.row_b
     << ") is narrower than the robot: " << clearance_m << " m from its centerline at ("
     << where.x() << ", " << where.y() << ") to an obstacle, robot radius " << robot_radius_m
     << " m";
  return os.str();
}

std::vector<NarrowCorridor> narrow_corridors(const TopoGraph& graph, const CostMap& cost,
                                             const std::vector<float>& distance,
                                             double robot_radius_m) {
  std::vector<NarrowCorridor> out;
  if (!(robot_radius_m > 0.0)) return out;
  for (std::size_t ci = 0; ci < graph.corridors.size(); ++ci) {
    NarrowCorridor worst;
    worst.corridor = static_cast<int>(ci);
    worst.clearance_m = robot_radius_m;
    for (const int n : graph.corridors[ci].nodes) {
      const Eigen::Vector2d p = graph.nodes[static_cast<std::size_t>(n)];
      const auto cell = cost.geometry.world_to_cell(p.x(), p.y());
      if (!cell) continue;
      const double d = distance[cost.geometry.index(cell->x(), cell->y())];
      if (d < worst.clearance_m) {
        worst.clearance_m = d;
        worst.where = p;
      }
    }
    if (worst.clearance_m < robot_radius_m) out.push_back(worst);
  }
  return out;
}

double unknown_length_m(const CostMap& cost, const Polyline2D& line) {
  const GridGeometry& geo = cost.geometry;
  const double step = 0.5 * geo.resolution_m;
  double len = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const double seg = (line[i] - line[i - 1]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(seg / step)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = line[i - 1] + (line[i] - line[i - 1]) * ((k + 0.5) / n);
      const auto c = geo.world_to_cell(p.x(), p.y());
      if (c && cost.data[geo.index(c->x(), c->y())] == cost::kUnknown) len += seg / n;
    }
  }
  return len;
}

}  // namespace agronav
