// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: a Nav2 map_server map. The input is the YAML, then optionally a line
// "---image---" and the bytes of the image, written as both map.pgm and map.png beside it.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "agronav/core/io.hpp"
#include "fuzz_support.hpp"

namespace {

// A mutation almost never leaves a PNG chunk's CRC right, and a wrong CRC ends the decoding at
// that chunk. For inputs whose last byte is odd the harness writes every chunk's CRC anew, so the
// fuzzer reaches libpng's decoding too; the other half keep testing the CRC checks.
void fix_png_crcs(std::string* png) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (png->size() < 8 || png->compare(0, 8, kSignature, 8) != 0) return;
  auto* b = reinterpret_cast<unsigned char*>(&(*png)[0]);
  for (std::size_t at = 8; png->size() - at >= 12;) {
    const std::size_t length = (std::size_t{b[at]} << 24) | (std::size_t{b[at + 1]} << 16) |
                               (std::size_t{b[at + 2]} << 8) | b[at + 3];
    if (length > png->size() - at - 12) return;
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0, nullptr, 0), b + at + 4, static_cast<uInt>(length + 4)));
    for (int k = 0; k < 4; ++k) {
      b[at + 8 + length + k] = static_cast<unsigned char>(crc >> (24 - 8 * k));
    }
    at += 12 + length;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char kSplit[] = "\n---image---\n";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = text.find(kSplit);
  const std::size_t yaml_size = cut == std::string::npos ? size : cut;
  const std::string yaml = agronav::fuzz::write_input("map.yaml", data, yaml_size);
  const std::size_t at = cut == std::string::npos ? size : cut + std::strlen(kSplit);
  std::string image(text, at);
  if (size > 0 && (data[size - 1] & 1U)) fix_png_crcs(&image);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(image.data());
  agronav::fuzz::write_input("map.pgm", bytes, image.size());
  agronav::fuzz::write_input("map.png", bytes, image.size());
  agronav::fuzz::expect_total([&] { agronav::read_nav2_map(yaml); });
  return 0;
}
