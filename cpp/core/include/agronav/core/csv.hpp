// SPDX-License-Identifier: Apache-2.0
// CSV as agronav reads and writes it: tree positions, trunks.csv in a map directory, and paths.
// Comma-separated fields with a header line; fields are trimmed of blanks and quotes, blank lines
// and lines starting with '#' are skipped. No quoted commas: none of these files holds text.
#pragma once

#include <string>
#include <vector>

namespace agronav::csv {

/// One data line of a table: its 1-based line number in the text and its fields.
struct Row {
  int line = 0;
  std::vector<std::string> fields;
};

/// A CSV table: the header line (its number, its text and its column names) and the data rows.
struct Table {
  int header_line = 0;
  std::string header_text;
  std::vector<std::string> header;
  std::vector<Row> rows;

  /// Index of the first column whose lower-cased name is one of `names`, or -1.
  int column(const std::vector<std::string>& names) const;
};

/// The fields of one line, split at commas and trimmed (a trailing comma gives an empty field).
std::vector<std::string> split_line(const std::string& line);

/// Reads CSV text. Every row must have as many fields as the header, else std::invalid_argument
/// "SOURCE:LINE: expected N fields, found M" ("line LINE: ..." when source is empty). A text without a header line gives an empty table
/// (header_line 0).
Table parse(const std::string& text, const std::string& source);

/// The whole field as a finite number, or false (nothing after the number, no inf or nan).
bool parse_double(const std::string& field, double* value);

/// A finite number from row field `column`, or std::invalid_argument
/// "SOURCE:LINE: column 'NAME' is not a finite number ('FIELD')".
double number(const Row& row, int column, const char* name, const std::string& source);

/// A whole number in [0, INT_MAX] from row field `column` (a count), or std::invalid_argument
/// "SOURCE:LINE: column 'NAME' must be a whole number in [0, 2147483647], got 'FIELD'".
int count(const Row& row, int column, const char* name, const std::string& source);

/// One line of CSV text: the fields joined by commas, ending in a newline.
std::string line(const std::vector<std::string>& fields);

}  // namespace agronav::csv
