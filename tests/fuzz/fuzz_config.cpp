// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: map configuration YAML (a config file, or the agronav.yaml of a map).
#include <cstddef>
#include <cstdint>
#include <string>

#include "agronav/mapping/orchard_map.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = agronav::fuzz::write_input("config.yaml", data, size);
  agronav::fuzz::expect_total([&] { agronav::load_map_config(path); });
  return 0;
}
