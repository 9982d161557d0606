// SPDX-License-Identifier: Apache-2.0
// Orchard layouts with known rows for the row and graph tests: trunk positions and the truth.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "agronav/mapping/trunks.hpp"
#include "agronav/core/types.hpp"

namespace agronav::test {

/// One block of rows: straight (curve_radius 0) or concentric arcs.
struct BlockLayout {
  int rows = 8;
  int trees = 40;
  double row_spacing = 4.0;
  double tree_spacing = 2.5;
  double heading = 0.0;                              ///< row direction [rad]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< first tree of the first row
  double curve_radius = 0.0;  ///< radius of the first row's arc [m]; rows go outwards
};

/// A block with the given heading [rad], first tree, row and tree spacing [m], counts and first
/// row's arc radius [m] (0: straight).
inline BlockLayout block(double heading, Eigen::Vector2d origin = Eigen::Vector2d::Zero(),
                         double row_sp = 4.0, double tree_sp = 2.5, int rows = 8, int trees = 40,
                         double radius = 0.0) {
  BlockLayout b;
  b.heading = heading;
  b.origin = origin;
  b.row_spacing = row_sp;
  b.tree_spacing = tree_sp;
  b.rows = rows;
  b.trees = trees;
  b.curve_radius = radius;
  return b;
}

struct Layout {
  std::vector<Trunk> trunks;
  std::vector<int> truth_row;    ///< global true row of each trunk, −1 for false trunks
  std::vector<int> truth_index;  ///< position index along its row
  struct Row {
    int block;
    Polyline2D line;  ///< through every position (kept or not), dense for arcs
    Eigen::Vector2d arc_center = Eigen::Vector2d::Zero();
    double arc_radius = 0.0;  ///< 0: straight
  };
  std::vector<Row> rows;
  std::vector<BlockLayout> blocks;

  /// Position j of row r of block b.
  static Eigen::Vector2d position(const BlockLayout& b, int r, int j) {
    const Eigen::Vector2d u(std::cos(b.heading), std::sin(b.heading));
    const Eigen::Vector2d n(-u.y(), u.x());
    if (b.curve_radius <= 0.0) return b.origin + j * b.tree_spacing * u + r * b.row_spacing * n;
    // Arcs about a center on the −n side; row r has radius R + r·spacing, trees at equal angles.
    const Eigen::Vector2d c = b.origin - b.curve_radius * n;
    const double rad = b.curve_radius + r * b.row_spacing;
    const double ang = j * b.tree_spacing / b.curve_radius;  // same angular step for every row
    const Eigen::Vector2d d0 = (b.origin - c).normalized();
    const Eigen::Vector2d v(std::cos(-ang) * d0.x() - std::sin(-ang) * d0.y(),
                            std::sin(-ang) * d0.x() + std::cos(-ang) * d0.y());
    return c + rad * v;
  }
  static Eigen::Vector2d arc_center(const BlockLayout& b) {
    const Eigen::Vector2d u(std::cos(b.heading), std::sin(b.heading));
    return b.origin - b.curve_radius * Eigen::Vector2d(-u.y(), u.x());
  }
};

/// Options for thinning and disturbing a layout.
struct Disturbance {
  double density = 1.0;      ///< fraction of positions kept (the first and last tree always kept)
  int gap_length = 0;        ///< a run of this many missing trees in every row (0: none)
  double noise = 0.0;        ///< std. dev. of the trunk positions [m]
  bool false_trunk = false;  ///< one trunk midway between the first two rows of block 0
  unsigned seed = 7;
};

inline Layout make_layout(const std::vector<BlockLayout>& blocks, const Disturbance& d) {
  Layout L;
  L.blocks = blocks;
  std::mt19937 rng(d.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const auto& b = blocks[bi];
    for (int r = 0; r < b.rows; ++r) {
      Layout::Row row;
      row.block = static_cast<int>(bi);
      if (b.curve_radius > 0.0) {
        row.arc_center = Layout::arc_center(b);
        row.arc_radius = b.curve_radius + r * b.row_spacing;
        // Dense points along the arc between the first and last position.
        const int m = 20 * (b.trees - 1);
        for (int s = 0; s <= m; ++s) {
          const double j = static_cast<double>(s) / 20.0;
          const Eigen::Vector2d c = row.arc_center;
          const Eigen::Vector2d d0 = (b.origin - c).normalized();
          const double ang = j * b.tree_spacing / b.curve_radius;
          const Eigen::Vector2d v(std::cos(-ang) * d0.x() - std::sin(-ang) * d0.y(),
                                  std::sin(-ang) * d0.x() + std::cos(-ang) * d0.y());
          row.line.push_back(c + row.arc_radius * v);
        }
      } else {
        row.line = {Layout::position(b, r, 0), Layout::position(b, r, b.trees - 1)};
      }
      const int global_row = static_cast<int>(L.rows.size());
      L.rows.push_back(row);
      const int gap_start =
          d.gap_length > 0 ? 5 + (r * 7) % std::max(1, b.trees - 10 - d.gap_length) : -1;
      for (int j = 0; j < b.trees; ++j) {
        const bool end = j == 0 || j == b.trees - 1;
        if (!end && gap_start >= 0 && j >= gap_start && j < gap_start + d.gap_length) continue;
        if (!end && uni(rng) >= d.density) continue;
        Trunk t;
        t.center_m = Layout::position(b, r, j) + d.noise * Eigen::Vector2d(gauss(rng), gauss(rng));
        t.radius_m = 0.1;
        t.points = 50;
        L.trunks.push_back(t);
        L.truth_row.push_back(global_row);
        L.truth_index.push_back(j);
      }
    }
  }
  if (d.false_trunk) {
    const auto& b = blocks.front();
    Trunk t;
    t.center_m = 0.5 * (Layout::position(b, 0, b.trees / 2) + Layout::position(b, 1, b.trees / 2)) +
                 Eigen::Vector2d(0.3, 0.2);
    t.radius_m = 0.1;
    L.trunks.push_back(t);
    L.truth_row.push_back(-1);
    L.truth_index.push_back(-1);
  }
  return L;
}

/// Distance from a point to a polyline segment chain.
inline double dist_to_polyline(const Eigen::Vector2d& p, const Polyline2D& line,
                               double* along = nullptr) {
  double best = 1e300, best_s = 0.0, acc = 0.0;
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Eigen::Vector2d a = line[k], ab = line[k + 1] - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::min(1.0, std::max(0.0, (p - a).dot(ab) / l2)) : 0.0;
    const double d = (p - (a + t * ab)).norm();
    if (d < best) {
      best = d;
      best_s = acc + t * std::sqrt(l2);
    }
    acc += std::sqrt(l2);
  }
  if (along) *along = best_s;
  return best;
}

inline bool seg_intersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                          const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
  auto cr = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  const Eigen::Vector2d r = p2 - p1, s = q2 - q1;
  const double den = cr(r, s);
  if (std::abs(den) < 1e-12) return false;
  const double t = cr(q1 - p1, s) / den, u = cr(q1 - p1, r) / den;
  return t >= 0 && t <= 1 && u >= 0 && u <= 1;
}

}  // namespace agronav::test
