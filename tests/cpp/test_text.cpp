// Unit tests of the event files' text rows (src/USER-BEDLOAD/bedload_text.h): the same
// characters as printf's %.{p}g and %lld, which the event files were written with.
#include "bedload_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace {
std::string printf_general(double value, int precision)
{
  char text[64];
  std::snprintf(text, sizeof(text), "%.*g", precision, value);
  return text;
}
}    // namespace

TEST(TextRows, NumbersMatchPrintfGeneral)
{
  std::mt19937_64 random(12345);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-320, 300);
  for (int n = 0; n < 20000; n++) {
    const double value = mantissa(random) * std::pow(10.0, exponent(random));
    for (int precision : {6, 10, 15, 17}) {
      BEDLOAD::TextRows rows;
      rows.field(value, precision);
      ASSERT_EQ(rows.str(), printf_general(value, precision)) << value;
    }
  }
  for (double value : {0.0, -0.0, 1.0, -1.0, 0.1, 1e15, 1e16, 123456789012345678.0, 5e-324,
                       std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()}) {
    BEDLOAD::TextRows rows;
    rows.field(value, 15);
    EXPECT_EQ(rows.str(), printf_general(value, 15)) << value;
  }
}

TEST(TextRows, RowsAreSpaceSeparatedLines)
{
  BEDLOAD::TextRows rows;
  rows.field("c").field(42LL).field(0.125, 15).field(-7LL);
  rows.end_row();
  rows.field(1LL).field(2.5, 10);
  rows.end_row();
  EXPECT_EQ(rows.str(), "c 42 0.125 -7\n1 2.5\n");
}
