// SPDX-License-Identifier: Apache-2.0
#include "agronav/mapping/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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
        px = cv::Vec3b(200, 190, 180);  // kUnknownCell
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

// The colours of the picture, one place for the drawing and the legend (RGB).
const cv::Scalar kCorridorEdge = bgr(60, 120, 230);
const cv::Scalar kHeadlandEdge = bgr(240, 150, 40);
const cv::Scalar kRow = bgr(40, 160, 60);
const cv::Scalar kTrunk = bgr(150, 60, 20);
const cv::Scalar kPathKinds[3] = {bgr(220, 20, 160), bgr(20, 170, 230), bgr(120, 70, 200)};
const cv::Scalar kVia = bgr(250, 190, 20);
const cv::Scalar kStart = bgr(20, 170, 40);
const cv::Scalar kGoal = bgr(210, 30, 30);
const cv::Scalar kInk = bgr(0, 0, 0);
const cv::Scalar kGridLine = bgr(150, 150, 150);
// The cells' colours, as cost_cells draws them.
const cv::Scalar kFreeCell = bgr(255, 229, 191);
const cv::Scalar kCostCell = bgr(155, 139, 116);  // cost 126 of 252
const cv::Scalar kLethalCell = bgr(30, 30, 30);
const cv::Scalar kUnknownCell = bgr(180, 190, 200);

void draw_map_features(const OrchardMap& map, const Projection& px, int thick, cv::Mat* img) {
  const auto& graph = map.graph;
  for (const auto& e : graph.edges) {
    cv::line(*img, px(graph.nodes[e.a]), px(graph.nodes[e.b]),
             e.lateral ? kHeadlandEdge : kCorridorEdge, thick, cv::LINE_AA);
  }
  for (const auto& row : map.rows) {
    for (std::size_t i = 1; i < row.line.size(); ++i) {
      cv::line(*img, px(row.line[i - 1]), px(row.line[i]), kRow, thick, cv::LINE_AA);
    }
  }
  for (const auto& t : map.trunks) {
    const int rad =
        std::max(2, static_cast<int>(t.radius_m / map.cost.geometry.resolution_m * px.scale));
    cv::circle(*img, px(t.center_m), rad, kTrunk, cv::FILLED, cv::LINE_AA);
  }
}

int via_radius(int thick) { return 3 * thick + 3; }
int marker_radius(int thick) { return 6 * thick + 4; }

void draw_marker(const Pose2D& p, const cv::Scalar& color, const Projection& px, int thick,
                 cv::Mat* img) {
  const cv::Point c = px({p.x, p.y});
  const int rad = marker_radius(thick);
  cv::circle(*img, c, rad, color, cv::FILLED, cv::LINE_AA);
  cv::circle(*img, c, rad, kInk, 1, cv::LINE_AA);
  const cv::Point tip(c.x + static_cast<int>(2.5 * rad * std::cos(p.yaw_rad)),
                      c.y - static_cast<int>(2.5 * rad * std::sin(p.yaw_rad)));
  cv::arrowedLine(*img, c, tip, color, thick + 1, cv::LINE_AA, 0, 0.35);
}

void draw_overlay(const RenderOverlay& o, const Projection& px, int thick, cv::Mat* img) {
  if (o.path.size() > 1) {
    // One polyline per run of poses of one kind (a coverage route's rows, turns and transits).
    const bool kinds = o.path_kind.size() == o.path.size();
    auto color_of = [&](std::size_t i) { return kinds ? std::min<int>(o.path_kind[i], 2) : 0; };
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < o.path.size(); ++i) {
      pts.push_back(px({o.path[i].x, o.path[i].y}));
      const bool last = i + 1 == o.path.size();
      if (last || color_of(i + 1) != color_of(i)) {
        if (!last) pts.push_back(px({o.path[i + 1].x, o.path[i + 1].y}));  // runs meet
        cv::polylines(*img, pts, false, kPathKinds[color_of(i)], 2 * thick + 1, cv::LINE_AA);
        pts.clear();
      }
    }
  }
  for (std::size_t i = 0; i < o.via.size(); ++i) {
    const cv::Point c = px(o.via[i]);
    cv::circle(*img, c, via_radius(thick), kVia, cv::FILLED, cv::LINE_AA);
    cv::circle(*img, c, via_radius(thick), kInk, 1, cv::LINE_AA);
  }
  if (o.start) draw_marker(*o.start, kStart, px, thick, img);
  if (o.goal) draw_marker(*o.goal, kGoal, px, thick, img);
}

