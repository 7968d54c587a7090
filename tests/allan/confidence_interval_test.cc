// The deviation's chi-square interval (confidence_interval.h) from 1 to 1e9 equivalent degrees
// of freedom (issue 29): the chi2 quantiles against mpmath 1.2 at 30 digits (a bisection of
// gammainc(edf / 2, x / 2, inf, regularized=True), values pasted below) and, at 1e9, against
// Wilson-Hilferty, whose relative error is O(1 / edf).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dtg/allan/confidence_interval.h"

namespace dtg::allan {
namespace {

TEST(DeviationIntervalAnyDof, QuantilesAgainstMpmath) {
  struct Row {
    double edf, q025, q975;
  };
  for (const Row& r : std::vector<Row>{{1, 0.00098206911717525602, 5.0238861873148874},
                                       {10, 3.2469727802368411, 20.483177350807394},
                                       {1e3, 914.25715379925894, 1089.5309127749135},
                                       {1e6, 997230.0871432901, 1002773.701467926}}) {
    const auto ci = DeviationInterval(2.0, r.edf, k95Level);
    EXPECT_NEAR(ci[0], 2.0 * std::sqrt(r.edf / r.q975), 1e-12 * ci[0]) << r.edf;
    EXPECT_NEAR(ci[1], 2.0 * std::sqrt(r.edf / r.q025), 1e-12 * ci[1]) << r.edf;
  }
}

TEST(DeviationIntervalAnyDof, WilsonHilfertyAtABillion) {
  const double edf = 1e9, z = 1.959963984540054;  // the normal's 97.5 % point
  auto wh = [&](double zp) {
    return edf * std::pow(1.0 - 2.0 / (9.0 * edf) + zp * std::sqrt(2.0 / (9.0 * edf)), 3);
  };
  const auto ci = DeviationInterval(1.0, edf, k95Level);
  EXPECT_NEAR(ci[0], std::sqrt(edf / wh(z)), 1e-9);
  EXPECT_NEAR(ci[1], std::sqrt(edf / wh(-z)), 1e-9);
  // Half-width ~ z / sqrt(2 edf): 4.4e-5.
  EXPECT_NEAR(ci[1] - ci[0], 2.0 * z / std::sqrt(2.0 * edf), 1e-9);
}

TEST(DeviationIntervalAnyDof, EveryEdfGivesAnOrderedInterval) {
  for (double e = -3; e <= 9.01; e += 0.25) {
    const double edf = std::pow(10.0, e);
    for (double level : {kOneSigmaLevel, k95Level}) {
      std::array<double, 2> ci{};
      ASSERT_NO_THROW(ci = DeviationInterval(1.0, edf, level)) << edf;
      EXPECT_TRUE(ci[0] > 0 && ci[1] > ci[0]) << edf << " " << ci[0] << " " << ci[1];
      // Below ~0.2 edf the chi2's 97.5 % point is itself below edf: the whole interval lies
      // above s (and its top may be infinite). From 1 edf on, s is inside.
      if (edf >= 1) EXPECT_TRUE(ci[0] < 1.0 && ci[1] > 1.0 && std::isfinite(ci[1])) << edf;
    }
  }
}

}  // namespace
}  // namespace dtg::allan
