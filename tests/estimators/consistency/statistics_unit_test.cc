// The distributions of the consistency gate and the coverage factors (statistics.h) from 1 to 1e9
// degrees of freedom (issue 29: a chi2 p-value at 3,600 dof overflowed Boost's tgamma and ended
// a 2,400-row solve in cli.unexpected). References, none from Boost:
//  - closed forms: chi2(1) tail erfc(sqrt(x/2)), t(1) tail 1 - 2 atan(t) / pi, t(2) quantile;
//  - limits for huge dof: chi2(k) at x = k tends to 1/2 - 1/(3 sqrt(pi k)) (Edgeworth, the
//    skewness sqrt(8/k)), Wilson-Hilferty, F(d1, inf) = chi2(d1) / d1, t(inf) = the normal;
//  - mpmath 1.2 at 30 digits (gammainc(k/2, x/2, inf, regularized=True) for chi2, betainc for F
//    and t, a bisection of betainc for the t quantile), values pasted below.
// Plus a sweep: every function finite, in [0, 1] and monotone over 1e-320 .. 1e308 and 1e-2 ..
// 1e9 dof, without throwing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dtg/estimators/consistency/noise_pooling.h"
#include "dtg/estimators/consistency/statistics.h"

namespace dtg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const std::vector<double> kDofs = {1, 10, 1e3, 1e6, 1e9};

// Beyond 1e7 dof t is taken as the normal, whose distance from t is about (z^3 + z) / (4 dof).
double LimitTolerance(double dof) { return dof < 1e7 ? 1e-12 : 1e-8; }

double NormalTwoSided(double z) { return std::erfc(z / std::sqrt(2.0)); }

TEST(StatisticsAnyDof, ChiSquaredAtItsMeanAgainstMpmath) {
  const std::vector<double> mpmath = {0.3173105078629141, 0.44049328506521241, 0.49405285382923964,
                                      0.4998119368033945, 0.49999405291961276};
  for (size_t i = 0; i < kDofs.size(); ++i)
    EXPECT_NEAR(ChiSquaredUpperTail(kDofs[i], kDofs[i]), mpmath[i], 1e-13) << kDofs[i];
  EXPECT_NEAR(ChiSquaredUpperTail(1.0, 1.0), std::erfc(std::sqrt(0.5)), 1e-15);
  // The Edgeworth limit, its error O(1/k).
  for (double k : {1e6, 1e9})
    EXPECT_NEAR(ChiSquaredUpperTail(k, k), 0.5 - 1.0 / (3.0 * std::sqrt(M_PI * k)), 1.0 / k) << k;
}

