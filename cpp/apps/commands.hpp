// SPDX-License-Identifier: Apache-2.0
// The subcommands of agronav_plan; each registers itself on the top-level app.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace agronav::cli {

/// Exit codes shared by every subcommand (README, "CLI reference"): 0 success, 1 no path, 2 bad
/// input or usage.
constexpr int kExitOk = 0;
constexpr int kExitNoPath = 1;
constexpr int kExitBadInput = 2;

/// A command's outcome when it is not plain success; thrown from a callback, caught in main.
struct ExitRequest {
  int code;
};

void add_info_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_simulate_commands(CLI::App& app);  // simulate
void add_map_commands(CLI::App& app);       // map, export-tmap, dump-config
void add_plan_commands(CLI::App& app);      // plan, cover, render

/// Prints `info` for a cloud file, a map YAML or a map directory to stdout.
void print_info(const std::string& path);

}  // namespace agronav::cli
