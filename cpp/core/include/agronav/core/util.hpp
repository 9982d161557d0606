// SPDX-License-Identifier: Apache-2.0
// Private helpers shared by the library's sources (not installed).
#pragma once

#include <charconv>
#include <chrono>
#include <string>

namespace agronav::detail {

using Clock = std::chrono::steady_clock;

/// Wall time since `t0` [ms].
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Shortest text that reads back as the same double, always with a decimal point or exponent
/// (YAML's .inf / .nan for the non-finite values), so a written number reads back as a float.
inline std::string format_double(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s == "inf") return ".inf";
  if (s == "-inf") return "-.inf";
  if (s == "nan" || s == "-nan") return ".nan";
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace agronav::detail