// ---- off-map checks ----------------------------------------------------------------------------

std::string metres(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

/// How far p lies outside the grid's extent [m], 0 inside.
double off_by_m(const GridGeometry& g, const Eigen::Vector2d& p) {
  const double x1 = g.origin_x_m + g.width * g.resolution_m;
  const double y1 = g.origin_y_m + g.height * g.resolution_m;
  const double dx = std::max({g.origin_x_m - p.x(), p.x() - x1, 0.0});
  const double dy = std::max({g.origin_y_m - p.y(), p.y() - y1, 0.0});
  if (!p.allFinite()) return std::numeric_limits<double>::infinity();
  return std::hypot(dx, dy);
}

void check_on_map(const GridGeometry& g, const RenderOverlay& o) {
  const std::string extent =
      "the map spans x " + metres(g.origin_x_m) + ".." +
      metres(g.origin_x_m + g.width * g.resolution_m) + ", y " + metres(g.origin_y_m) + ".." +
      metres(g.origin_y_m + g.height * g.resolution_m) + " m";
  std::size_t worst = 0;
  double worst_m = 0.0;
  for (std::size_t i = 0; i < o.path.size(); ++i) {
    const double d = off_by_m(g, {o.path[i].x, o.path[i].y});
    if (d > worst_m) worst = i, worst_m = d;
  }
  if (worst_m > 0.0) {
    throw std::invalid_argument("render: the path lies off the map, up to " + metres(worst_m) +
                                " m (pose " + std::to_string(worst) + " at " +
                                metres(o.path[worst].x) + ", " + metres(o.path[worst].y) +
                                "); " + extent);
  }
  auto point = [&](const char* what, const Eigen::Vector2d& p) {
    const double d = off_by_m(g, p);
    if (d > 0.0) {
      throw std::invalid_argument(std::string("render: ") + what + " " + metres(p.x()) + ", " +
                                  metres(p.y()) + " lies " + metres(d) + " m off the map; " +
                                  extent);
    }
  };
  if (o.start) point("the start", {o.start->x, o.start->y});
  if (o.goal) point("the goal", {o.goal->x, o.goal->y});
  for (const auto& v : o.via) point("the via point", v);
}

// ---- annotations -------------------------------------------------------------------------------

/// Text sized to the picture: OpenCV's Hershey simplex font, scaled with the map's longer side.
struct Font {
  double scale;
  int thickness;
  int height;  ///< cap height [px]
  int pad;     ///< spacing unit [px]

  explicit Font(int long_side_px) {
    scale = std::clamp(long_side_px / 2000.0, 0.4, 1.4);
    thickness = std::max(1, static_cast<int>(std::lround(scale * 1.6)));
    int base = 0;
    height = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base).height;
    pad = std::max(3, height / 2);
  }
  cv::Size size(const std::string& text) const {
    int base = 0;
    return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base);
  }
  /// Draws text with its baseline-left corner at `at`.
  void put(cv::Mat* img, const std::string& text, cv::Point at) const {
    cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, thickness, cv::LINE_AA);
  }
};

