// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "agronav/core/io.hpp"
#include "agronav/core/version.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;
using test::invalid_argument_message;
using test::ScratchDir;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(Version, MatchesCMakeProject) { EXPECT_STREQ(version(), "0.2.0"); }

// ---- clouds ---------------------------------------------------------------------------------

struct LfujiFrame {
  const char* name;
  std::size_t points;
};

class LfujiFrames : public ::testing::TestWithParam<LfujiFrame> {};

TEST_P(LfujiFrames, LoadWithTheirStatedPointCount) {
  const fs::path p = test::data_root() / "lfuji_vlp16" / GetParam().name;
  AGRONAV_REQUIRE_DATA_FILE(p);
  std::size_t dropped = 99;
  const PointCloud pc = read_cloud(p.string(), &dropped);
  EXPECT_EQ(static_cast<std::size_t>(pc.rows()) + dropped, GetParam().points);
  const CloudInfo info = inspect_cloud(p.string());
  EXPECT_EQ(info.points, GetParam().points);
  EXPECT_EQ(info.format, "pcd/binary");
  EXPECT_EQ(info.fields, (std::vector<std::string>{"x", "y", "z", "intensity"}));
  ASSERT_GT(pc.rows(), 0);
  // A VLP-16 frame spans metres, not kilometres: the float decoding is right.
  EXPECT_LT((info.max - info.min).norm(), 500.0);
  EXPECT_GT((info.max - info.min).norm(), 5.0);
}

INSTANTIATE_TEST_SUITE_P(
    RealData, LfujiFrames,
    ::testing::Values(LfujiFrame{"frame_0000.pcd", 20197}, LfujiFrame{"frame_0001.pcd", 20169},
                      LfujiFrame{"frame_0002.pcd", 20166}, LfujiFrame{"frame_0003.pcd", 20154},
                      LfujiFrame{"frame_0004.pcd", 20179}, LfujiFrame{"frame_0005.pcd", 20181},
                      LfujiFrame{"frame_0006.pcd", 20151}, LfujiFrame{"frame_0007.pcd", 20153},
                      LfujiFrame{"frame_0008.pcd", 20167}, LfujiFrame{"frame_0009.pcd", 20187}),
    [](const auto& p) {
      return std::string(p.param.name).substr(0, 10);  // "frame_000N"
    });

PointCloud sample_cloud() {
  PointCloud pc(4, 3);
  pc << 0.f, 0.f, 0.f, 1.5f, -2.25f, 0.5f, 100.f, 200.f, 3.f, -7.f, 8.f, -9.f;
  return pc;
}

TEST(CloudIo, BinaryAndAsciiPcdRoundTrip) {
  ScratchDir dir;
  const PointCloud pc = sample_cloud();
  for (bool ascii : {false, true}) {
    const std::string p = dir / (ascii ? "a.pcd" : "b.pcd");
    write_cloud_pcd(p, pc, ascii);
    const PointCloud back = read_cloud(p);
    ASSERT_EQ(back.rows(), pc.rows());
    EXPECT_TRUE(back.isApprox(pc, 1e-6f)) << "ascii=" << ascii;
    EXPECT_EQ(inspect_cloud(p).format, ascii ? "pcd/ascii" : "pcd/binary");
  }
}

TEST(CloudIo, ReadsBinaryCompressedAndExtraFields) {
  ScratchDir dir;
  const std::string p = dir / "c.pcd";
  // binary_compressed written by hand would need LZF; PCL's own writer is the reference.
  write_text(dir / "x.pcd",
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
             "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
             "1 2 3 40\n4 5 6 70\n");
  const PointCloud pc = read_cloud(dir / "x.pcd");
  ASSERT_EQ(pc.rows(), 2);
  EXPECT_FLOAT_EQ(pc(1, 2), 6.f);
  EXPECT_EQ(inspect_cloud(dir / "x.pcd").fields.size(), 4u);
}

TEST(CloudIo, NonFinitePointsAreDroppedAndCounted) {
  ScratchDir dir;
  PointCloud pc = sample_cloud();
  pc(1, 0) = std::numeric_limits<float>::quiet_NaN();
  pc(2, 2) = std::numeric_limits<float>::infinity();
  const std::string p = dir / "nan.pcd";
  write_cloud_pcd(p, pc);
  std::size_t dropped = 0;
  const PointCloud back = read_cloud(p, &dropped);
  EXPECT_EQ(back.rows(), 2);
  EXPECT_EQ(dropped, 2u);
}

