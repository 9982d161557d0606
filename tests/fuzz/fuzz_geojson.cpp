// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: one GeoJSON file read as surveyed tree lines, as a route graph and as the
// tree rows of a map directory.
#include <cstddef>
#include <cstdint>

#include "agronav/mapping/graph.hpp"
#include "agronav/mapping/inputs.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = agronav::fuzz::write_input("lines.geojson", data, size);
  agronav::fuzz::expect_total([&] { agronav::read_tree_lines_geojson(path); });
  agronav::fuzz::expect_total([&] { agronav::read_route_graph_geojson(path); });
  agronav::fuzz::expect_total([&] { agronav::read_rows_geojson(path); });
  return 0;
}
