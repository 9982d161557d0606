// SPDX-License-Identifier: Apache-2.0
// Shared by the libFuzzer targets: each writes its input to a file of this process (the parsers
// read paths) and calls one parser, which must return or throw std::invalid_argument. Any other
// exception escapes to std::terminate, and libFuzzer reports it as a crash.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace agronav::fuzz {

/// A scratch directory of this process under $TMPDIR (or /tmp), made once and removed when the
/// process exits normally (libFuzzer ends a run with exit(), so static destructors run; a crash
/// leaves it behind beside the crash's artifact).
inline const std::filesystem::path& scratch() {
  struct Scratch {
    std::filesystem::path dir;
    Scratch() {
      const char* tmp = std::getenv("TMPDIR");
      dir = std::filesystem::path(tmp ? tmp : "/tmp") /
            ("agronav-fuzz-" + std::to_string(::getpid()));
      std::filesystem::create_directories(dir);
    }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    ~Scratch() {
      std::error_code ec;  // never throw from a destructor at exit
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch s;
  return s.dir;
}

/// Writes `size` bytes to `name` in the scratch directory and returns its path.
inline std::string write_input(const std::string& name, const std::uint8_t* data,
                               std::size_t size) {
  const std::filesystem::path p = scratch() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

/// Runs `parse`; a std::invalid_argument (a refused input) is the expected way to fail.
template <typename F>
void expect_total(F&& parse) {
  try {
    parse();
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace agronav::fuzz
