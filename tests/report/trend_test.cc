// The history's trend test: |x2 - x1| > 2 sqrt(u1^2 + u2^2) between consecutive results.
#include <gtest/gtest.h>

#include "dtg/report/gyro_history.h"

namespace dtg::report {
namespace {

HistoryEntry Entry(int id, double kx, double u) {
  HistoryEntry e;
  e.result_id = id;
  e.parameters["Kx"].value = kx;
  e.parameters["Kx"].sigma = u;
  e.parameters["wh"].value = 0.0;  // no sigma
  return e;
}

TEST(TrendTest, FlagsAChangeBeyondTwiceTheCombinedUncertainty) {
  // u = 0.03 and 0.04: combined 0.05, limit 0.1. 75.00 -> 75.11 (0.11) is flagged; 75.11 ->
  // 75.20 (0.09) is not; wh has no sigma and is never tested.
  const std::vector<TrendFlag> flags =
      TrendTest({Entry(1, 75.00, 0.03), Entry(2, 75.11, 0.04), Entry(3, 75.20, 0.03)});
  ASSERT_EQ(flags.size(), 1u);
  EXPECT_EQ(flags[0].parameter, "Kx");
  EXPECT_EQ(flags[0].from_result, 1);
  EXPECT_EQ(flags[0].to_result, 2);
  EXPECT_NEAR(flags[0].change, 0.11, 1e-12);
  EXPECT_NEAR(flags[0].limit, 0.1, 1e-12);
}

}  // namespace
}  // namespace dtg::report