std::string metre_label(double v, double step) {
  char b[32];
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(b, sizeof b, "%.*f", digits, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return b;
}

/// One row of the legend: a swatch and its words.
struct LegendEntry {
  enum Swatch { kCell, kLine, kDot, kMarker } swatch;
  cv::Scalar color;
  std::string text;
};

std::vector<LegendEntry> legend_entries(const OrchardMap& map, const RenderOverlay& o) {
  std::vector<LegendEntry> e = {{LegendEntry::kCell, kFreeCell, "free"},
                                {LegendEntry::kCell, kCostCell, "cost (near obstacles)"},
                                {LegendEntry::kCell, kLethalCell, "lethal / inscribed"},
                                {LegendEntry::kCell, kUnknownCell, "unknown"}};
  if (!map.trunks.empty()) e.push_back({LegendEntry::kDot, kTrunk, "trunk"});
  if (!map.rows.empty()) e.push_back({LegendEntry::kLine, kRow, "tree row"});
  bool corridor = false, headland = false;
  for (const auto& edge : map.graph.edges) (edge.lateral ? headland : corridor) = true;
  if (corridor) e.push_back({LegendEntry::kLine, kCorridorEdge, "graph: corridor edge"});
  if (headland) e.push_back({LegendEntry::kLine, kHeadlandEdge, "graph: headland edge"});
  if (o.path.size() > 1) {
    if (o.path_kind.size() == o.path.size()) {
      bool seen[3] = {false, false, false};
      for (const auto k : o.path_kind) seen[std::min<int>(k, 2)] = true;
      const char* names[3] = {"route: row", "route: turn", "route: transit"};
      for (int k = 0; k < 3; ++k) {
        if (seen[k]) e.push_back({LegendEntry::kLine, kPathKinds[k], names[k]});
      }
    } else {
      e.push_back({LegendEntry::kLine, kPathKinds[0], "path"});
    }
  }
  if (o.start) e.push_back({LegendEntry::kMarker, kStart, "start (arrow: heading)"});
  if (o.goal) e.push_back({LegendEntry::kMarker, kGoal, "goal (arrow: heading)"});
  if (!o.via.empty()) e.push_back({LegendEntry::kDot, kVia, "via point"});
  return e;
}

double path_length_m(const std::vector<Pose2D>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    len += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  return len;
}

}  // namespace

RgbImage cost_colors(const CostMap& cost) {
  if (cost.geometry.size() == 0 || cost.data.size() != cost.geometry.size()) {
    throw std::invalid_argument("cost_colors: the cost map is empty or inconsistent");
  }
  cv::Mat img;
  cv::cvtColor(cost_cells(cost), img, cv::COLOR_BGR2RGB);
  RgbImage out;
  out.width = img.cols;
  out.height = img.rows;
  out.pixels.assign(img.data, img.data + img.total() * img.elemSize());
  out.px_per_m = 1.0 / cost.geometry.resolution_m;
  return out;
}

std::vector<PaletteColor> render_palette() {
  const std::pair<const char*, cv::Scalar> named[] = {
      {"free", kFreeCell},         {"cost", kCostCell},
      {"lethal", kLethalCell},     {"unknown", kUnknownCell},
      {"trunk", kTrunk},           {"row", kRow},
      {"corridor_edge", kCorridorEdge}, {"headland_edge", kHeadlandEdge},
      {"path_row", kPathKinds[0]}, {"path_turn", kPathKinds[1]},
      {"path_transit", kPathKinds[2]}, {"via", kVia},
      {"start", kStart},           {"goal", kGoal}};
  std::vector<PaletteColor> out;
  for (const auto& [name, c] : named) {
    out.push_back({name, static_cast<std::uint8_t>(c[2]), static_cast<std::uint8_t>(c[1]),
                   static_cast<std::uint8_t>(c[0])});
  }
  return out;
}

double round_step_m(double span_m, double parts) {
  if (!(span_m > 0.0) || !(parts > 0.0)) return 0.0;
  const double raw = span_m / parts;
  const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * p10 <= raw * (1 + 1e-9)) return m * p10;
  }
  return p10;
}