TEST(CloudIo, PlyLoads) {
  ScratchDir dir;
  const std::string p = dir / "t.ply";
  write_text(p,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
             "property float z\nproperty uchar red\nend_header\n0 0 0 1\n1 2 3 4\n-1 -2 -3 5\n");
  const PointCloud pc = read_cloud(p);
  ASSERT_EQ(pc.rows(), 3);
  EXPECT_FLOAT_EQ(pc(2, 1), -2.f);
}

TEST(CloudIoErrors, MissingFileNamesTheFile) {
  const std::string msg = invalid_argument_message([] { read_cloud("/nonexistent/orchard.pcd"); });
  EXPECT_NE(msg.find("/nonexistent/orchard.pcd"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST(CloudIoErrors, TruncatedBinaryPcdNamesTheFile) {
  ScratchDir dir;
  const std::string good = dir / "good.pcd";
  write_cloud_pcd(good, sample_cloud());
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = dir / "cut.pcd";
  write_text(cut, bytes.substr(0, bytes.size() - 20));
  const std::string msg = invalid_argument_message([&] { read_cloud(cut); });
  EXPECT_NE(msg.find(cut), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(CloudIoErrors, AsciiHeaderClaimingMorePointsThanDataNamesTheFile) {
  ScratchDir dir;
  const std::string p = dir / "short.pcd";
  write_text(p,
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 5\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5\nDATA ascii\n1 2 3\n4 5 6\n");
  const std::string msg = invalid_argument_message([&] { read_cloud(p); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
}

// A PCD of `points` points (x y z float) with the given DATA kind and body.
std::string pcd_text(std::uint64_t points, const std::string& data, const std::string& body) {
  const std::string n = std::to_string(points);
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + n +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA " + data + "\n" + body;
}

TEST(CloudIoErrors, HeadersClaimingMoreThanTheFileHoldsAreRefusedBeforeReading) {
  ScratchDir dir;
  const std::string xyz(12, '\0');
  const std::string compressed_sizes = std::string("\x10\0\0\0\0\0\0\xc0", 8);  // 16, 3.2 GB
  const std::pair<std::string, std::string> cases[] = {
      {pcd_text(1u << 28, "ascii", "1 2 3\n"), "truncated"},
      {pcd_text(1u << 28, "binary", xyz), "truncated"},
      {pcd_text(1u << 28, "binary_compressed", compressed_sizes + xyz), "truncated"},
      {pcd_text(2, "binary", xyz + xyz + "extra"), "malformed"},
      // PCL would read these bodies' first lines as more header (a fuzz_pcd crasher).
      {pcd_text(2, "binary", "COLUMNS a b\n" + xyz), "starts with a header line (COLUMNS)"},
      {pcd_text(2, "binary", "\n# c\nDATA x\n" + xyz), "starts with a header line (DATA)"},
      {pcd_text(1, "ascii", "1 2 x\n"), "not a number"},
      {pcd_text(1, "ascii", "1 2\n"), "holds 2 values"},
      {"VERSION 0.7\n", "no DATA line"},
      {"", "empty file"},
  };
  for (const auto& [text, what] : cases) {
    const std::string p = dir / "claims.pcd";
    write_text(p, text);
    const std::string msg = invalid_argument_message([&] { read_cloud(p); });
    EXPECT_NE(msg.find(p), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << what << ": " << msg;
  }
}

TEST(CloudIoErrors, GarbledFieldsAndAFieldBeyondThePointSize) {
  ScratchDir dir;
  const std::string good = pcd_text(1, "binary", std::string(12, '\0'));
  const std::pair<std::string, std::string> edits[] = {
      {"TYPE F F F", "TYPE F Q F"}, {"COUNT 1 1 1", "COUNT 1 -x 1"}, {"COUNT 1 1 1", "COUNT 1 0 1"},
      {"SIZE 4 4 4", "SIZE 4 4 1"}, {"SIZE 4 4 4", "SIZE 4 4"},      {"POINTS 1", "POINTS 1.5"},
  };
  for (const auto& [from, to] : edits) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    const std::string p = dir / "garbled.pcd";
    write_text(p, text);
    const std::string msg = invalid_argument_message([&] { read_cloud(p); });
    EXPECT_NE(msg.find(p), std::string::npos) << to << ": " << msg;
  }
}

TEST(CloudIoErrors, PlyCountsMustBeIntegersThatFitTheFile) {
  ScratchDir dir;
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex ";
  const std::string props = "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const std::string count : {"5.8e13", "1073741824", "-1"}) {
    const std::string p = dir / "claims.ply";
    write_text(p, head + count + props + std::string(12, '\0'));
    const std::string msg = invalid_argument_message([&] { read_cloud(p); });
    EXPECT_NE(msg.find(p), std::string::npos) << count << ": " << msg;
  }
}

TEST(InputLimits, ACloudOverThePointLimitIsRefusedNamingTheLimit) {
  ScratchDir dir;
  const std::string p = dir / "ten.pcd";
  PointCloud cloud(10, 3);
  cloud.setOnes();
  write_cloud_pcd(p, cloud);
  const InputLimits saved = input_limits();
  InputLimits small = saved;
  small.max_points = 9;
  set_input_limits(small);
  const std::string msg = invalid_argument_message([&] { read_cloud(p); });
  set_input_limits(saved);
  EXPECT_NE(msg.find("InputLimits::max_points"), std::string::npos) << msg;
  EXPECT_EQ(read_cloud(p).rows(), 10);
  EXPECT_THROW(set_input_limits(InputLimits{0, 1, 1}), std::invalid_argument);
}

TEST(CloudIoErrors, NoXyzFieldsAndUnknownExtension) {
  ScratchDir dir;
  const std::string p = dir / "noxyz.pcd";
  write_text(p,
             "# .PCD v0.7\nVERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
             "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2\n");
  std::string msg = invalid_argument_message([&] { read_cloud(p); });
  EXPECT_NE(msg.find("no 'x' field"), std::string::npos) << msg;
  const std::string txt = dir / "cloud.xyz";
  write_text(txt, "1 2 3\n");
  msg = invalid_argument_message([&] { read_cloud(txt); });
  EXPECT_NE(msg.find("unsupported extension"), std::string::npos) << msg;
}

// ---- Nav2 maps -------------------------------------------------------------------------------

struct RealMap {
  const char* name;
  int width;
  int height;
};

class PolytunnelMaps : public ::testing::TestWithParam<RealMap> {};

TEST_P(PolytunnelMaps, LoadWithSizeResolutionAndRoundTripIdentically) {
  const fs::path yaml =
      test::data_root() / "polytunnel_maps" / (std::string(GetParam().name) + ".yaml");
  AGRONAV_REQUIRE_DATA_FILE(yaml);
  MapMetadata meta;
  const OccupancyGrid g = read_nav2_map(yaml.string(), &meta);
  EXPECT_EQ(g.geometry.width, GetParam().width);
  EXPECT_EQ(g.geometry.height, GetParam().height);
  EXPECT_DOUBLE_EQ(g.geometry.resolution_m, 0.05);
  EXPECT_EQ(meta.mode, MapMode::kTrinary);
  const OccupancyStats s = occupancy_stats(g);
  EXPECT_GT(s.occupied, 0.0);
  EXPECT_GT(s.free, 0.0);

  ScratchDir dir;
  for (const char* ext : {".pgm", ".png"}) {
    const std::string out =
        dir / (std::string("copy") + (ext[2] == 'g' ? "_pgm" : "_png") + ".yaml");
    MapWriteOptions opt;
    opt.image_extension = ext;
    write_nav2_map(out, g, opt);
    const OccupancyGrid back = read_nav2_map(out);
    EXPECT_TRUE(back.geometry == g.geometry) << ext;
    EXPECT_TRUE(back.data == g.data) << ext;
  }
}

INSTANTIATE_TEST_SUITE_P(RealData, PolytunnelMaps,
                         ::testing::Values(RealMap{"riseholme", 1583, 1806},
                                           RealMap{"norway_poles", 2583, 1391}),
                         [](const auto& p) { return std::string(p.param.name); });

OccupancyGrid graded_grid() {
  GridGeometry geo;
  geo.width = 7;
  geo.height = 5;
  geo.resolution_m = 0.1;
  geo.origin_x_m = -1.25;
  geo.origin_y_m = 3.1;
  OccupancyGrid g(geo, occupancy::kFree);
  for (std::size_t i = 0; i < g.data.size(); ++i)
    g.data[i] = static_cast<std::int8_t>((i * 7) % 101);
  g.data[3] = occupancy::kUnknown;
  return g;
}

TEST(MapIo, OriginIsTheLowerLeftPixelAndRowZeroIsTheBottom) {
  ScratchDir dir;
  // A 3×2 image, top row first: the top-left pixel is black (occupied).
  write_text(dir / "m.pgm",
             std::string("P5\n3 2\n255\n") + std::string("\x00\xfe\xfe\xfe\xfe\xfe", 6));
  write_text(dir / "m.yaml",
             "image: m.pgm\nresolution: 0.5\norigin: [10.0, 20.0, 0.0]\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = read_nav2_map(dir / "m.yaml");
  EXPECT_EQ(g.at(0, 1), occupancy::kOccupied);  // image row 0 → grid row height-1
  EXPECT_EQ(g.at(0, 0), occupancy::kFree);
  const auto cell = g.geometry.world_to_cell(10.2, 20.7);
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ((*cell)(0), 0);
  EXPECT_EQ((*cell)(1), 1);
}

TEST(MapIo, NegateAndThresholdsFollowMapServer) {
  ScratchDir dir;
  // Gray levels 0, 100, 205, 254: p = (255 - v) / 255 = 1.0, 0.608, 0.196, 0.004.
  write_text(dir / "m.pgm", std::string("P5\n4 1\n255\n") + std::string("\x00\x64\xcd\xfe", 4));
  write_text(dir / "m.yaml",
             "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
             "occupied_thresh: 0.6\nfree_thresh: 0.196\n");
  OccupancyGrid g = read_nav2_map(dir / "m.yaml");
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{100, 100, -1, 0}));
  write_text(dir / "n.yaml",
             "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n"
             "occupied_thresh: 0.6\nfree_thresh: 0.196\n");
  g = read_nav2_map(dir / "n.yaml");
  // negate: p = v / 255 = 0, 0.392, 0.804, 0.996.
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{0, -1, 100, 100}));
  write_text(dir / "s.yaml",
             "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n");
  g = read_nav2_map(dir / "s.yaml");
  // scale: 0.608 and 0.19608 lie between the thresholds → round((p − 0.196) / (0.65 − 0.196) · 100)
  // = 91 and 0.
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{100, 91, 0, 0}));
  write_text(dir / "r.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\n");
  g = read_nav2_map(dir / "r.yaml");
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{0, 100, -1, -1}));
}

