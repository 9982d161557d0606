// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: a Nav2 map_server map. The input is the YAML, then optionally a line
// "---image---" and the bytes of the image, written as both map.pgm and map.png beside it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "agronav/core/io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char kSplit[] = "\n---image---\n";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = text.find(kSplit);
  const std::size_t yaml_size = cut == std::string::npos ? size : cut;
  const std::string yaml = agronav::fuzz::write_input("map.yaml", data, yaml_size);
  const std::size_t at = cut == std::string::npos ? size : cut + std::strlen(kSplit);
  agronav::fuzz::write_input("map.pgm", data + at, size - at);
  agronav::fuzz::write_input("map.png", data + at, size - at);
  agronav::fuzz::expect_total([&] { agronav::read_nav2_map(yaml); });
  return 0;
}
