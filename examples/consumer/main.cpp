// SPDX-License-Identifier: Apache-2.0
// Uses an installed agronav through find_package(agronav): reads a Nav2 map or a cloud given on
// the command line and prints what it holds. Exit 0 on success, 2 on bad input.
#include <agronav/io.hpp>
#include <agronav/version.hpp>
#include <iostream>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
  std::cout << "agronav " << agronav::version() << "\n";
  if (argc < 2) return 0;
  const std::string path = argv[1];
  try {
    if (path.size() > 5 && path.substr(path.size() - 5) == ".yaml") {
      const agronav::OccupancyGrid grid = agronav::read_nav2_map(path);
      const agronav::OccupancyStats s = agronav::occupancy_stats(grid);
      std::cout << "map " << grid.geometry.width << "x" << grid.geometry.height << " cells, "
                << 100.0 * s.occupied << " % occupied\n";
    } else {
      const agronav::PointCloud cloud = agronav::read_cloud(path);
      std::cout << "cloud " << cloud.rows() << " points\n";
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
