// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the files of a map directory. A small good map is saved once; each input
// replaces one of its files (the first byte picks which, the rest is the content), load_map reads
// the directory, and the good file is put back.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "agronav/mapping/orchard_map.hpp"
#include "fuzz_support.hpp"

namespace {

// Appended to, never reordered: the first byte of the committed corpus picks a file by index.
const char* const kFiles[] = {"map.yaml",      "map.pgm",      "costmap.pgm",
                              "trunks.csv",    "rows.geojson", "graph.geojson",
                              "agronav.yaml",  "planning_graph.geojson"};
constexpr std::size_t kFileCount = sizeof kFiles / sizeof kFiles[0];

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Three rows of five trees, 4 m apart, on a 0.2 m grid, with graph edges up to 2 m: a map of
// about 100 kB (the default 0.2 m edges give 420 kB of planning graph alone). A Release
// load_map reads it in 4 ms instead of 17; under the fuzzer's instrumentation a process runs
// 70-90 inputs/s, spent mostly in yaml-cpp and libFuzzer's own bookkeeping.
const std::string& good_map() {
  static const std::string dir = [] {
    std::vector<agronav::Trunk> trees;
    for (int r = 0; r < 3; ++r) {
      for (int i = 0; i < 5; ++i) {
        agronav::Trunk t;
        t.center_m = {2.0 * i, 4.0 * r};
        t.radius_m = 0.1;
        trees.push_back(t);
      }
    }
    agronav::MapConfig config;
    config.grid.resolution_m = 0.2;
    config.graph.l_max_m = 2.0;
    const std::string d = (agronav::fuzz::scratch() / "map").string();
    agronav::save_map(agronav::build_map_from_trees(trees, config), d);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::vector<std::string> originals;
  const std::filesystem::path dir = good_map();
  if (originals.empty()) {
    for (const char* f : kFiles) originals.push_back(slurp(dir / f));
  }
  if (size == 0) return 0;
  const std::size_t k = data[0] % kFileCount;
  {
    std::ofstream out(dir / kFiles[k], std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  agronav::fuzz::expect_total([&] { agronav::load_map(dir.string()); });
  std::ofstream restore(dir / kFiles[k], std::ios::binary | std::ios::trunc);
  restore << originals[k];
  return 0;
}
