// SPDX-License-Identifier: Apache-2.0
// The process-wide input limits (io.hpp).
#include <mutex>
#include <stdexcept>

#include "agronav/core/io.hpp"

namespace agronav {
namespace {

std::mutex& limits_mutex() {
  static std::mutex m;
  return m;
}

InputLimits& limits_in_force() {
  static InputLimits limits;
  return limits;
}

}  // namespace

InputLimits input_limits() {
  const std::lock_guard<std::mutex> lock(limits_mutex());
  return limits_in_force();
}

void set_input_limits(const InputLimits& limits) {
  if (limits.max_points == 0 || limits.max_grid_cells == 0 || limits.max_graph_nodes == 0) {
    throw std::invalid_argument("input limits: every limit must be at least 1");
  }
  const std::lock_guard<std::mutex> lock(limits_mutex());
  limits_in_force() = limits;
}

}  // namespace agronav
