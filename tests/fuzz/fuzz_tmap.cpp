// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: a STRANDS topological map (.tmap), read and turned into a graph.
#include <cstddef>
#include <cstdint>

#include "agronav/mapping/tmap.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = agronav::fuzz::write_input("map.tmap", data, size);
  agronav::fuzz::expect_total([&] { agronav::tmap_to_graph(agronav::read_tmap(path)); });
  return 0;
}
