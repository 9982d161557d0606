// SPDX-License-Identifier: Apache-2.0
// render_map draws what the map holds where it lies; write_png refuses names it cannot honour.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "agronav/mapping/render.hpp"

namespace agronav {
namespace {

OrchardMap small_map() {
  OrchardMap m;
  GridGeometry g;
  g.width = 100;
  g.height = 50;
  g.resolution_m = 0.1;
  m.cost = CostMap(g, cost::kFree);
  for (int c = 0; c < 10; ++c) m.cost.at(c, 0) = cost::kLethal;  // bottom-left run
  for (int c = 90; c < 100; ++c) m.cost.at(c, 49) = cost::kUnknown;  // top-right run
  return m;
}

std::array<int, 3> pixel(const RgbImage& im, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * im.width + x) * 3;
  return {im.pixels[i], im.pixels[i + 1], im.pixels[i + 2]};
}

TEST(Render, CellsLandWhereTheyLieWithRowZeroAtTheBottom) {
  RenderOverlay o;
  o.max_side_px = 100;  // one pixel per cell
  const RgbImage im = render_map(small_map(), o);
  ASSERT_EQ(im.width, 100);
  ASSERT_EQ(im.height, 50);
  ASSERT_EQ(im.pixels.size(), 100u * 50u * 3u);
  EXPECT_EQ(pixel(im, 5, 49), (std::array<int, 3>{30, 30, 30}));     // lethal, bottom row
  EXPECT_EQ(pixel(im, 95, 0), (std::array<int, 3>{180, 190, 200}));  // unknown, top row
  EXPECT_EQ(pixel(im, 50, 25), (std::array<int, 3>{255, 229, 191}));  // free
}

TEST(Render, DrawsThePathAndRejectsBadOutput) {
  OrchardMap m = small_map();
  RenderOverlay o;
  o.max_side_px = 100;
  o.path = {{1.0, 2.5, 0.0}, {9.0, 2.5, 0.0}};
  const RgbImage im = render_map(m, o);
  EXPECT_EQ(pixel(im, 50, 25), (std::array<int, 3>{220, 20, 160}));
  const auto dir = std::filesystem::temp_directory_path();
  EXPECT_THROW(write_png(im, (dir / "agronav_render.jpg").string()), std::invalid_argument);
  EXPECT_THROW(write_png(im, "/nonexistent-dir/agronav.png"), std::runtime_error);
  const auto ok = dir / "agronav_render_test.png";
  write_png(im, ok.string());
  EXPECT_GT(std::filesystem::file_size(ok), 100u);
  std::filesystem::remove(ok);
  EXPECT_THROW(render_map(OrchardMap{}), std::invalid_argument);
}

}  // namespace
}  // namespace agronav