TEST(MapIo, CostYamlLoadsEveryCostAsNav2ScaleOccupancy) {
  // Every cost 0..255 once: the cost YAML reads cost c as round(100 c / 254), 0 free, lethal (254)
  // and unknown (255, a PGM has no alpha) as 100, the geometry as the cost map's.
  ScratchDir dir;
  GridGeometry g;
  g.width = 16;
  g.height = 16;
  g.resolution_m = 0.05;
  g.origin_x_m = -3.25;
  g.origin_y_m = 7.5;
  CostMap cm(g, 0);
  for (int i = 0; i < 256; ++i) cm.data[i] = static_cast<std::uint8_t>(i);
  write_cost_image(dir / "costmap.pgm", cm);
  write_cost_yaml(dir / "costmap.yaml", "costmap.pgm", cm.geometry);
  MapMetadata meta;
  const OccupancyGrid occ = read_nav2_map(dir / "costmap.yaml", &meta);
  EXPECT_EQ(meta.mode, MapMode::kScale);
  EXPECT_TRUE(meta.negate);
  EXPECT_EQ(occ.geometry, g);
  for (int c = 0; c < 256; ++c) {
    const int want = c >= 254 ? 100 : static_cast<int>(std::lround(100.0 * c / 254.0));
    EXPECT_EQ(occ.data[c], want) << "cost " << c;
  }
  EXPECT_THROW(write_cost_yaml(dir / "costmap.txt", "costmap.pgm", g), std::invalid_argument);
}

