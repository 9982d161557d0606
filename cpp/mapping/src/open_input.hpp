// SPDX-License-Identifier: Apache-2.0
// Opening an input file of the mapping stage with an error that names it (private header).
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace agronav::detail {

/// `path` opened for reading; throws std::invalid_argument "PATH: a directory, not a WHAT" or
/// "PATH: cannot open the WHAT (missing or unreadable)".
inline std::ifstream open_input(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(path + ": a directory, not a " + what);
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    throw std::invalid_argument(path + ": cannot open the " + what + " (missing or unreadable)");
  }
  return f;
}

}  // namespace agronav::detail
