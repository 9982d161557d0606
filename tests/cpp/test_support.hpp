// SPDX-License-Identifier: Apache-2.0
// Helpers shared by the GoogleTest suites: real-data paths and scratch directories.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

namespace agronav::test {

/// Root of the shared real data: $AGRONAV_DATA, else the path CMake was given.
inline std::filesystem::path data_root() {
  if (const char* env = std::getenv("AGRONAV_DATA")) return env;
  return AGRONAV_TEST_DATA_DIR;
}

/// True when the real data must be present (CI sets AGRONAV_REQUIRE_DATA=1).
inline bool data_required() {
  const char* env = std::getenv("AGRONAV_REQUIRE_DATA");
  return env && std::string(env) == "1";
}

/// A fresh, empty directory under the system temp dir, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("agronav-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// The message of the std::invalid_argument that `f` throws; a test failure when `f` throws
/// nothing or another exception type (the message is then "").
template <typename F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw another exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "did not throw std::invalid_argument";
  return {};
}

}  // namespace agronav::test

/// Skips the test when the shared real data is absent, unless it is required (then it fails).
#define AGRONAV_REQUIRE_DATA_FILE(p)                                                \
  do {                                                                              \
    if (!std::filesystem::exists(p)) {                                              \
      if (::agronav::test::data_required()) FAIL() << "missing real data: " << (p); \
      GTEST_SKIP() << "real data not found: " << (p);                               \
    }                                                                               \
  } while (0)
