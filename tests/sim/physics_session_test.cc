// A whole 8-position session on the dynamic model, solved by the seed's analytic solution (an
// estimator independent of the simulator), gives back the gyro it was given.
#include <gtest/gtest.h>

#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/units.h"
#include "dynamic_session.h"
#include "sim_test_helpers.h"

namespace dtg::sim {
namespace {

sim::physics::GyroOnStandConfig SessionConfig(const GyroDescription& gyro, const TestPlan& plan,
                                              const StandPassport& passport) {
  sim::physics::GyroOnStandConfig c;
  c.gyro = gyro;
  c.site = MakeSite(55.75, 150);
  c.passport = sim::physics::MakePassportByIndex(plan, passport);
  c.seed = 2024;
  return c;
}

TEST(DynamicSession, NoiseFreeSessionSolvesBackExactly) {
  GyroDescription g = test::NoiseFree(test::ShippedTable2Gyro());
  const TestPlan plan = test::ShippedEightPositionPlan();
  StandPassport passport;
  passport.positions["2B"].angles_rad = {0.002, -0.001, 0.003};
  sim::physics::GyroOnStand gyro(SessionConfig(g, plan, passport));
  const test::DynamicSession s = test::RunDynamicSession(plan, gyro);
  EXPECT_EQ(s.stop_hits, 0);
  EXPECT_GT(s.simulated_s, 8 * 90.0);
  const CalibrationResult r =
      AnalyticCalibration({BuildEightPositionProblem(s.set, g.id, passport, MakeSite(55.75, 150))});
  for (const auto& [name, truth] : test::TrueParameters(g.parameters))
    EXPECT_NEAR(r.gyros[0].parameters.at(name).value, truth, 1e-6 * std::max(1.0, std::fabs(truth)))
        << name;
  EXPECT_NEAR(r.gyros[0].drift_deg_h.at("s2")[0].value, s.w0_deg_h[1](0), 1e-6);
}

TEST(DynamicSession, NoisySessionSolvesBackWithinReportedSigmas) {
  GyroDescription g = test::ShippedTable2Gyro();
  g.noise.drift_random_walk_deg_h_per_rth = 0;  // the session's sigmas count white noise only
  g.noise.lock_repeatability_arcsec = 0;
  const TestPlan plan = test::ShippedEightPositionPlan();
  sim::physics::GyroOnStand gyro(SessionConfig(g, plan, {}));
  const test::DynamicSession s = test::RunDynamicSession(plan, gyro);
  const CalibrationResult r =
      AnalyticCalibration({BuildEightPositionProblem(s.set, g.id, {}, MakeSite(55.75, 150))});
  for (const auto& [name, truth] : test::TrueParameters(g.parameters)) {
    const Estimate& e = r.gyros[0].parameters.at(name);
    EXPECT_LT(std::fabs(e.value - truth), 4 * *e.sigma) << name;
  }
}

}  // namespace
}  // namespace dtg::sim
