// SPDX-License-Identifier: Apache-2.0
// agronav_plan: the native command-line tool (see the README's CLI reference).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "agronav/core/version.hpp"
#include "commands.hpp"

namespace {

// An error on one line: third-party messages (OpenCV's) may hold several.
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') {
      out += ' ';
    } else if (c != '\r') {
      out += c;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace agronav::cli;
  CLI::App app{"agronav_plan: row-centered global paths for orchard robots (AGRO-Nav)",
               "agronav_plan"};
  app.set_version_flag("--version", std::string("agronav_plan ") + agronav::version());
  app.require_subcommand(1);
  add_info_command(app);
  add_simulate_commands(app);
  add_map_commands(app);
  add_plan_commands(app);
  add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  } catch (const ExitRequest& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "agronav_plan: error: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}