namespace {

/// The map image `map_img` (its top-left cell at the origin of `px`) with the annotations the
/// overlay asks for around it.
cv::Mat annotate(const OrchardMap& map, const RenderOverlay& o, const cv::Mat& map_img,
                 double px_per_m, RgbImage* layout) {
  const GridGeometry& g = map.cost.geometry;
  const int w = map_img.cols, h = map_img.rows;
  const Font font(std::max(w, h));
  const int pad = font.pad;
  const double width_m = g.width * g.resolution_m, height_m = g.height * g.resolution_m;

  // Grid step and labels: about six lines along the longer side, further apart where the labels
  // would touch (a small picture).
  double step = o.grid ? round_step_m(std::max(width_m, height_m), 6.0) : 0.0;
  auto widest_x_label = [&](double st) {
    int wide = 0;
    for (const double v : {g.origin_x_m, g.origin_x_m + width_m}) {
      wide = std::max(wide, font.size(metre_label(std::floor(v / st) * st, st)).width);
    }
    return wide;
  };
  while (step > 0.0 && step * px_per_m < widest_x_label(step) + 2 * pad) {
    step = round_step_m(step * 2.5, 1.0);  // 1 -> 2 -> 5 -> 10
  }
  std::vector<std::pair<double, std::string>> xs, ys;  // grid lines: metres, label
  if (step > 0.0) {
    for (double v = std::ceil(g.origin_x_m / step) * step; v <= g.origin_x_m + width_m + 1e-9;
         v += step) {
      xs.emplace_back(v, metre_label(v, step));
    }
    for (double v = std::ceil(g.origin_y_m / step) * step; v <= g.origin_y_m + height_m + 1e-9;
         v += step) {
      ys.emplace_back(v, metre_label(v, step));
    }
    if (!xs.empty()) xs.back().second += " m";  // the unit, once per axis
    if (!ys.empty()) ys.back().second += " m";
  }
  int label_w = 0;
  for (const auto& y : ys) label_w = std::max(label_w, font.size(y.second).width);

  // The title: the map's name and the path's length.
  std::string title = o.title;
  if (o.path.size() > 1) {
    char b[64];
    std::snprintf(b, sizeof b, "%sroute %.1f m", title.empty() ? "" : ", ",
                  path_length_m(o.path));
    title += b;
  }

  // The legend and the scale bar, in a panel right of the map.
  const auto entries = o.legend ? legend_entries(map, o) : std::vector<LegendEntry>{};
  const int row_h = font.height * 2;
  const int swatch_w = font.height * 2;
  int panel_w = 0, panel_h = 0;
  for (const auto& e : entries) {
    panel_w = std::max(panel_w, swatch_w + pad + font.size(e.text).width);
  }
  panel_h = static_cast<int>(entries.size()) * row_h;
  double bar_m = 0.0;
  int bar_px = 0;
  if (o.scale_bar) {
    // About a fifth of the map's width, at most the panel's width when a legend is there.
    bar_m = round_step_m(width_m, 5.0);
    const int room = std::max(panel_w, font.size("0000 m").width * 2);
    while (bar_m * px_per_m > room && bar_m > 0.0) bar_m = round_step_m(bar_m, 2.0);
    bar_px = static_cast<int>(std::lround(bar_m * px_per_m));
    panel_w = std::max(panel_w, bar_px);
    panel_w = std::max(panel_w, font.size("scale").width);
    panel_h += (entries.empty() ? 0 : row_h / 2) + row_h * 2;
  }

  const int left = step > 0.0 ? label_w + 3 * pad : pad;
  const int bottom = step > 0.0 ? font.height + 4 * pad : pad;
  const int top = title.empty() ? pad : font.height + 3 * pad;
  const int right = panel_w > 0 ? panel_w + 4 * pad : pad;
  const int height = std::max(top + h + bottom, top + panel_h + pad);
  cv::Mat img(height, left + w + right, CV_8UC3, cv::Scalar(255, 255, 255));
  map_img.copyTo(img(cv::Rect(left, top, w, h)));

  // Grid lines over the map, labels outside it.
  const int tick = pad;
  for (const auto& [v, label] : xs) {
    const int u = left + static_cast<int>(std::lround((v - g.origin_x_m) * px_per_m));
    cv::line(img, {u, top}, {u, top + h - 1}, kGridLine, 1, cv::LINE_AA);
    cv::line(img, {u, top + h}, {u, top + h + tick}, kInk, 1);
    const cv::Size s = font.size(label);
    font.put(&img, label, {u - s.width / 2, top + h + tick + pad + s.height});
  }
  for (const auto& [v, label] : ys) {
    const int r = top + h - static_cast<int>(std::lround((v - g.origin_y_m) * px_per_m));
    cv::line(img, {left, r}, {left + w - 1, r}, kGridLine, 1, cv::LINE_AA);
    cv::line(img, {left - tick, r}, {left - 1, r}, kInk, 1);
    const cv::Size s = font.size(label);
    font.put(&img, label, {left - tick - pad / 2 - s.width, r + s.height / 2});
  }
  cv::rectangle(img, {left - 1, top - 1}, {left + w, top + h}, bgr(80, 80, 80), 1);
  if (!title.empty()) font.put(&img, title, {left, top - 2 * pad + font.height / 2 - pad / 2});

  // Legend rows.
  const int x0 = left + w + 3 * pad;
  int y = top;
  for (const auto& e : entries) {
    const int cy = y + row_h / 2;
    switch (e.swatch) {
      case LegendEntry::kCell: {
        const cv::Rect cell(x0, cy - font.height / 2 - 2, swatch_w + 1, font.height + 5);
        cv::rectangle(img, cell, e.color, cv::FILLED);
        cv::rectangle(img, cell, bgr(80, 80, 80), 1);
        break;
      }
      case LegendEntry::kLine:
        cv::line(img, {x0, cy}, {x0 + swatch_w, cy}, e.color, std::max(2, font.height / 3),
                 cv::LINE_AA);
        break;
      case LegendEntry::kDot:
      case LegendEntry::kMarker:
        cv::circle(img, {x0 + swatch_w / 2, cy}, font.height / 2 + 1, e.color, cv::FILLED,
                   cv::LINE_AA);
        if (e.swatch == LegendEntry::kMarker) {
          cv::circle(img, {x0 + swatch_w / 2, cy}, font.height / 2 + 1, kInk, 1, cv::LINE_AA);
        }
        break;
    }
    font.put(&img, e.text, {x0 + swatch_w + pad, cy + font.height / 2});
    y += row_h;
  }
  if (bar_px > 0) {
    if (!entries.empty()) y += row_h / 2;
    const int bar_h = std::max(3, font.height / 3);
    cv::rectangle(img, {x0, y + row_h / 2 - bar_h}, {x0 + bar_px - 1, y + row_h / 2 - 1}, kInk,
                  cv::FILLED);
    cv::line(img, {x0, y + row_h / 4}, {x0, y + row_h / 2 + bar_h}, kInk, 1);
    cv::line(img, {x0 + bar_px - 1, y + row_h / 4}, {x0 + bar_px - 1, y + row_h / 2 + bar_h}, kInk,
             1);
    const std::string label = metre_label(bar_m, bar_m) + " m";
    font.put(&img, label, {x0, y + row_h + font.height});
  }
  layout->map_left_px = left;
  layout->map_top_px = top;
  layout->scale_bar_m = bar_px > 0 ? bar_m : 0.0;
  return img;
}

}  // namespace

