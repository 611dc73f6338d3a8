#include "hs/common/error.hpp"
#include "hs/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hs {
namespace {

std::string error_of(std::string_view text, const std::vector<std::string>& required,
                     const std::vector<std::string>& optional = {}) {
  try {
    parse_csv(text, "hands.csv", required, optional);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, ReadsNumbersWithTheirLines) {
  const CsvTable t = parse_csv("t,x\n# a comment\n0.0,1.5\n\n0.1, -2e-3\n", "a.csv", {"t", "x"});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.column("x"), 1);
  EXPECT_EQ(t.column("y"), -1);
  EXPECT_DOUBLE_EQ(t.rows[1][1], -2e-3);
  EXPECT_EQ(t.lines[0], 3);
  EXPECT_EQ(t.lines[1], 5);
}

TEST(Csv, EmptyFieldsOnlyWhereAllowed) {
  const CsvTable t = parse_csv("t,wrist_x\n0,\n", "a.csv", {"t"}, {"wrist_x"});
  EXPECT_TRUE(std::isnan(t.rows[0][1]));
  const std::string e = error_of("t,x\n0,\n", {"t", "x"});
  EXPECT_NE(e.find("hands.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'x' is empty"), std::string::npos) << e;
}

TEST(Csv, MalformedInputNamesFileLineAndProblem) {
  std::string e = error_of("t,hand_x,hand_y\n0,1,2\n", {"t", "hand_x", "hand_y", "hand_z"});
  EXPECT_NE(e.find("hands.csv:1"), std::string::npos) << e;
  EXPECT_NE(e.find("missing column 'hand_z'"), std::string::npos) << e;
  e = error_of("t,x\n0,1\n0.1,abc\n", {"t", "x"});
  EXPECT_NE(e.find("hands.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'abc' is not a number"), std::string::npos) << e;
  e = error_of("t,x\n0,1,2\n", {"t", "x"});
  EXPECT_NE(e.find("hands.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 2 fields, got 3"), std::string::npos) << e;
  e = error_of("", {"t"});
  EXPECT_NE(e.find("empty file"), std::string::npos) << e;
}

TEST(Csv, NumbersRoundTrip) {
  for (double x : {0.0, 1.0 / 3.0, -1234.5678e-9, 1e300}) EXPECT_EQ(std::stod(csv_number(x)), x);
  EXPECT_EQ(csv_number(std::nan("")), "");
}

}  // namespace
}  // namespace hs
