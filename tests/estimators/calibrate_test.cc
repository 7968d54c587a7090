// The single estimator entry: every method through Calibrate recovers the seed's Table 2 gyro
// from its exact currents, and failures come back by Reason, not by id.
#include <gtest/gtest.h>

#include <random>

#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const Site kMoscow = MakeSite(55.75, 150.0);
const std::map<std::string, Eigen::Vector2d> kDrifts = {{"s1", {-1.101, -0.881}},
                                                        {"s2", {-1.105, -0.867}}};

TEST(Calibrate, MethodNames) {
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint})
    EXPECT_EQ(MethodFromName(MethodName(m)), m);
  EXPECT_STREQ(MethodName(Method::kJoint), "joint");
  EXPECT_FALSE(MethodFromName("kalman"));
}

TEST(Calibrate, EveryMethodRecoversTable2) {
  const GyroParameters truth = test::Table2Gyro();
  const MeasurementSet set = test::SyntheticMeasurements(test::EightPositionPlan(), truth, kDrifts,
                                                         StandPassport{}, kMoscow);
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint}) {
    CalibrationOptions o;
    o.method = m;
    const CalibrationResult r = Calibrate(set, StandPassport{}, kMoscow, o);
    EXPECT_EQ(r.method, m);
    ASSERT_EQ(r.gyros.size(), 1u);
    for (const ParameterInfo& p : kGyroParameterTable)
      EXPECT_NEAR(r.gyros[0].parameters.at(p.name).value, truth.Value(p), 1e-9)
          << MethodName(m) << " " << p.name;
    for (const auto& [start, w0] : kDrifts)
      for (int c = 0; c < 2; ++c)
        EXPECT_NEAR(r.gyros[0].drift_deg_h.at(start)[c].value, w0(c), 1e-9) << start;
  }
}

TEST(Calibrate, IterativeDivergenceComesBackAsReasonWithItsSpectralRadius) {
  std::mt19937_64 rng(7);
  const auto plan = test::EightPositionPlan();
  for (int trial = 0; trial < 400; ++trial) {
    const GyroParameters g = test::RandomGyro(rng);
    const StandPassport passport = test::RandomPassport(plan, 25.0, rng);
    const MeasurementSet set = test::SyntheticMeasurements(plan, g, kDrifts, passport, kMoscow);
    const double rho =
        IterationSpectralRadius(BuildEightPositionProblem(set, "gyro", passport, kMoscow));
    if (rho < 1.5) continue;
    CalibrationOptions o;
    o.method = Method::kIterative;
    try {
      Calibrate(set, passport, kMoscow, o);
      FAIL() << "rho " << rho << " should diverge";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
      EXPECT_EQ(e.reason(), Reason::kDiverged);
      EXPECT_NEAR(e.iteration_state().spectral_radius, rho, 1e-12 * rho);
      EXPECT_GT(e.iteration_state().iterations, 0);
    }
    return;
  }
  FAIL() << "no divergent case found";
}

TEST(Calibrate, UnobservablePassportComesBackAsReason) {
  // The seed plan cannot determine the passport without priors (docs/physics.md section 12).
  const MeasurementSet set = test::SyntheticMeasurements(
      test::EightPositionPlan(), test::Table2Gyro(), kDrifts, StandPassport{}, kMoscow);
  CalibrationOptions o;
  o.method = Method::kJoint;
  o.joint.estimate_passport = true;
  try {
    Calibrate(set, StandPassport{}, kMoscow, o);
    FAIL() << "expected unobservable";
  } catch (const Error& e) {
    EXPECT_EQ(e.reason(), Reason::kUnobservable);
    EXPECT_EQ(e.exit_code(), 3);
  }
}

}  // namespace
}  // namespace dtg