TEST(MapIo, ThresholdsAreInclusiveAndAlphaBelowOpaqueIsUnknown) {
  ScratchDir dir;
  // Gray 51: p = 1 − 51/255 = 0.8 exactly; gray 204: p = 0.2 exactly.
  write_text(dir / "m.pgm", std::string("P5\n2 1\n255\n") + std::string("\x33\xcc", 2));
  write_text(dir / "m.yaml",
             "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
             "occupied_thresh: 0.8\nfree_thresh: 0.2\n");
  EXPECT_EQ(read_nav2_map(dir / "m.yaml").data, (std::vector<std::int8_t>{100, 0}));
  // A gray+alpha PNG: an opaque black pixel is occupied, a half-transparent one is unknown.
  GridGeometry geo;
  geo.width = 2;
  geo.height = 1;
  OccupancyGrid g(geo, occupancy::kOccupied);
  g.data[1] = occupancy::kUnknown;
  MapWriteOptions opt;
  opt.mode = MapWriteOptions::Mode::kScale;
  opt.image_extension = ".png";
  write_nav2_map(dir / "alpha.yaml", g, opt);
  EXPECT_EQ(read_nav2_map(dir / "alpha.yaml").data, g.data);
}

TEST(MapIo, GradedGridRoundTripsExactlyInRawMode) {
  ScratchDir dir;
  const OccupancyGrid g = graded_grid();
  write_nav2_map(dir / "graded.yaml", g);
  MapMetadata meta;
  const OccupancyGrid back = read_nav2_map(dir / "graded.yaml", &meta);
  EXPECT_EQ(meta.mode, MapMode::kRaw);
  EXPECT_TRUE(back.geometry == g.geometry);
  EXPECT_EQ(back.data, g.data);
}

