// SPDX-License-Identifier: Apache-2.0
// Writes small PCD seeds in the three data kinds and a PLY seed into the directory argv[1]: the
// fuzz targets start from files like those PCL and agronav write.
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int i = 0; i < 24; ++i) {
    cloud.push_back(pcl::PointXYZI(0.5f * i, std::sin(0.3f * i), 0.1f * i, 1.0f));
  }
  cloud.width = 6;
  cloud.height = 4;
  pcl::PCDWriter pcd;
  pcd.writeASCII(dir + "/xyzi_ascii.pcd", cloud);
  pcd.writeBinary(dir + "/xyzi_binary.pcd", cloud);
  pcd.writeBinaryCompressed(dir + "/xyzi_compressed.pcd", cloud);
  pcl::PLYWriter ply;
  ply.write(dir + "/xyzi_ascii.ply", cloud, false);
  ply.write(dir + "/xyzi_binary.ply", cloud, true);
  return 0;
}
