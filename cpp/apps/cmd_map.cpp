// SPDX-License-Identifier: Apache-2.0
#include "commands.hpp"

namespace agronav::cli {

void add_map_commands(CLI::App& /*app*/) {}

}  // namespace agronav::cli