RgbImage render_map(const OrchardMap& map, const RenderOverlay& overlay) {
  const GridGeometry& g = map.cost.geometry;
  if (g.width <= 0 || g.height <= 0 || map.cost.data.size() != g.size()) {
    throw std::invalid_argument("render: the map has no cost map");
  }
  if (overlay.max_side_px <= 0) throw std::invalid_argument("render: max_side_px must be > 0");
  check_on_map(g, overlay);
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
  RgbImage out;
  out.px_per_m = scale / g.resolution_m;
  const RenderOverlay& o = overlay;
  if (o.legend || o.scale_bar || o.grid || !o.title.empty()) {
    img = annotate(map, o, img, out.px_per_m, &out);
  }
  cv::cvtColor(img, img, cv::COLOR_BGR2RGB);
  out.width = img.cols;
  out.height = img.rows;
  out.pixels.assign(img.data, img.data + img.total() * img.elemSize());
  return out;
}

void write_png(const RgbImage& image, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png") {  // not inferred: a file under another name than asked would surprise
    const std::string stem = std::filesystem::path(path).replace_extension().string();
    throw std::invalid_argument(
        "render: output '" + path + "': " +
        (ext.empty() ? std::string("no extension") : "'" + ext + "' is not supported") +
        "; only PNG is written, name it '" + stem + ".png'");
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
