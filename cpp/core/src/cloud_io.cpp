// SPDX-License-Identifier: Apache-2.0
// Point-cloud files through PCL's readers and writers. PCL types stay inside this file.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "agronav/core/io.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("cloud file '" + path + "': " + what);
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void check_readable(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (!fs::is_regular_file(path, ec)) fail(path, "not a regular file");
}

struct Blob {
  pcl::PCLPointCloud2 cloud;
  std::string format;
};

// Reads any supported file into PCL's untyped cloud, checking that the body holds every point
// the header claims.
Blob read_blob(const std::string& path) {
  check_readable(path);
  const std::string ext = lower_extension(path);
  Blob blob;
  if (ext == ".pcd") {
    pcl::PCDReader reader;
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int pcd_version = 0;
    int data_type = 0;
    unsigned int data_idx = 0;
    if (reader.readHeader(path, header, origin, orientation, pcd_version, data_type, data_idx) <
        0) {
      fail(path, "unreadable PCD header");
    }
    const std::size_t claimed = static_cast<std::size_t>(header.width) * header.height;
    blob.format = data_type == 0   ? "pcd/ascii"
                  : data_type == 1 ? "pcd/binary"
                                   : "pcd/binary_compressed";
    if (data_type == 1) {
      // PCL maps the body without checking its length against POINTS for every version.
      const auto need = static_cast<std::uintmax_t>(data_idx) + claimed * header.point_step;
      if (fs::file_size(path) < need) {
        fail(path, "truncated: the header claims " + std::to_string(claimed) + " points (" +
                       std::to_string(need) + " bytes) but the file has " +
                       std::to_string(fs::file_size(path)) + " bytes");
      }
    }
    if (reader.read(path, blob.cloud) < 0) fail(path, "corrupt or truncated PCD body");
    const std::size_t got =
        blob.cloud.data.size() / std::max<std::size_t>(1, blob.cloud.point_step);
    if (got < claimed || static_cast<std::size_t>(blob.cloud.width) * blob.cloud.height < claimed) {
      fail(path, "truncated: the header claims " + std::to_string(claimed) +
                     " points, the data holds " +
                     std::to_string(std::min<std::size_t>(
                         got, std::size_t(blob.cloud.width) * blob.cloud.height)));
    }
  } else if (ext == ".ply") {
    pcl::PLYReader reader;
    if (reader.read(path, blob.cloud) < 0) fail(path, "corrupt or truncated PLY file");
    blob.format = "ply";
  } else {
    fail(path, "unsupported extension '" + ext + "' (expected .pcd or .ply)");
  }
  return blob;
}

struct XyzLayout {
  std::uint32_t offset[3];
  std::uint8_t datatype[3];
};

XyzLayout find_xyz(const std::string& path, const pcl::PCLPointCloud2& cloud) {
  XyzLayout layout{};
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    auto it = std::find_if(cloud.fields.begin(), cloud.fields.end(),
                           [&](const pcl::PCLPointField& f) { return f.name == names[k]; });
    if (it == cloud.fields.end()) fail(path, std::string("no '") + names[k] + "' field");
    if (it->datatype != pcl::PCLPointField::FLOAT32 &&
        it->datatype != pcl::PCLPointField::FLOAT64) {
      fail(path, std::string("field '") + names[k] + "' is not float32 or float64");
    }
    layout.offset[k] = it->offset;
    layout.datatype[k] = it->datatype;
  }
  return layout;
}

inline double read_coord(const std::uint8_t* p, std::uint8_t datatype) {
  if (datatype == pcl::PCLPointField::FLOAT32) {
    float f;
    std::memcpy(&f, p, sizeof f);
    return f;
  }
  double d;
  std::memcpy(&d, p, sizeof d);
  return d;
}

PointCloud to_points(const std::string& path, const pcl::PCLPointCloud2& c, std::size_t* dropped) {
  const XyzLayout xyz = find_xyz(path, c);
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  PointCloud out(static_cast<Eigen::Index>(n), 3);
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* base = c.data.data() + i * c.point_step;
    const double x = read_coord(base + xyz.offset[0], xyz.datatype[0]);
    const double y = read_coord(base + xyz.offset[1], xyz.datatype[1]);
    const double z = read_coord(base + xyz.offset[2], xyz.datatype[2]);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    out.row(kept++) << static_cast<float>(x), static_cast<float>(y), static_cast<float>(z);
  }
  if (dropped) *dropped = n - static_cast<std::size_t>(kept);
  out.conservativeResize(kept, 3);
  return out;
}

}  // namespace

PointCloud read_cloud(const std::string& path, std::size_t* dropped) {
  return to_points(path, read_blob(path).cloud, dropped);
}

CloudInfo inspect_cloud(const std::string& path) {
  const Blob blob = read_blob(path);
  CloudInfo info;
  info.format = blob.format;
  info.points = static_cast<std::size_t>(blob.cloud.width) * blob.cloud.height;
  for (const auto& f : blob.cloud.fields) info.fields.push_back(f.name);
  const PointCloud pts = to_points(path, blob.cloud, nullptr);
  info.finite_points = static_cast<std::size_t>(pts.rows());
  if (pts.rows() > 0) {
    info.min = pts.colwise().minCoeff().transpose().cast<double>();
    info.max = pts.colwise().maxCoeff().transpose().cast<double>();
  }
  return info;
}

void write_cloud_pcd(const std::string& path, const PointCloud& cloud, bool ascii) {
  pcl::PointCloud<pcl::PointXYZ> pc;
  pc.resize(static_cast<std::size_t>(cloud.rows()));
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    pc[static_cast<std::size_t>(i)] = pcl::PointXYZ(cloud(i, 0), cloud(i, 1), cloud(i, 2));
  }
  pc.width = static_cast<std::uint32_t>(pc.size());
  pc.height = 1;
  pcl::PCDWriter writer;
  const int rc = ascii ? writer.writeASCII(path, pc) : writer.writeBinary(path, pc);
  if (rc < 0) throw std::runtime_error("cannot write cloud file '" + path + "'");
}

}  // namespace agronav