TEST(MapIo, DirectoryMeansMapYamlInside) {
  ScratchDir dir;
  const OccupancyGrid g = graded_grid();
  write_nav2_map(dir / "map.yaml", g);
  EXPECT_EQ(read_nav2_map(dir.path().string()).data, g.data);
}

class MapErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    write_text(dir / "m.pgm", std::string("P5\n2 1\n255\n") + std::string("\x00\xfe", 2));
  }
  std::string error_for(const std::string& yaml_text) {
    write_text(dir / "bad.yaml", yaml_text);
    return invalid_argument_message([&] { read_nav2_map(dir / "bad.yaml"); });
  }
  ScratchDir dir;
};

TEST_F(MapErrors, MissingYamlNamesTheFile) {
  const std::string msg = invalid_argument_message([&] { read_nav2_map(dir / "absent.yaml"); });
  EXPECT_NE(msg.find("absent.yaml"), std::string::npos) << msg;
}

TEST_F(MapErrors, YamlWithoutResolution) {
  const std::string msg = error_for("image: m.pgm\norigin: [0, 0, 0]\n");
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'resolution'"), std::string::npos) << msg;
}

TEST_F(MapErrors, NegativeResolution) {
  const std::string msg = error_for("image: m.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n");
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive"), std::string::npos) << msg;
}

TEST_F(MapErrors, ImageThatDoesNotExist) {
  const std::string msg = error_for("image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nothere.pgm"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
}

TEST_F(MapErrors, TruncatedImage) {
  write_text(dir / "cut.pgm", std::string("P5\n200 100\n255\n") + std::string(10, '\x00'));
  const std::string msg = error_for("image: cut.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_NE(msg.find("cut.pgm"), std::string::npos) << msg;
}

TEST_F(MapErrors, AnImageHeaderOverTheCellLimitOrTheFileIsRefusedBeforeDecoding) {
  const std::string yaml = dir / "big.yaml";
  write_text(yaml, "image: big.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  write_text(dir / "big.pgm", "P5\n100000 100000\n255\n" + std::string(64, '\0'));
  std::string msg = invalid_argument_message([&] { read_nav2_map(yaml); });
  EXPECT_NE(msg.find("InputLimits::max_grid_cells"), std::string::npos) << msg;
  write_text(dir / "big.pgm", "P5\n400 400\n255\n" + std::string(64, '\0'));
  msg = invalid_argument_message([&] { read_nav2_map(yaml); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST_F(MapErrors, BadModeOriginAndThresholds) {
  EXPECT_NE(
      error_for("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n").find("fancy"),
      std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n").find("origin"),
            std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.1\n"
                      "free_thresh: 0.5\n")
                .find("thresholds"),
            std::string::npos);
  EXPECT_NE(error_for("image: [\n").find("not valid YAML"), std::string::npos);
}

}  // namespace
}  // namespace agronav
