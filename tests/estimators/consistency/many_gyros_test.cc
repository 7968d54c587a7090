// The residual analysis over several gyros sharing an estimated stand passport (the arrow
// elimination of residual_analysis.cc: w0 per start, then each gyro, then the shared angles),
// checked against numbers it does not compute: the joint fit's own chi2 and dof (Ceres at its
// optimum, rank from the fit's observability analysis), and each row's outlier-shift statistic
// against the fall of the joint fit's chi2 when that row is deleted (for a linear model the two
// are the same number; here the model is linear to the noise's order).
#include <gtest/gtest.h>

#include <random>

#include "dtg/estimators/calibrate.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

constexpr double kSigma_mA = 3e-4;

MeasurementSet ManyGyros(const std::vector<test::SyntheticPosition>& plan, int gyros,
                         const StandPassport& truth, const Site& site, uint64_t seed) {
  std::mt19937_64 rng(seed);
  MeasurementSet set;
  set.source = "synthetic";
  for (int g = 0; g < gyros; ++g) {
    MeasurementSet one =
        test::SyntheticMeasurements(plan, test::RandomGyro(rng), test::RandomStartDrifts(plan, rng),
                                    truth, site, "g" + std::to_string(g));
    test::AddCurrentNoise(&one, kSigma_mA, rng);
    test::Append(&set, one);
  }
  return set;
}

CalibrationOptions JointPassport(bool analyse) {
  CalibrationOptions o;
  o.method = Method::kJoint;
  o.joint.estimate_passport = true;
  o.analyse_residuals = analyse;
  o.gate.accept_inconsistent = true;
  return o;
}

void CheckAgainstTheFit(const std::vector<test::SyntheticPosition>& plan, int gyros,
                        double prior_arcsec, bool gamma_prior, uint64_t seed) {
  const Site site = MakeSite(55.75, 150.0);
  std::mt19937_64 rng(seed);
  const StandPassport truth =
      test::GaugedRandomPassport(plan, 60.0 * kArcsecToRad, 0.05 * kDegToRad, rng);
  StandPassport priors = test::TiltPriorPassport(truth, prior_arcsec * kArcsecToRad);
  if (gamma_prior)  // no gauge then: the priors fix every angle
    for (auto& [label, e] : priors.positions) e.sigma_rad[2] = prior_arcsec * kArcsecToRad;
  const MeasurementSet set = ManyGyros(plan, gyros, truth, site, seed + 1);
  const CalibrationResult fit = Calibrate(set, priors, site, JointPassport(false));
  const CalibrationResult gate = Calibrate(set, priors, site, JointPassport(true));
  ASSERT_TRUE(fit.chi2 && gate.chi2);
  // The gate tests the rows alone: with the priors' own test (prior_conflict.h) they make up the
  // fit's chi2 and dof (to first order: the priors' statistic is linearised).
  const double priors_chi2 = gate.prior_check ? gate.prior_check->chi2 : 0.0;
  const int priors_dof = gate.prior_check ? gate.prior_check->dof : 0;
  EXPECT_NEAR(*gate.chi2 + priors_chi2, *fit.chi2, 1e-3 * *fit.chi2);
  EXPECT_EQ(gate.dof + priors_dof, fit.dof);
  ASSERT_EQ(gate.rows.size(), set.rows.size());
  // Rows of the first, a middle and the last gyro.
  for (size_t i : {size_t{3}, set.rows.size() / 2 + 1, set.rows.size() - 2}) {
    MeasurementSet without = set;
    without.rows.erase(without.rows.begin() + static_cast<long>(i));
    const CalibrationResult less = Calibrate(without, priors, site, JointPassport(false));
    const double drop = *fit.chi2 - *less.chi2;
    ASSERT_TRUE(gate.rows[i].chi2_drop);
    EXPECT_NEAR(*gate.rows[i].chi2_drop, drop, 1e-3 * std::max(drop, 1.0)) << "row " << i;
    EXPECT_EQ(less.dof, fit.dof - 2) << "row " << i;
  }
}

// Four azimuths: the stand is determined up to the mean-gamma gauge; tilt priors.
TEST(ResidualAnalysisManyGyros, FourAzimuthsMatchTheFit) {
  CheckAgainstTheFit(test::AzimuthPlan({0, 90, 180, 270}), 6, 60.0, false, 11);
}

// One azimuth: the angles mix with each gyro's K and Wn, so each gyro's own system is full rank
// while the shared part is carried by the priors (on all three angles, so no gauge); the
// elimination must still give the fit's chi2 and dof.
TEST(ResidualAnalysisManyGyros, OneAzimuthWithPriorsMatchesTheFit) {
  CheckAgainstTheFit(test::AzimuthPlan({0}, 2), 5, 900.0, true, 12);
}

}  // namespace
}  // namespace dtg
