// Consistency of the joint fit's sigmas (a NEES test, docs/developing.md rule 6): over 1000
// simulated noisy data sets with fixed seeds, for every gyro parameter, mean(((estimate -
// truth)/sigma)^2) must lie in [0.85, 1.18]. For a correct sigma z^2 is chi2(1): mean 1, standard
// deviation sqrt(2); the mean of 1000 has a standard error of 0.045, so the band is about +-4
// standard errors (it is asymmetric because chi2 is skewed). The sigma columns are given (known
// noise), as they are in the files that certify a gyro.
#include <gtest/gtest.h>

#include "dtg/estimators/joint/joint_estimator.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

constexpr int kSets = 1000;

void CheckConsistency(const std::vector<test::SyntheticPosition>& plan, const JointOptions& o,
                      bool tilt_priors, uint64_t seed) {
  const Site site = MakeSite(55.75, 150.0);
  std::mt19937_64 truth_rng(seed);
  const GyroParameters gyro = test::RandomGyro(truth_rng);
  const StandPassport truth =
      test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.05 * kDegToRad, truth_rng);
  const auto w0 = test::RandomStartDrifts(plan, truth_rng);
  const MeasurementSet exact = test::SyntheticMeasurements(plan, gyro, w0, truth, site);
  const StandPassport given =
      tilt_priors ? test::TiltPriorPassport(truth, 10.0 * kArcsecToRad) : truth;
  const double true_values[8] = {gyro.scale_deg_h_mA[kKx],   gyro.scale_deg_h_mA[kKy],
                                 gyro.scale_deg_h_mA[kKxy],  gyro.scale_deg_h_mA[kKyx],
                                 gyro.gdrift_deg_h_g[kWgx],  gyro.gdrift_deg_h_g[kWgy],
                                 gyro.gdrift_deg_h_g[kWkvx], gyro.gdrift_deg_h_g[kWkvy]};
  std::array<double, 8> mean_z2{};
  std::mt19937_64 noise_rng(seed + 1);
  for (int set_index = 0; set_index < kSets; ++set_index) {
    MeasurementSet noisy = exact;
    // With tilt priors the truth's tilts are a draw from the prior; redraw them per set too, so
    // that the prior is honest for the ensemble (else every set shares one prior error).
    if (tilt_priors) {
      std::mt19937_64 stand_rng(seed + 1000 + set_index);
      const StandPassport stand =
          test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.05 * kDegToRad, stand_rng);
      noisy = test::SyntheticMeasurements(plan, gyro, w0, stand, site);
    }
    test::AddCurrentNoise(&noisy, 3e-4, noise_rng);
    const CalibrationResult r = JointCalibration(noisy, given, site, o);
    for (int i = 0; i < 8; ++i) {
      const Estimate& e = r.gyros[0].parameters.at(kGyroParameterTable[i].name);
      ASSERT_TRUE(e.sigma.has_value());
      const double z = (e.value - true_values[i]) / *e.sigma;
      mean_z2[i] += z * z / kSets;
    }
  }
  for (int i = 0; i < 8; ++i) {
    EXPECT_GE(mean_z2[i], 0.85) << kGyroParameterTable[i].name;
    EXPECT_LE(mean_z2[i], 1.18) << kGyroParameterTable[i].name;
    ::testing::Test::RecordProperty(std::string("mean_z2_") + kGyroParameterTable[i].name,
                                    std::to_string(mean_z2[i]));
  }
}

TEST(JointConsistency, SeedPlanPassportHeld) {
  CheckConsistency(test::EightPositionPlan(), JointOptions{}, false, 31);
}

TEST(JointConsistency, FourAzimuthsPassportEstimatedWithTiltPriors) {
  JointOptions o;
  o.estimate_passport = true;
  CheckConsistency(test::AzimuthPlan({0, 90, 180, 270}), o, true, 77);
}

}  // namespace
}  // namespace dtg
