// SPDX-License-Identifier: Apache-2.0
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"

namespace agronav::cli {
namespace {

namespace fs = std::filesystem;

// The sample cloud: installed under share/agronav/samples, or in the source tree for a build tree.
fs::path find_sample() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const char* name = "lfuji_frame_0000.pcd";
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/agronav/samples" / name;
    if (fs::exists(installed, ec)) return installed;
  }
  const fs::path source = fs::path(AGRONAV_SOURCE_DIR) / "examples/data" / name;
  if (fs::exists(source, ec)) return source;
  throw std::runtime_error(std::string("demo: sample cloud '") + name +
                           "' is neither installed nor in the source tree");
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the main job on the embedded default sample");
  auto out_dir = std::make_shared<std::string>();
  cmd->add_option("-o,--output", *out_dir, "directory for the demo's outputs (unused until the planner lands)");
  cmd->callback([] {
    const fs::path sample = find_sample();
    std::cout << "agronav demo: describing the sample orchard cloud\n";
    print_info(sample.string());
  });
}

}  // namespace agronav::cli
