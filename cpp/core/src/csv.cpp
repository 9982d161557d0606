// SPDX-License-Identifier: Apache-2.0
#include "agronav/core/csv.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace agronav::csv {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\"");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n\"");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// "SOURCE:LINE: ", or "line LINE: " for text without a name.
std::string where(const std::string& source, int line) {
  return source.empty() ? "line " + std::to_string(line) + ": "
                        : source + ":" + std::to_string(line) + ": ";
}

bool skipped(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#';
}

}  // namespace

int Table::column(const std::vector<std::string>& names) const {
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::string h = lower(header[k]);
    if (std::find(names.begin(), names.end(), h) != names.end()) return static_cast<int>(k);
  }
  return -1;
}

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

Table parse(const std::string& text, const std::string& source) {
  Table t;
  std::istringstream in(text);
  std::string text_line;
  int n = 0;
  while (std::getline(in, text_line)) {
    ++n;
    if (skipped(text_line)) continue;
    auto fields = split_line(text_line);
    if (t.header_line == 0) {
      t.header_line = n;
      if (!text_line.empty() && text_line.back() == '\r') text_line.pop_back();
      t.header_text = text_line;
      t.header = std::move(fields);
      continue;
    }
    if (fields.size() != t.header.size()) {
      throw std::invalid_argument(where(source, n) + "expected " +
                                  std::to_string(t.header.size()) + " fields, found " +
                                  std::to_string(fields.size()));
    }
    t.rows.push_back({n, std::move(fields)});
  }
  return t;
}

bool parse_double(const std::string& field, double* value) {
  if (field.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && std::isfinite(*value);
}

double number(const Row& row, int column, const char* name, const std::string& source) {
  double v = 0.0;
  const std::string& field = row.fields.at(static_cast<std::size_t>(column));
  if (!parse_double(field, &v)) {
    throw std::invalid_argument(where(source, row.line) + "column '" + name +
                                "' is not a finite number ('" + field + "')");
  }
  return v;
}

int count(const Row& row, int column, const char* name, const std::string& source) {
  const double v = number(row, column, name, source);
  if (!(v >= 0.0 && v <= std::numeric_limits<int>::max() && v == std::floor(v))) {
    throw std::invalid_argument(where(source, row.line) + "column '" + name +
                                "' must be a whole number in [0, " +
                                std::to_string(std::numeric_limits<int>::max()) + "], got '" +
                                row.fields.at(static_cast<std::size_t>(column)) + "'");
  }
  return static_cast<int>(v);
}

std::string line(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k) s += ',';
    s += fields[k];
  }
  return s + '\n';
}

}  // namespace agronav::csv
