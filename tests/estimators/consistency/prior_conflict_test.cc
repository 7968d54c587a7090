// The passport priors' test (dtg/estimators/consistency/prior_conflict.h) on four-azimuth
// sessions with the passport estimated: its joint statistic against the fall of chi2 when the
// priors are taken away (for a linear Gaussian problem the prior's innovation statistic is
// exactly chi2(with priors) - chi2(without), computed here by two independent fits), its false
// alarm rate on priors that describe the stand, and its refusal of a prior far tighter than the
// stand.
#include "dtg/estimators/consistency/prior_conflict.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/units.h"
#include "estimators/joint/joint_scenarios.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const Site kSite = MakeSite(55.75, 150.0);
constexpr double kSigma_mA = 2e-4;

MeasurementSet Session(const StandPassport& truth, uint64_t seed) {
  const auto plan = test::AzimuthPlan({0, 90, 180, 270});
  std::mt19937_64 rng(seed);
  MeasurementSet set = test::SyntheticMeasurements(
      plan, test::Table2Gyro(), test::RandomStartDrifts(plan, rng), truth, kSite);
  test::AddCurrentNoise(&set, kSigma_mA, rng);
  set.source = "four.csv";
  return set;
}

StandPassport Stand(double tilt_sigma_rad, uint64_t seed) {
  std::mt19937_64 rng(seed);
  return test::GaugedRandomPassport(test::AzimuthPlan({0, 90, 180, 270}), tilt_sigma_rad,
                                    200 * kArcsecToRad, rng);
}

CalibrationOptions Joint(bool accept = false) {
  CalibrationOptions o;
  o.method = Method::kJoint;
  o.joint.estimate_passport = true;
  o.gate.accept_prior_conflict = accept;
  return o;
}

TEST(PriorConflict, JointStatisticIsTheFallOfChi2WithoutThePriors) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const StandPassport truth = Stand(60 * kArcsecToRad, seed);
    const MeasurementSet set = Session(truth, 10 + seed);
    const StandPassport priors = test::TiltPriorPassport(truth, 40 * kArcsecToRad);
    const CalibrationResult with = Calibrate(set, priors, kSite, Joint(true));
    const CalibrationResult without = Calibrate(set, StandPassport{}, kSite, Joint());
    ASSERT_TRUE(with.prior_check.has_value());
    EXPECT_FALSE(without.prior_check.has_value());
    // The joint fits' own minima (Ceres' cost, priors included), not the analysis.
    const double fall = *JointCalibration(set, priors, kSite, Joint().joint).chi2 -
                        *JointCalibration(set, StandPassport{}, kSite, Joint().joint).chi2;
    EXPECT_NEAR(with.prior_check->chi2, fall, 0.05 * fall + 0.05) << seed;
    // 16 tilt priors less the tilts the data do not give, which the fit without priors holds
    // (its inner constraints after the mean gamma): those cannot be tested.
    const int held = static_cast<int>(without.details.inner_constraints.size()) - 1;
    EXPECT_EQ(with.prior_check->dof, 16 - held);
    // The gate then sees the rows alone: the fit without priors' chi2 and dof.
    EXPECT_NEAR(*with.chi2, *without.chi2, 0.05 * *without.chi2);
    EXPECT_EQ(with.dof, without.dof);
  }
}

// Priors that describe the stand (its tilts drawn with the prior's sigma): refused at about the
// alpha rate (1e-3: none of 40), p-values spread over (0, 1).
TEST(PriorConflict, PriorsThatFitPassAtTheAlphaRate) {
  int refused = 0, below_half = 0;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const StandPassport truth = Stand(60 * kArcsecToRad, 100 + seed);
    const CalibrationResult r =
        Calibrate(Session(truth, 200 + seed), test::TiltPriorPassport(truth, 60 * kArcsecToRad),
                  kSite, Joint(true));
    refused += r.prior_check->conflict;
    below_half += r.prior_check->p_value < 0.5;
  }
  EXPECT_LE(refused, 1);
  EXPECT_GT(below_half, 4);
  EXPECT_LT(below_half, 36);
}

// A 10-arcsec prior on a stand whose tilts are 300 arcsec: refused naming the angles and a prior
// that would fit (about the stand's 300); kept and flagged with accept_prior_conflict.
TEST(PriorConflict, APriorFarTighterThanTheStandIsRefused) {
  const StandPassport truth = Stand(300 * kArcsecToRad, 7);
  const MeasurementSet set = Session(truth, 8);
  const StandPassport priors = test::TiltPriorPassport(truth, 10 * kArcsecToRad);
  try {
    Calibrate(set, priors, kSite, Joint());
    FAIL() << "expected passport.prior-conflict";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "passport.prior-conflict");
    EXPECT_EQ(e.exit_code(), 3);
    const std::string m = e.what();
    EXPECT_NE(m.find("four.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("level_prior_arcsec about"), std::string::npos) << m;
    EXPECT_TRUE(m.find("alpha[") != std::string::npos || m.find("beta[") != std::string::npos) << m;
  }
  const CalibrationResult kept = Calibrate(set, priors, kSite, Joint(true));
  ASSERT_TRUE(kept.prior_check.has_value());
  EXPECT_TRUE(kept.prior_check->conflict);
  EXPECT_TRUE(kept.prior_check->accepted);
  ASSERT_TRUE(kept.prior_check->fitting_level_sigma_rad.has_value());
  EXPECT_GT(*kept.prior_check->fitting_level_sigma_rad, 150 * kArcsecToRad);
  EXPECT_LT(*kept.prior_check->fitting_level_sigma_rad, 600 * kArcsecToRad);
}

}  // namespace
}  // namespace dtg
