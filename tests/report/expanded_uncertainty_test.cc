// U = 2u with two significant digits, the value rounded to U's last digit (GUM 7.2.6). Every
// expected text is worked out by hand in the comment beside it.
#include "dtg/report/expanded_uncertainty.h"

#include <gtest/gtest.h>

namespace dtg::report {
namespace {

TEST(ExpandedUncertainty, TwoSignificantDigitsAndTheValueToTheSamePlace) {
  // 2 x 0.0123 = 0.0246 -> 0.025 (3 decimals); 74.93249 -> 74.932.
  RoundedResult r = RoundWithUncertainty(74.93249, 0.0123);
  EXPECT_EQ(*r.U_text, "0.025");
  EXPECT_EQ(r.value_text, "74.932");
  EXPECT_EQ(r.decimals, 3);
  EXPECT_DOUBLE_EQ(*r.U, 0.025);
  EXPECT_DOUBLE_EQ(r.value, 74.932);
  // 2 x 0.0031 = 0.0062 (4 decimals); -0.00049 -> -0.0005.
  r = RoundWithUncertainty(-0.00049, 0.0031);
  EXPECT_EQ(*r.U_text, "0.0062");
  EXPECT_EQ(r.value_text, "-0.0005");
}

TEST(ExpandedUncertainty, RoundingCarriesIntoTheNextDecade) {
  // 2 x 0.0499 = 0.0998 -> two digits 0.10 (not 0.099, not 0.1): 2 decimals; 1.23456 -> 1.23.
  const RoundedResult r = RoundWithUncertainty(1.23456, 0.0499);
  EXPECT_EQ(*r.U_text, "0.10");
  EXPECT_EQ(r.decimals, 2);
  EXPECT_EQ(r.value_text, "1.23");
}

TEST(ExpandedUncertainty, LargeUncertaintiesRoundTheValueToTensOrHundreds) {
  // 2 x 600 = 1200: last kept digit is the hundreds; 12345.6 -> 12300.
  const RoundedResult r = RoundWithUncertainty(12345.6, 600.0);
  EXPECT_EQ(*r.U_text, "1200");
  EXPECT_EQ(r.decimals, -2);
  EXPECT_EQ(r.value_text, "12300");
}

TEST(ExpandedUncertainty, TiesRoundAwayFromZeroAndNoNegativeZero) {
  // 2 x 0.005 = 0.010 (3 decimals); 2.0625 is exact in binary, a tie: away from zero, 2.063.
  RoundedResult r = RoundWithUncertainty(2.0625, 0.005);
  EXPECT_EQ(*r.U_text, "0.010");
  EXPECT_EQ(r.value_text, "2.063");
  r = RoundWithUncertainty(-2.0625, 0.005);
  EXPECT_EQ(r.value_text, "-2.063");
  // 2 x 0.01 = 0.020; -0.00001 -> 0.000, printed without a sign.
  r = RoundWithUncertainty(-0.00001, 0.01);
  EXPECT_EQ(*r.U_text, "0.020");
  EXPECT_EQ(r.value_text, "0.000");
}

TEST(ExpandedUncertainty, NoUncertaintyKeepsTheStoredValue) {
  const RoundedResult r = RoundWithUncertainty(74.932, std::nullopt);
  EXPECT_FALSE(r.U_text.has_value());
  EXPECT_FALSE(r.U.has_value());
  EXPECT_EQ(r.value_text, "74.932");
}

// u is printed to the decimal place of U and of the value, its trailing zeros kept (issue 26:
// "0.06" beside "0.12" read as if u had fewer digits than U).
TEST(ExpandedUncertainty, UToTheSamePlaceWithTrailingZeros) {
  // 2 x 0.0300 = 0.060 (3 decimals): u 0.030, value 74.93249 -> 74.932.
  RoundedResult r = RoundWithUncertainty(74.93249, 0.0300);
  EXPECT_EQ(*r.U_text, "0.060");
  EXPECT_EQ(*r.u_text, "0.030");
  EXPECT_EQ(r.value_text, "74.932");
  // 2 x 0.0612 = 0.1224 -> 0.12 (2 decimals): u 0.0612 -> 0.06.
  r = RoundWithUncertainty(1.5, 0.0612);
  EXPECT_EQ(*r.U_text, "0.12");
  EXPECT_EQ(*r.u_text, "0.06");
  EXPECT_EQ(r.value_text, "1.50");
  // A value that rounds to zero at that place has no sign: -0.0004 at 2 decimals is 0.00.
  r = RoundWithUncertainty(-0.0004, 0.0612);
  EXPECT_EQ(r.value_text, "0.00");
  EXPECT_FALSE(RoundWithUncertainty(1.0, std::nullopt).u_text.has_value());
}

TEST(ExpandedUncertainty, SignificantDigitsOfABudgetLine) {
  EXPECT_EQ(SignificantText(0.06), "0.060");       // trailing zero kept
  EXPECT_EQ(SignificantText(0.0123456), "0.012");  // 1.2e-2
  EXPECT_EQ(SignificantText(0.000996), "0.0010");  // 9.96e-4 carries to 1.0e-3
  EXPECT_EQ(SignificantText(0.00000844), "0.0000084");
  EXPECT_EQ(SignificantText(1234.0), "1200");  // two digits, to the hundreds
  EXPECT_EQ(SignificantText(0.0), "0");
  EXPECT_EQ(RoundedText(-0.0001, 2), "0.00");
  EXPECT_EQ(RoundedText(-0.006, 2), "-0.01");
}

}  // namespace
}  // namespace dtg::report
