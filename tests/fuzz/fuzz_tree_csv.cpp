// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: a tree-position CSV.
#include <cstddef>
#include <cstdint>

#include "agronav/mapping/inputs.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = agronav::fuzz::write_input("trees.csv", data, size);
  agronav::fuzz::expect_total([&] { agronav::read_tree_csv(path); });
  return 0;
}