TEST(StatisticsAnyDof, ChiSquaredTwoSigmaAboveAgainstMpmathAndWilsonHilferty) {
  const std::vector<double> mpmath = {0.05039019849432359, 0.040976249654147651,
                                      0.025109071861304023, 0.022826432656557254,
                                      0.022752546443612296};
  for (size_t i = 0; i < kDofs.size(); ++i) {
    const double k = kDofs[i], x = k + 2.0 * std::sqrt(2.0 * k);
    EXPECT_NEAR(ChiSquaredUpperTail(x, k), mpmath[i], 1e-13) << k;
    if (k < 1e3) continue;
    // (x / k)^(1/3) is normal with mean 1 - 2 / (9k) and variance 2 / (9k), to O(1/k).
    const double z = (std::cbrt(x / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
    EXPECT_NEAR(ChiSquaredUpperTail(x, k), 0.5 * NormalTwoSided(z), 10.0 / k) << k;
  }
  // The normal limit itself at 1e9: the tail at two standard deviations, to O(1/sqrt(k)).
  EXPECT_NEAR(ChiSquaredUpperTail(1e9 + 2.0 * std::sqrt(2e9), 1e9), 0.5 * NormalTwoSided(2.0),
              1e-4);
}

// The case of the issue: an exact fit (chi2 ~ 1e-24) with thousands of degrees of freedom.
TEST(StatisticsAnyDof, ChiSquaredFarBelowTheMeanIsOneAtAnyDof) {
  for (double k : {3.6e3, 3.6e3 + 1, 1e4, 1e6, 1e9})
    for (double x : {4.9e-324, 1e-310, 1e-24, 1e-3, 1.0, 0.5 * k}) {
      EXPECT_NO_THROW(ChiSquaredUpperTail(x, k)) << k << " " << x;
      EXPECT_EQ(ChiSquaredUpperTail(x, k), 1.0) << k << " " << x;
    }
  // Near the guard's edge: 0.9 k at k = 3600 is 4.2 sigma below the mean (mpmath).
  EXPECT_NEAR(ChiSquaredUpperTail(3240.0, 3600.0), 0.99999420092680822, 1e-13);
  // And far above: the tail underflows to 0, not to an error.
  for (double k : {1e4, 1e6, 1e9}) EXPECT_EQ(ChiSquaredUpperTail(3.0 * k, k), 0.0) << k;
}

TEST(StatisticsAnyDof, FisherAgainstMpmathAndItsChiSquaredLimit) {
  EXPECT_NEAR(FisherUpperTail(1.2, 10, 10), 0.38936269812272101, 1e-13);
  EXPECT_NEAR(FisherUpperTail(1.5, 10, 1e6), 0.13206377033516374, 1e-13);
  EXPECT_NEAR(FisherUpperTail(1.05, 1e3, 1e6), 0.13260064495521966, 1e-11);
  EXPECT_NEAR(FisherUpperTail(2.6, 3, 1e9), 0.050331098457965196, 1e-8);
  for (double d1 : kDofs) {
    // F(d1, inf) = chi2(d1) / d1.
    EXPECT_EQ(FisherUpperTail(1.01, d1, kInf), ChiSquaredUpperTail(1.01 * d1, d1)) << d1;
    // An exact fit against estimated noise: no overflow on either branch.
    for (double d2 : {10.0, 1e5, 1e8, 1e9}) {
      EXPECT_NO_THROW(FisherUpperTail(1e-30, d1, d2));
      // P(F <= f) ~ f^(d1 / 2): 1e-15 for d1 = 1.
      EXPECT_NEAR(FisherUpperTail(1e-30, d1, d2), 1.0, d1 == 1 ? 1e-14 : 0.0) << d1 << " " << d2;
    }
  }
}

TEST(StatisticsAnyDof, StudentAgainstClosedFormsMpmathAndTheNormal) {
  const std::vector<double> mpmath = {0.30034289177603315, 0.078436240247699713,
                                      0.050273184955748718, 0.049996067585269791,
                                      0.049995790573729595};
  for (size_t i = 0; i < kDofs.size(); ++i)
    EXPECT_NEAR(StudentTwoSidedP(1.96, kDofs[i]), mpmath[i], LimitTolerance(kDofs[i])) << kDofs[i];
  EXPECT_NEAR(StudentTwoSidedP(3.0, 1), 1.0 - 2.0 * std::atan(3.0) / M_PI, 1e-15);
  EXPECT_NEAR(StudentTwoSidedP(1.96, kInf), NormalTwoSided(1.96), 1e-15);
}

TEST(StatisticsAnyDof, CoverageFactorsAgainstClosedFormsMpmathAndTheNormal) {
  const std::vector<double> mpmath = {12.706204736174693, 2.2281388519862742, 1.9623390808264081,
                                      1.9599663568141067, 1.9599639869123251};
  for (size_t i = 0; i < kDofs.size(); ++i)
    EXPECT_NEAR(CoverageFactor(0.95, kDofs[i]), mpmath[i], LimitTolerance(kDofs[i])) << kDofs[i];
  EXPECT_NEAR(CoverageFactor(0.95, 1), std::tan(0.475 * M_PI), 1e-10);
  // t(2): P(|T| <= k) = k / sqrt(2 + k^2).
  EXPECT_NEAR(CoverageFactor(0.95, 2), 0.95 * std::sqrt(2.0 / (1.0 - 0.95 * 0.95)), 1e-10);
  EXPECT_NEAR(CoverageFactor(0.95, kInf), 1.959963984540054, 1e-12);
}

// No input reaches an exception: every value finite, in [0, 1], and monotone in x.
TEST(StatisticsAnyDof, SweepNeverThrowsAndStaysAProbability) {
  std::vector<double> dofs, xs;
  for (double e = -2; e <= 9.01; e += 0.5) dofs.push_back(std::pow(10.0, e));
  for (double e = -320; e <= 308; e += 8) xs.push_back(std::pow(10.0, e));
  for (double k : dofs) {
    double last_chi2 = 1.0, last_t = 1.0;
    for (double x : xs) {
      double chi2 = 0, t = 0;
      ASSERT_NO_THROW(chi2 = ChiSquaredUpperTail(x, k)) << k << " " << x;
      ASSERT_NO_THROW(t = StudentTwoSidedP(x, k)) << k << " " << x;
      EXPECT_TRUE(chi2 >= 0 && chi2 <= last_chi2) << k << " " << x << " " << chi2;
      EXPECT_TRUE(t >= 0 && t <= last_t * (1 + 1e-12)) << k << " " << x << " " << t;
      last_chi2 = chi2;
      last_t = t;
      for (double k2 : {1.0, 1e3, 1e6, 1e9, kInf}) {
        double f = 0;
        ASSERT_NO_THROW(f = FisherUpperTail(x, k, k2)) << k << " " << k2 << " " << x;
        EXPECT_TRUE(f >= 0 && f <= 1) << k << " " << k2 << " " << x << " " << f;
      }
    }
    double c = 0;
    ASSERT_NO_THROW(c = CoverageFactor(0.95, k)) << k;
    EXPECT_TRUE(std::isfinite(c) && c >= 1.959963984540054 - 1e-12) << k;
  }
}

// Bartlett's test with thousands of rows of one level: T is then rounding noise, a few 1e-12
// for 4,000 rows whose levels differ in the 30th bit, with 3,999 degrees of freedom (the case
// that overflowed); the rows pool.
TEST(StatisticsAnyDof, BartlettOverThousandsOfEqualRowsPools) {
  MeasurementSet set;
  for (int i = 0; i < 4000; ++i) {
    MeasurementRow r;
    r.start = "s" + std::to_string(i / 8);
    r.position = std::to_string(i % 8);
    r.sigma_J_mA = Eigen::Vector2d(1.0 + 0x1p-30 * (i % 3), 1.0);
    r.sigma_dof = 15;
    set.rows.push_back(r);
  }
  NoisePooling p;
  ASSERT_NO_THROW(p = PoolEstimatedNoise(&set, 1e-3));
  ASSERT_EQ(p.groups.size(), 2u);
  for (const PooledNoise& g : p.groups) {
    EXPECT_EQ(g.bartlett_p, 1.0);
    EXPECT_TRUE(g.pooled);
    EXPECT_EQ(g.dof, 4000 * 15.0);
  }
}

}  // namespace
}  // namespace dtg
