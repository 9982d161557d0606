// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <vector>

namespace agronav {

/// N×3 points in the map frame [m], z up. Row-major, so an (N, 3) float32 numpy array maps onto
/// it without a copy.
using PointCloud = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A planar pose in the map frame: position [m] and heading [rad], counter-clockwise from +x.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw_rad = 0.0;
};

/// An open polyline in the map frame [m].
using Polyline2D = std::vector<Eigen::Vector2d>;

}  // namespace agronav
