// SPDX-License-Identifier: Apache-2.0
#include "agronav/mapping/render.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace agronav {
namespace {

cv::Scalar bgr(int r, int g, int b) { return cv::Scalar(b, g, r); }

/// The cost map as BGR cells, image row 0 = top = highest y.
cv::Mat cost_cells(const CostMap& cost) {
  const GridGeometry& g = cost.geometry;
  cv::Mat cells(g.height, g.width, CV_8UC3);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const std::uint8_t v = cost.at(c, r);
      cv::Vec3b px;
      if (v == cost::kUnknown) {
        px = cv::Vec3b(200, 190, 180);
      } else if (v >= cost::kInscribed) {
        px = cv::Vec3b(30, 30, 30);
      } else {
        const int k = 255 - v * 200 / 252;  // white (free) to dark orange-gray (high cost)
        px = cv::Vec3b(static_cast<uchar>(k * 0.75), static_cast<uchar>(k * 0.9),
                       static_cast<uchar>(k));
      }
      cells.at<cv::Vec3b>(g.height - 1 - r, c) = px;
    }
  }
  return cells;
}

/// Map-frame points to pixels of an image `scale` pixels per cell.
struct Projection {
  const GridGeometry& g;
  double scale;
  int height_px;
  cv::Point operator()(const Eigen::Vector2d& p) const {
    const double u = (p.x() - g.origin_x_m) / g.resolution_m * scale;
    const double v = height_px - (p.y() - g.origin_y_m) / g.resolution_m * scale;
    return cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  }
};

void draw_map_features(const OrchardMap& map, const Projection& px, int thick, cv::Mat* img) {
  const auto& graph = map.graph;
  for (const auto& e : graph.edges) {
    cv::line(*img, px(graph.nodes[e.a]), px(graph.nodes[e.b]),
             e.lateral ? bgr(240, 150, 40) : bgr(60, 120, 230), thick, cv::LINE_AA);
  }
  for (const auto& row : map.rows) {
    for (std::size_t i = 1; i < row.line.size(); ++i) {
      cv::line(*img, px(row.line[i - 1]), px(row.line[i]), bgr(40, 160, 60), thick, cv::LINE_AA);
    }
  }
  for (const auto& t : map.trunks) {
    const int rad =
        std::max(2, static_cast<int>(t.radius_m / map.cost.geometry.resolution_m * px.scale));
    cv::circle(*img, px(t.center_m), rad, bgr(150, 60, 20), cv::FILLED, cv::LINE_AA);
  }
}

void draw_overlay(const RenderOverlay& o, const Projection& px, int thick, cv::Mat* img) {
  if (o.path.size() > 1) {
    // One polyline per run of poses of one kind (a coverage route's rows, turns and transits).
    const cv::Scalar colors[3] = {bgr(220, 20, 160), bgr(20, 170, 230), bgr(120, 70, 200)};
    const bool kinds = o.path_kind.size() == o.path.size();
    auto color_of = [&](std::size_t i) { return kinds ? std::min<int>(o.path_kind[i], 2) : 0; };
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < o.path.size(); ++i) {
      pts.push_back(px({o.path[i].x, o.path[i].y}));
      const bool last = i + 1 == o.path.size();
      if (last || color_of(i + 1) != color_of(i)) {
        if (!last) pts.push_back(px({o.path[i + 1].x, o.path[i + 1].y}));  // runs meet
        cv::polylines(*img, pts, false, colors[color_of(i)], 2 * thick + 1, cv::LINE_AA);
        pts.clear();
      }
    }
  }
  for (const auto& v : o.via) {
    cv::circle(*img, px(v), 3 * thick + 3, bgr(250, 190, 20), cv::FILLED, cv::LINE_AA);
  }
  auto marker = [&](const Pose2D& p, const cv::Scalar& color) {
    const cv::Point c = px({p.x, p.y});
    const int rad = 6 * thick + 4;
    cv::circle(*img, c, rad, color, cv::FILLED, cv::LINE_AA);
    const cv::Point tip(c.x + static_cast<int>(2 * rad * std::cos(p.yaw_rad)),
                        c.y - static_cast<int>(2 * rad * std::sin(p.yaw_rad)));
    cv::line(*img, c, tip, color, thick + 1, cv::LINE_AA);
  };
  if (o.start) marker(*o.start, bgr(20, 170, 40));
  if (o.goal) marker(*o.goal, bgr(210, 30, 30));
}

}  // namespace

RgbImage render_map(const OrchardMap& map, const RenderOverlay& overlay) {
  const GridGeometry& g = map.cost.geometry;
  if (g.width <= 0 || g.height <= 0 || map.cost.data.size() != g.size()) {
    throw std::invalid_argument("render: the map has no cost map");
  }
  if (overlay.max_side_px <= 0) throw std::invalid_argument("render: max_side_px must be > 0");
  const double scale = std::max(1.0, static_cast<double>(overlay.max_side_px) /
                                         std::max(g.width, g.height));
  const int w = static_cast<int>(std::lround(g.width * scale));
  const int h = static_cast<int>(std::lround(g.height * scale));
  cv::Mat img;
  cv::resize(cost_cells(map.cost), img, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
  const Projection px{g, scale, h};
  const int thick = std::max(1, static_cast<int>(scale / 2));
  draw_map_features(map, px, thick, &img);
  draw_overlay(overlay, px, thick, &img);
  cv::cvtColor(img, img, cv::COLOR_BGR2RGB);
  RgbImage out;
  out.width = w;
  out.height = h;
  out.pixels.assign(img.data, img.data + img.total() * img.elemSize());
  return out;
}

void write_png(const RgbImage& image, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png") {
    throw std::invalid_argument("render: output '" + path + "' must end in .png");
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("render: the image for '" + path + "' is empty or inconsistent");
  }
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr_img;
  cv::cvtColor(rgb, bgr_img, cv::COLOR_RGB2BGR);
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgr_img);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("render: cannot write PNG '" + path + "'");
}

}  // namespace agronav
