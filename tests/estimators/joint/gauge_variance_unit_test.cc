// The held directions' variance (gauge_variance.h) against hand calculations: a common rotation
// of n positions about z with the lab's sigma S moves every gamma by the same c, so every pair of
// gammas has covariance S^2; from the scatter s, c is a mean of n independent draws (s^2 / n) or
// one shared source (s^2).
#include "dtg/estimators/joint/gauge_variance.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dtg {
namespace {

constexpr int kAlpha = 0, kGamma = 2;

struct Case {
  std::vector<std::string> labels{"1A", "1B", "1C", "1D"};
  std::vector<std::array<double, 3>> angles{
      {1e-4, 0, 2e-4}, {-2e-4, 0, -1e-4}, {3e-4, 0, 4e-4}, {0, 0, -5e-4}};
  // The mean-gamma constraint (weights 1/n, as the fit writes them: their scale must not matter)
  // and the tilt in alpha common to the first two positions (weights 1).
  std::vector<InnerConstraint> constraints{
      {{{"1A", {0, 0, 0.25}}, {"1B", {0, 0, 0.25}}, {"1C", {0, 0, 0.25}}, {"1D", {0, 0, 0.25}}},
       0.0},
      {{{"1A", {1, 0, 0}}, {"1B", {1, 0, 0}}}, 0.0}};
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(12, 12);
};

// The sample spread of one component over the four positions, by hand.
double Spread2(const Case& c, int k) {
  double mean = 0;
  for (const auto& a : c.angles) mean += a[k] / 4;
  double s2 = 0;
  for (const auto& a : c.angles) s2 += (a[k] - mean) * (a[k] - mean) / 3;
  return s2;
}

TEST(GaugeVariance, TheLabsSigmaIsTheCommonRotationsOwn) {
  Case c;
  const double s = 300.0 / 206264.806;
  const GaugeVariance g = AddGaugeVariance(c.constraints, c.labels, c.angles, s,
                                           HeldDirectionSize::kIndependent, &c.covariance);
  ASSERT_EQ(g.sigma_rad.size(), 2u);
  EXPECT_DOUBLE_EQ(g.sigma_rad[0], s);
  for (int p = 0; p < 4; ++p)
    for (int q = 0; q < 4; ++q)
      EXPECT_NEAR(c.covariance(3 * p + kGamma, 3 * q + kGamma), s * s, 1e-20) << p << q;
  // The tilt: the first two alphas move together by S, the others not at all.
  EXPECT_NEAR(c.covariance(kAlpha, 3 + kAlpha), s * s, 1e-20);
  EXPECT_EQ(c.covariance(6 + kAlpha, 6 + kAlpha), 0.0);
  EXPECT_EQ(c.covariance(kAlpha, kGamma), 0.0);
}

TEST(GaugeVariance, TheScatterGivesAMeanOfIndependentDrawsOrOneSharedSource) {
  for (const HeldDirectionSize size :
       {HeldDirectionSize::kIndependent, HeldDirectionSize::kCommon}) {
    Case c;
    const GaugeVariance g =
        AddGaugeVariance(c.constraints, c.labels, c.angles, std::nullopt, size, &c.covariance);
    const double sg2 = Spread2(c, kGamma), sa2 = Spread2(c, kAlpha);
    EXPECT_NEAR(g.scatter_rad[kGamma], std::sqrt(sg2), 1e-15);
    const bool common = size == HeldDirectionSize::kCommon;
    // Common rotation: mean of 4 draws (s^2/4) or one source (s^2); the two-position tilt:
    // mean of 2 draws (s^2/2) or one source.
    const double var_rotation = common ? sg2 : sg2 / 4, var_tilt = common ? sa2 : sa2 / 2;
    EXPECT_NEAR(g.sigma_rad[0], std::sqrt(var_rotation), 1e-15);
    EXPECT_NEAR(g.sigma_rad[1], std::sqrt(var_tilt), 1e-15);
    EXPECT_NEAR(c.covariance(kGamma, 9 + kGamma), var_rotation, 1e-20);
    EXPECT_NEAR(c.covariance(kAlpha, 3 + kAlpha), var_tilt, 1e-20);
  }
}

TEST(GaugeVariance, AConstraintOnLabelsElsewhereAddsNothing) {
  Case c;
  c.constraints = {{{{"2A", {0, 0, 1}}}, 0.0}};
  const GaugeVariance g = AddGaugeVariance(c.constraints, c.labels, c.angles, std::nullopt,
                                           HeldDirectionSize::kCommon, &c.covariance);
  ASSERT_EQ(g.sigma_rad.size(), 1u);
  EXPECT_EQ(g.sigma_rad[0], 0.0);
  EXPECT_EQ(c.covariance.norm(), 0.0);
}

}  // namespace
}  // namespace dtg
