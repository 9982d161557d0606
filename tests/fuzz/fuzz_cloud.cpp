// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: a cloud file (the extension is AGRONAV_FUZZ_EXT, ".pcd" or ".ply").
#include <cstddef>
#include <cstdint>

#include "agronav/core/io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = agronav::fuzz::write_input(std::string("cloud") + AGRONAV_FUZZ_EXT,
                                                      data, size);
  agronav::fuzz::expect_total([&] { agronav::inspect_cloud(path); });
  return 0;
}
