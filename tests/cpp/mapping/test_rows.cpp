// SPDX-License-Identifier: Apache-2.0
// Row fitting against layouts with known rows: every true row found once, direction, endpoints,
// curved rows as polylines, false trunks and gaps, and the error cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/core/geometry.hpp"
#include "agronav/mapping/rows.hpp"
#include "layouts.hpp"

namespace agronav {
namespace {

using test::block;
using test::BlockLayout;
using test::Disturbance;
using test::Layout;

constexpr double kDeg = kPi / 180.0;

struct RowScene {
  const char* name;
  std::vector<BlockLayout> blocks;
  Disturbance disturbance;
};

std::vector<RowScene> scenes() {
  std::vector<RowScene> s;
  s.push_back({"full_density", {block(0.0)}, {}});
  s.push_back({"density_0_7_rotated", {block(0.3)}, {0.7, 0, 0.0, false, 11}});
  s.push_back({"gaps_false_trunk", {block(1.2)}, {1.0, 4, 0.0, true, 3}});
  s.push_back({"gaps3_density_noise", {block(-2.0)}, {0.8, 3, 0.03, true, 5}});
  s.push_back({"narrow_noisy_3_5x1_8", {block(-0.7, {0, 0}, 3.5, 1.8)}, {1.0, 0, 0.05, false, 9}});
  s.push_back({"vertical_rows", {block(kPi / 2)}, {0.7, 0, 0.02, false, 13}});
  s.push_back({"two_blocks",
               {block(0.2), block(1.3, {140.0, 20.0}, 3.5, 2.0, 6, 30)},
               {0.7, 0, 0.02, false, 17}});
  return s;
}

class RowFitScene : public ::testing::TestWithParam<RowScene> {};

/// Matches every fitted row to the true row of its trunks; checks purity and uniqueness.
std::map<int, int> match_rows(const Layout& L, const std::vector<TreeRow>& rows) {
  std::map<int, int> truth_to_fit;
  for (std::size_t f = 0; f < rows.size(); ++f) {
    std::map<int, int> votes;
    for (int id : rows[f].trunk_ids) {
      EXPECT_GE(id, 0);
      EXPECT_LT(id, static_cast<int>(L.trunks.size()));
      votes[L.truth_row[id]]++;
    }
    EXPECT_EQ(votes.size(), 1u) << "fitted row " << f << " mixes trunks of several true rows";
    const int t = votes.begin()->first;
    EXPECT_GE(t, 0) << "fitted row " << f << " is made of false trunks";
    EXPECT_EQ(truth_to_fit.count(t), 0u) << "true row " << t << " found twice";
    truth_to_fit[t] = static_cast<int>(f);
  }
  return truth_to_fit;
}

TEST_P(RowFitScene, EveryTrueRowFoundOnceWithDirectionAndEndpoints) {
  const auto& sc = GetParam();
  const Layout L = test::make_layout(sc.blocks, sc.disturbance);
  const auto rows = fit_rows(L.trunks);
  ASSERT_EQ(rows.size(), L.rows.size());
  const auto m = match_rows(L, rows);
  ASSERT_EQ(m.size(), L.rows.size());
  double worst_dir = 0.0, worst_end = 0.0;
  for (const auto& [t, f] : m) {
    const auto& tr = L.rows[t];
    const auto& fr = rows[f];
    // Every kept trunk of the true row is in the fitted row.
    int kept = 0;
    for (std::size_t i = 0; i < L.trunks.size(); ++i) kept += L.truth_row[i] == t;
    EXPECT_EQ(static_cast<int>(fr.trunk_ids.size()), kept) << "true row " << t;
    EXPECT_EQ(fr.line.size(), 2u) << "a straight row stays one segment (true row " << t << ")";
    const Eigen::Vector2d u_true = (tr.line.back() - tr.line.front()).normalized();
    const Eigen::Vector2d u_fit = row_direction(fr);
    const double ang = std::acos(std::min(1.0, std::abs(u_true.dot(u_fit)))) / kDeg;
    worst_dir = std::max(worst_dir, ang);
    EXPECT_LE(ang, 0.5) << "direction error of true row " << t;
    // Endpoints: along the row within 0.5 m of the extreme kept trunks' positions.
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < L.trunks.size(); ++i) {
      if (L.truth_row[i] != t) continue;
      const double s = (Layout::position(sc.blocks[tr.block], 0, L.truth_index[i]) -
                        Layout::position(sc.blocks[tr.block], 0, 0))
                           .dot(u_true);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    double a = (fr.line.front() - tr.line.front()).dot(u_true);
    double b = (fr.line.back() - tr.line.front()).dot(u_true);
    if (a > b) std::swap(a, b);
    worst_end = std::max({worst_end, std::abs(a - lo), std::abs(b - hi)});
    EXPECT_LE(std::abs(a - lo), 0.5) << "start of true row " << t;
    EXPECT_LE(std::abs(b - hi), 0.5) << "end of true row " << t;
    EXPECT_LE(test::dist_to_polyline(
                  fr.line.front(), {tr.line.front() - 1e3 * u_true, tr.line.back() + 1e3 * u_true}),
              0.15);
  }
  RecordProperty("worst_direction_deg", std::to_string(worst_dir));
  RecordProperty("worst_endpoint_m", std::to_string(worst_end));
}

INSTANTIATE_TEST_SUITE_P(Layouts, RowFitScene, ::testing::ValuesIn(scenes()),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(FitRows, RowsPointTheSameWayAndTheLongestToPositiveX) {
  for (double heading : {kPi - 0.3, kPi / 2, -kPi / 2 + 1e-4}) {
    const Layout L = test::make_layout({block(heading)}, {0.8, 0, 0.02, false, 2});
    const auto rows = fit_rows(L.trunks);
    ASSERT_FALSE(rows.empty());
    std::size_t longest = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (polyline_length(rows[k].line) > polyline_length(rows[longest].line)) longest = k;
    }
    const Eigen::Vector2d u0 = row_direction(rows[longest]);
    EXPECT_TRUE(u0.x() > 0.0 || (u0.x() == 0.0 && u0.y() > 0.0));
    for (const auto& r : rows) EXPECT_GT(row_direction(r).dot(u0), 0.9) << "heading " << heading;
  }
}

TEST(FitRows, CurvedRowsBecomePolylinesWithin15cm) {
  double worst_all = 0.0;
  std::size_t vertices = 0;
  for (double density : {1.0, 0.7}) {
    const BlockLayout b = block(0.4, {0, 0}, 4.0, 2.5, 6, 50, 150.0);
    const Layout L = test::make_layout({b}, {density, 0, 0.0, false, 21});
    const auto rows = fit_rows(L.trunks);
    ASSERT_EQ(rows.size(), L.rows.size()) << "density " << density;
    const auto m = match_rows(L, rows);
    for (const auto& [t, f] : m) {
      const auto& tr = L.rows[t];
      EXPECT_GE(rows[f].line.size(), 3u) << "a curved row becomes a polyline";
      vertices = std::max(vertices, rows[f].line.size());
      // Sample the fitted polyline densely: its distance to the true arc.
      double worst = 0.0;
      const auto& line = rows[f].line;
      for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        for (int s = 0; s <= 20; ++s) {
          const Eigen::Vector2d p = line[k] + (line[k + 1] - line[k]) * (s / 20.0);
          worst = std::max(worst, std::abs((p - tr.arc_center).norm() - tr.arc_radius));
        }
      }
      EXPECT_LE(worst, 0.15) << "true row " << t << " density " << density;
      worst_all = std::max(worst_all, worst);
    }
  }
  RecordProperty("worst_polyline_error_m", std::to_string(worst_all));
  RecordProperty("max_vertices", std::to_string(vertices));
}

TEST(FitRows, FalseTrunkBetweenRowsIsLeftOut) {
  const Layout L = test::make_layout({block(0.5)}, {1.0, 0, 0.0, true, 1});
  const auto rows = fit_rows(L.trunks);
  const int false_id = static_cast<int>(L.trunks.size()) - 1;
  ASSERT_EQ(L.truth_row[false_id], -1);
  for (const auto& r : rows) {
    for (int id : r.trunk_ids) EXPECT_NE(id, false_id);
  }
}

// Suckers, weed clumps and blobs pulled off their tree stand 0.35-0.7 m beside a row, often in
// pairs on both sides of it; on the slam presets' clouds such a pair split a row in two (4 of 20
// seeds at 5 ground points per m^2). Over 40 random straight and curved blocks shaped like the
// real apple block (rows 3.5-4 m, trees 1.1-1.8 m apart) with one tree in 50 disturbed so: every
// true row comes out as one row, no fitted row mixes rows, and the rows keep to their true lines.
// Before the trunks beside the row were left out, 49 of 255 such rows came out split, 1 fitted
// row mixed two rows and 86 ran more than 0.15 m off their true line. Of these 253 rows (the
// draws made in one order with every compiler), 1 comes out split and 4 run off their line at
// an end. Before, 5-6 did (the count differed between gcc and clang): the line now leaves out
// an end trunk beside the row's curve next to the row (not across a gap, where the curve's
// extrapolation says little) and runs on to where it stands along the row, and one ran 3 m off
// in its middle, where a join had brought in a trunk from 16 m away that its chain neighbours,
// all beyond 10 m, never judged.
TEST(FitRows, TrunksBesideTheRowNeitherSplitNorMixIt) {
  int true_rows = 0, split = 0, mixed = 0, beside_inside = 0, off_line = 0;
  for (unsigned seed = 0; seed < 40; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // One draw per statement: the order of calls in one argument list differs by compiler.
    const double heading = 2.0 * kPi * u(rng);
    const double row_spacing = 3.5 + 0.5 * u(rng);
    const double tree_spacing = 1.1 + 0.7 * u(rng);
    const int n_rows = 4 + static_cast<int>(5 * u(rng));
    const int n_trees = 30 + static_cast<int>(20 * u(rng));
    BlockLayout b = block(heading, {0, 0}, row_spacing, tree_spacing, n_rows, n_trees);
    // A third of the blocks curved: rows bend by up to 60 degrees over their length, and the
    // outer rows' trees stand at most 10 % farther apart than the inner rows' (concentric arcs).
    const double length = (b.trees - 1) * b.tree_spacing;
    const double width = (b.rows - 1) * b.row_spacing;
    if (seed % 3 == 2) {
      b.curve_radius = std::max({length / (kPi / 3.0), 10.0 * width, 40.0}) * (1.0 + u(rng));
    }
    Layout L = test::make_layout({b}, {0.85 + 0.15 * u(rng), 0, 0.03, false, seed + 100});
    const std::size_t n_true = L.trunks.size();
    // A trunk beside one tree in 50; every other such tree is itself pulled off the row to the
    // other side (its detection is then beside the row too).
    for (std::size_t i = 0; i < n_true; ++i) {
      if (u(rng) >= 0.02 || L.truth_index[i] == 0 || L.truth_index[i] == b.trees - 1) continue;
      const Eigen::Vector2d p = L.trunks[i].center_m;
      const Eigen::Vector2d along =
          (Layout::position(b, 0, L.truth_index[i] + 1) - Layout::position(b, 0, L.truth_index[i]))
              .normalized();
      const Eigen::Vector2d across(-along.y(), along.x());
      const double side = u(rng) < 0.5 ? -1.0 : 1.0;
      Trunk t;
      const double off = 0.35 + 0.35 * u(rng);
      const double shift = (u(rng) - 0.5) * 0.8;
      t.center_m = p + side * off * across + shift * along;
      t.radius_m = 0.1;
      L.trunks.push_back(t);
      L.truth_row.push_back(-1);
      L.truth_index.push_back(-1);
      if (u(rng) < 0.5) {
        L.trunks[i].center_m = p - side * (0.35 + 0.15 * u(rng)) * across;
        L.truth_row[i] = -1;
      }
    }
    const auto rows = fit_rows(L.trunks);
    std::map<int, int> pieces;
    for (const auto& row : rows) {
      std::map<int, int> truth;
      for (int id : row.trunk_ids) truth[L.truth_row[id]]++;
      const std::size_t n = row.trunk_ids.size();
      // A trunk beside the row counts against the row unless it is the row's first or last.
      for (std::size_t q = 1; q + 1 < n; ++q) beside_inside += L.truth_row[row.trunk_ids[q]] < 0;
      truth.erase(-1);
      if (truth.size() != 1) {
        ++mixed;
        continue;
      }
      const int r = truth.begin()->first;
      ++pieces[r];
      double worst = 0.0;
      for (const auto& p : row.line) worst = std::max(worst, distance_to_polyline(p, L.rows[r].line));
      off_line += worst > 0.15;
    }
    for (int r = 0; r < b.rows; ++r) {
      ++true_rows;
      split += pieces[r] != 1;
    }
  }
  EXPECT_EQ(mixed, 0);
  EXPECT_LE(split, true_rows / 100) << "of " << true_rows << " rows";
  EXPECT_LE(beside_inside, true_rows / 50) << "of " << true_rows << " rows";
  EXPECT_LE(off_line, true_rows / 50) << "of " << true_rows << " rows";
  std::printf("rows %d, split %d, mixed %d, trunks beside inside a row %d, rows off their line %d\n",
              true_rows, split, mixed, beside_inside, off_line);
}

TEST(FitRows, NoTrunksOrNoRowsThrowNamingTheStage) {
  try {
    fit_rows({});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row fitting"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no tree rows found"), std::string::npos) << e.what();
  }
  // Scattered trunks far apart: no line of four.
  std::vector<Trunk> scattered;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 200.0);
  for (int i = 0; i < 30; ++i) {
    Trunk t;
    t.center_m = {u(rng), u(rng)};
    scattered.push_back(t);
  }
  try {
    fit_rows(scattered);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row fitting: no tree rows found"), std::string::npos)
        << e.what();
  }
}

TEST(FitRows, BadInputThrows) {
  std::vector<Trunk> t(5);
  for (int i = 0; i < 5; ++i) t[i].center_m = {2.5 * i, 0.0};
  t[2].center_m.x() = std::nan("");
  EXPECT_THROW(fit_rows(t), std::invalid_argument);
  t[2].center_m.x() = 5.0;
  RowFitConfig c;
  c.max_gap_m = 0.0;
  EXPECT_THROW(fit_rows(t, c), std::invalid_argument);
  c = RowFitConfig{};
  c.min_trunks = 1;
  EXPECT_THROW(fit_rows(t, c), std::invalid_argument);
  EXPECT_EQ(fit_rows(t).size(), 1u);
}

TEST(FitRows, MinTrunksRejectsShortRows) {
  std::vector<Trunk> t(3);
  for (int i = 0; i < 3; ++i) t[i].center_m = {2.5 * i, 0.0};
  EXPECT_THROW(fit_rows(t), std::invalid_argument);
  RowFitConfig c;
  c.min_trunks = 3;
  EXPECT_EQ(fit_rows(t, c).size(), 1u);
}

}  // namespace
}  // namespace agronav
