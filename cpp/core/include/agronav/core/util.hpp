// SPDX-License-Identifier: Apache-2.0
// Private helpers shared by the library's sources (not installed).
#pragma once

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <exception>
#include <new>
#include <stdexcept>
#include <functional>
#include <string>
#include <vector>

namespace agronav::detail {

using Clock = std::chrono::steady_clock;

/// A binary min-heap (by Item's operator>) over a vector that keeps its capacity between
/// searches: the open lists of the grid and route searches.
template <typename Item>
class MinHeap {
 public:
  bool empty() const { return items_.empty(); }
  void clear() { items_.clear(); }
  void push(const Item& item) {
    items_.push_back(item);
    std::push_heap(items_.begin(), items_.end(), std::greater<Item>());
  }
  Item pop() {
    std::pop_heap(items_.begin(), items_.end(), std::greater<Item>());
    const Item top = items_.back();
    items_.pop_back();
    return top;
  }

 private:
  std::vector<Item> items_;
};

/// One 64-bit hash key of a cell (ix, iy) of a sparse 2-D grid: ix in the high 32 bits, iy's
/// low 32 bits in the low ones. Shifted as unsigned, so negative cells are well defined.
inline std::int64_t pack_cell(std::int64_t ix, std::int64_t iy) {
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(ix) << 32) ^
                                   (static_cast<std::uint64_t>(iy) & 0xFFFFFFFFu));
}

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

/// `text` on one line: newlines (OpenCV's messages hold several) become "; ".
inline std::string one_line(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '\r') continue;
    if (c == '\n') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

/// Runs a parser of the file `path` at the library's boundary: std::invalid_argument passes
/// unchanged; any other exception (yaml-cpp, OpenCV, PCL, nlohmann_json, std::bad_alloc,
/// std::out_of_range, std::length_error) becomes std::invalid_argument naming `what` and `path`.
template <typename F>
auto guard_file(const char* what, const std::string& path, F&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw std::invalid_argument(std::string(what) + " '" + path +
                                "': the file asks for more memory than is available");
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string(what) + " '" + path + "': " + one_line(e.what()));
  }
}

}  // namespace agronav::detail
