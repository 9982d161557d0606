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

RenderOverlay plain() {
  RenderOverlay o;
  o.max_side_px = 100;  // one pixel per cell
  o.legend = o.scale_bar = o.grid = false;
  return o;
}

TEST(Render, CellsLandWhereTheyLieWithRowZeroAtTheBottom) {
  RenderOverlay o = plain();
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
  RenderOverlay o = plain();
  o.path = {{1.0, 2.5, 0.0}, {9.0, 2.5, 0.0}};
  const RgbImage im = render_map(m, o);
  EXPECT_EQ(pixel(im, 50, 25), (std::array<int, 3>{220, 20, 160}));
  const auto dir = std::filesystem::temp_directory_path();
  EXPECT_THROW(write_png(im, (dir / "agronav_render.jpg").string()), std::invalid_argument);
  try {
    write_png(im, "out/r");
    ADD_FAILURE() << "a name without .png was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "render: output 'out/r': no extension; only PNG is written, name it "
                           "'out/r.png'");
  }
  EXPECT_THROW(write_png(im, "/nonexistent-dir/agronav.png"), std::runtime_error);
  const auto ok = dir / "agronav_render_test.png";
  write_png(im, ok.string());
  EXPECT_GT(std::filesystem::file_size(ok), 100u);
  std::filesystem::remove(ok);
  EXPECT_THROW(render_map(OrchardMap{}), std::invalid_argument);
}

// The annotations add margins: the map itself keeps its pixels, shifted by the layout.
TEST(Render, AnnotationsSurroundTheMapWithoutCoveringIt) {
  const OrchardMap m = small_map();
  const RgbImage bare = render_map(m, plain());
  RenderOverlay o = plain();
  o.legend = o.scale_bar = true;
  o.title = "small";
  const RgbImage im = render_map(m, o);
  EXPECT_GT(im.width, bare.width + 50);  // the legend panel
  EXPECT_GT(im.map_top_px, 0);           // the title row
  for (const auto& [x, y] : {std::pair{5, 49}, {95, 0}, {50, 25}}) {
    EXPECT_EQ(pixel(im, im.map_left_px + x, im.map_top_px + y), pixel(bare, x, y));
  }
  // The legend's first swatch (free cells) and some ink right of the map.
  int ink = 0, free_swatch = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = im.map_left_px + bare.width + 1; x < im.width; ++x) {
      const auto p = pixel(im, x, y);
      ink += p == std::array<int, 3>{0, 0, 0};
      free_swatch += p == std::array<int, 3>{255, 229, 191};
    }
  }
  EXPECT_GT(ink, 50);
  EXPECT_GT(free_swatch, 20);
}

// The scale bar is the longest run of pure black: as long as its metres at the map's scale.
TEST(Render, TheScaleBarIsAsLongAsItsMetres) {
  for (const int side : {100, 400, 2400}) {
    RenderOverlay o;
    o.max_side_px = side;
    const RgbImage im = render_map(small_map(), o);
    EXPECT_DOUBLE_EQ(im.px_per_m, std::max(1, side / 100) / 0.1);
    ASSERT_GT(im.scale_bar_m, 0.0);
    EXPECT_LE(im.scale_bar_m, 10.0 / 5 + 1e-9);  // about a fifth of the map's width, round
    int longest = 0;
    for (int y = 0; y < im.height; ++y) {
      int run = 0;
      for (int x = 0; x < im.width; ++x) {
        run = pixel(im, x, y) == std::array<int, 3>{0, 0, 0} ? run + 1 : 0;
        longest = std::max(longest, run);
      }
    }
    EXPECT_NEAR(longest, im.scale_bar_m * im.px_per_m, 1.0) << side;
  }
  EXPECT_DOUBLE_EQ(round_step_m(10.0, 5.0), 2.0);
  EXPECT_DOUBLE_EQ(round_step_m(73.0, 6.0), 10.0);
  EXPECT_DOUBLE_EQ(round_step_m(0.9, 5.0), 0.1);
}

TEST(Render, APathOffTheMapIsRefusedWithHowFar) {
  RenderOverlay o = plain();
  o.path = {{1.0, 1.0, 0.0}, {13.0, 1.0, 0.0}};  // the map spans x 0..10
  try {
    render_map(small_map(), o);
    ADD_FAILURE() << "an off-map path was drawn";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the path lies off the map, up to 3.00 m (pose 1"),
              std::string::npos)
        << e.what();
  }
  o.path.clear();
  o.via = {{5.0, -2.0}};
  EXPECT_THROW(render_map(small_map(), o), std::invalid_argument);
}

}  // namespace
}  // namespace agronav
