// Noise-free data: the joint fit with the passport held must reproduce the seed's analytic
// solution (seed eq. 7, an exact 4x4 solve with the true At) to 1e-9 relative, for stands that
// are far from ideal, and several gyros in one file must not change any of them.
#include <gtest/gtest.h>

#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

void ExpectRelativelyEqual(double a, double b, double scale, const std::string& what) {
  EXPECT_LE(std::abs(a - b), 1e-9 * scale) << what << ": joint " << a << " analytic " << b;
}

void CompareWithAnalytic(const MeasurementSet& set, const StandPassport& passport,
                         const Site& site) {
  const CalibrationResult joint = JointCalibration(set, passport, site, JointOptions{});
  std::vector<EightPositionProblem> problems;
  for (const std::string& g : GyroIds(set))
    problems.push_back(BuildEightPositionProblem(set, g, passport, site));
  const CalibrationResult analytic = AnalyticCalibration(problems);
  ASSERT_EQ(joint.gyros.size(), analytic.gyros.size());
  for (size_t g = 0; g < joint.gyros.size(); ++g) {
    const GyroCalibration& j = joint.gyros[g];
    const GyroCalibration& a = analytic.gyros[g];
    EXPECT_EQ(j.id, a.id);
    // Relative to the size of the block the parameter belongs to (a coupling of 0.01 next to a
    // scale of 75 is judged against 75, as a relative error of the matrix).
    for (const char* n : {"Kx", "Ky", "Kxy", "Kyx"})
      ExpectRelativelyEqual(j.parameters.at(n).value, a.parameters.at(n).value, 100.0, n);
    for (const char* n : {"wgx", "wgy", "wkvx", "wkvy"})
      ExpectRelativelyEqual(j.parameters.at(n).value, a.parameters.at(n).value, 3.0, n);
    ASSERT_EQ(j.drift_deg_h.size(), a.drift_deg_h.size());
    for (const auto& [start, w0] : a.drift_deg_h)
      for (int c = 0; c < 2; ++c)
        ExpectRelativelyEqual(j.drift_deg_h.at(start)[c].value, w0[c].value, 3.0, "w0 " + start);
  }
  EXPECT_TRUE(joint.unobservable.empty());
  EXPECT_EQ(joint.rank, joint.parameter_count);
}

TEST(JointAgreesWithAnalytic, SeedPlanRandomGyrosAndMisalignedStands) {
  const Site site = MakeSite(55.75, 150.0);
  std::mt19937_64 rng(20261213);
  const auto plan = test::EightPositionPlan();
  for (int trial = 0; trial < 20; ++trial) {
    const GyroParameters gyro = test::RandomGyro(rng);
    // Up to 5 deg on every angle: far beyond a real stand, where the ideal-stand analytic
    // solution would be badly biased; with the true passport both must be exact.
    const StandPassport passport = test::RandomPassport(plan, 5.0, rng);
    const auto w0 = test::RandomStartDrifts(plan, rng);
    SCOPED_TRACE("trial " + std::to_string(trial));
    CompareWithAnalytic(test::SyntheticMeasurements(plan, gyro, w0, passport, site), passport,
                        site);
  }
}

TEST(JointAgreesWithAnalytic, Table2GyroTwoAzimuthsThreeGyrosInOneFile) {
  const Site site = MakeSite(55.75, 150.0);
  std::mt19937_64 rng(7);
  const auto plan = test::AzimuthPlan({0.0, 10.75});
  const StandPassport passport = test::RandomPassport(plan, 0.5, rng);
  MeasurementSet set;
  set.source = "synthetic";
  for (int g = 0; g < 3; ++g) {
    const GyroParameters gyro = g == 0 ? test::Table2Gyro() : test::RandomGyro(rng);
    test::Append(&set, test::SyntheticMeasurements(plan, gyro, test::RandomStartDrifts(plan, rng),
                                                   passport, site, "g" + std::to_string(g)));
  }
  CompareWithAnalytic(set, passport, site);
}

}  // namespace
}  // namespace dtg
