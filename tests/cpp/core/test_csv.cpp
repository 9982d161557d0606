// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "agronav/core/csv.hpp"
#include "test_support.hpp"

namespace agronav {
namespace {

TEST(Csv, HeaderRowsAndLineNumbersSkippingCommentsAndBlankLines) {
  const csv::Table t =
      csv::parse("# trees\n\nX_m, \"y\" ,radius\r\n1,2,0.1\n# gap\n3,4,\n", "t.csv");
  EXPECT_EQ(t.header_line, 3);
  EXPECT_EQ(t.header, (std::vector<std::string>{"X_m", "y", "radius"}));
  EXPECT_EQ(t.column({"x", "x_m"}), 0);
  EXPECT_EQ(t.column({"points"}), -1);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 4);
  EXPECT_EQ(t.rows[1].line, 6);
  EXPECT_EQ(t.rows[1].fields.back(), "");  // a trailing comma is an empty field
  EXPECT_DOUBLE_EQ(csv::number(t.rows[1], 1, "y", "t.csv"), 4.0);
}

TEST(Csv, ErrorsNameTheSourceTheLineAndTheField) {
  const std::string wrong_count =
      test::invalid_argument_message([] { csv::parse("x,y\n1,2\n1,2,3\n", "t.csv"); });
  EXPECT_NE(wrong_count.find("t.csv:3: expected 2 fields, found 3"), std::string::npos)
      << wrong_count;
  const csv::Table t = csv::parse("x,y\n1,nan\n2,1e400\n3,4m\n", "");
  for (const auto& row : t.rows) {
    const std::string msg = test::invalid_argument_message([&] { csv::number(row, 1, "y", ""); });
    EXPECT_NE(msg.find("line " + std::to_string(row.line) + ": column 'y'"), std::string::npos)
        << msg;
  }
  const csv::Table counts = csv::parse("n\n7\n-1\n2.5\n3e9\n", "c.csv");
  EXPECT_EQ(csv::count(counts.rows[0], 0, "n", "c.csv"), 7);
  for (std::size_t k = 1; k < counts.rows.size(); ++k) {
    const std::string msg =
        test::invalid_argument_message([&] { csv::count(counts.rows[k], 0, "n", "c.csv"); });
    EXPECT_NE(msg.find("c.csv:" + std::to_string(counts.rows[k].line) +
                       ": column 'n' must be a whole number"),
              std::string::npos)
        << msg;
  }
  EXPECT_EQ(csv::parse("# only a comment\n", "t.csv").header_line, 0);
}

TEST(Csv, LinesWrittenReadBack) {
  const std::string text = csv::line({"x", "y"}) + csv::line({"1.5", "-2"});
  EXPECT_EQ(text, "x,y\n1.5,-2\n");
  const csv::Table t = csv::parse(text, "");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(csv::number(t.rows[0], 0, "x", ""), 1.5);
}

}  // namespace
}  // namespace agronav
