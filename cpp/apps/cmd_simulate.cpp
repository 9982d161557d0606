// SPDX-License-Identifier: Apache-2.0
// agronav_plan simulate: a synthetic orchard as cloud.pcd (binary) and truth.json.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "agronav/core/geometry.hpp"
#include "agronav/core/io.hpp"
#include "agronav/core/util.hpp"
#include "agronav/eval/synthetic.hpp"
#include "commands.hpp"

namespace agronav::cli {

using detail::Clock;
using detail::ms_since;
namespace {

struct SimulateArgs {
  std::string out_dir;
  std::string preset = "default";
  std::uint64_t seed = 1;
  bool seed_given = false;
  double density = -1.0;
  double point_spacing_m = -1.0;
  double outlier_fraction = -1.0;
  double trunk_position_noise_m = -1.0;
  double ground_slope = -100.0;
  double undulation_m = -1.0;
  int rows = 0;
  int trees_per_row = 0;
  double heading_deg = -1000.0;
  double curve_radius_m = -1.0;
  bool sides_only = false;
  double ground_points_per_m2 = -1.0;
  double ground_hole_fraction = -1.0;
  double voxel_leaf_m = -1.0;
  double drift_m = -1.0;
  int max_missing_run = -1;
  double far_structures_m = -1.0;
};

void run_simulate(const SimulateArgs& a) {
  OrchardSpec spec = orchard_preset(a.preset);
  if (a.seed_given) spec.seed = a.seed;
  if (a.density >= 0.0) spec.density = a.density;
  if (a.point_spacing_m >= 0.0) spec.point_spacing_m = a.point_spacing_m;
  if (a.outlier_fraction >= 0.0) spec.outlier_fraction = a.outlier_fraction;
  if (a.trunk_position_noise_m >= 0.0) spec.trunk_position_noise_m = a.trunk_position_noise_m;
  if (a.ground_slope > -100.0) spec.ground_slope = a.ground_slope;
  if (a.undulation_m >= 0.0) spec.undulation_m = a.undulation_m;
  if (a.sides_only) spec.trunk_sides_only = true;
  if (a.ground_points_per_m2 >= 0.0) spec.ground_points_per_m2 = a.ground_points_per_m2;
  if (a.ground_hole_fraction >= 0.0) spec.ground_hole_fraction = a.ground_hole_fraction;
  if (a.voxel_leaf_m >= 0.0) spec.voxel_leaf_m = a.voxel_leaf_m;
  if (a.drift_m >= 0.0) spec.drift_m = a.drift_m;
  if (a.max_missing_run >= 0) spec.max_missing_run = a.max_missing_run;
  if (a.far_structures_m >= 0.0) spec.far_structures_m = a.far_structures_m;
  for (auto& b : spec.blocks) {
    if (a.rows > 0) b.rows = a.rows;
    if (a.trees_per_row > 0) b.trees_per_row = a.trees_per_row;
    if (a.heading_deg > -1000.0) b.heading_rad = a.heading_deg * kPi / 180.0;
    if (a.curve_radius_m >= 0.0) b.curve_radius_m = a.curve_radius_m;
  }
  const auto t0 = Clock::now();
  const SyntheticOrchard o = simulate_orchard(spec);
  const double ms = ms_since(t0);

  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (ec || !fs::is_directory(a.out_dir)) {
    throw std::invalid_argument("-o '" + a.out_dir + "': cannot create the directory");
  }
  const std::string cloud_path = (fs::path(a.out_dir) / "cloud.pcd").string();
  const std::string truth_path = (fs::path(a.out_dir) / "truth.json").string();
  write_cloud_pcd(cloud_path, o.cloud);
  std::ofstream js(truth_path);
  js << truth_to_json(o.truth) << "\n";
  if (!js) throw std::runtime_error("cannot write '" + truth_path + "'");
  std::printf("orchard:  preset %s, seed %llu, %zu blocks\n", a.preset.c_str(),
              static_cast<unsigned long long>(spec.seed), spec.blocks.size());
  std::printf("points:   %lld (%.0f ms)\n", static_cast<long long>(o.cloud.rows()), ms);
  std::printf("trees:    %zu, rows %zu, corridors %zu\n", o.truth.trees.size(),
              o.truth.rows.size(), o.truth.corridors.size());
  std::printf("wrote:    %s, %s\n", cloud_path.c_str(), truth_path.c_str());
}

}  // namespace

void add_simulate_commands(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  std::string presets;
  for (const auto& n : orchard_preset_names()) presets += (presets.empty() ? "" : ", ") + n;
  auto* cmd = app.add_subcommand(
      "simulate", "Write a synthetic orchard: DIR/cloud.pcd (binary PCD) and DIR/truth.json");
  cmd->add_option("-o,--output", args->out_dir, "output directory (created)")->required();
  cmd->add_option("--preset", args->preset, "orchard preset: " + presets)
      ->check(CLI::IsMember(orchard_preset_names()));
  cmd->add_option_function<std::uint64_t>(
      "--seed", [args](std::uint64_t s) { args->seed = s, args->seed_given = true; },
      "random seed (the same seed gives the same orchard)");
  cmd->add_option("--density", args->density, "fraction of tree positions kept")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--point-spacing", args->point_spacing_m, "surface sampling [m]")
      ->check(CLI::Range(0.005, 10.0));
  cmd->add_option("--outliers", args->outlier_fraction, "fraction of uniform outliers")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--position-noise", args->trunk_position_noise_m,
                  "std. dev. of tree positions [m]")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--slope", args->ground_slope, "ground slope [rise/run]")
      ->check(CLI::Range(-1.0, 1.0));
  cmd->add_option("--undulation", args->undulation_m, "ground undulation amplitude [m]")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--rows", args->rows, "rows per block")->check(CLI::Range(1, 100000));
  cmd->add_option("--trees-per-row", args->trees_per_row, "tree positions per row")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--heading-deg", args->heading_deg, "row heading of every block [deg]")
      ->check(CLI::Range(-360.0, 360.0));
  cmd->add_option("--curve-radius", args->curve_radius_m, "0 straight, else arc radius [m]")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_flag("--sides-only", args->sides_only,
                "keep only trunk sides facing the corridors (sparse feature map)");
  cmd->add_option("--ground-density", args->ground_points_per_m2,
                  "ground as random points at this density [1/m2] (0: the jittered grid)")
      ->check(CLI::Range(0.0, 10000.0));
  cmd->add_option("--ground-holes", args->ground_hole_fraction,
                  "with --ground-density: fraction of 1 m cells without ground points")
      ->check(CLI::Range(0.0, 0.99));
  cmd->add_option("--voxel-leaf", args->voxel_leaf_m,
                  "voxel-downsample the whole cloud at this leaf [m] (0: off)")
      ->check(CLI::Number);
  cmd->add_option("--drift", args->drift_m, "SLAM drift of the trees along their rows [m]")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--max-missing-run", args->max_missing_run,
                  "missing trees come in runs of 1 to N positions (0: one by one)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--far-structures", args->far_structures_m,
                  "a building, a fence, bushes and stray returns up to this far out [m] (0: none)")
      ->check(CLI::Range(0.0, 10000.0));
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace agronav::cli
