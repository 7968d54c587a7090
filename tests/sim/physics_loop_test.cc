// The rate-sensor loop alone: its steady state is seed eq. 2, its limit is the maximum
// precession rate, and the rotor reaches its stop beyond it.
#include <gtest/gtest.h>

#include <cmath>

#include "dtg/sim/physics/rate_sensor_loop.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::sim::physics {
namespace {

constexpr double kDegSToRadS = kDegToRad;
constexpr double kDegHToRadS = 1.0 / kRadPerSToDegPerH;

// Closed loop, spun up, constant case rate about case x of `rate_deg_s` switched on at t = 0
// (a step: harsher than any real profile). Returns the stop hits after `duration_s`.
int StopHitsAtConstantRate(double rate_deg_s, double duration_s, double* peak_theta_deg) {
  RateSensorLoop loop(LoopConstants{}, test::Table2Gyro(), 1e-3);
  loop.SetClosed(true);
  *peak_theta_deg = 0;
  const Eigen::Vector2d w(rate_deg_s * kDegSToRadS, 0.0);
  for (int i = 0; i < static_cast<int>(duration_s * 1000); ++i) {
    loop.Step(w, Eigen::Vector2d::Zero(), 1.0, false);
    *peak_theta_deg = std::max(*peak_theta_deg, loop.Deflection_rad().norm() * kRadToDeg);
  }
  return loop.StopHits();
}

TEST(RateSensorLoop, FollowsBelowTheMaximumPrecessionRateAndHitsTheStopAbove) {
  double peak = 0;
  EXPECT_EQ(StopHitsAtConstantRate(5.5, 5.0, &peak), 0);
  EXPECT_LT(peak, 0.5);
  EXPECT_EQ(StopHitsAtConstantRate(6.5, 5.0, &peak), 1);
  EXPECT_DOUBLE_EQ(peak, 0.5);  // held on the stop
  // Beyond the limit the rotor falls behind at (6.5 - 6) deg/s: 0.5 deg in about 1 s.
}

TEST(RateSensorLoop, SteadyStateIsSeedEquationTwo) {
  // K J + d = w with the Table 2 K: the loop's integrators leave no static error.
  const GyroParameters g = test::Table2Gyro();
  RateSensorLoop loop(LoopConstants{}, g, 1e-3);
  loop.SetClosed(true);
  const Eigen::Vector2d w_deg_h(8.4652, -3.0), d_deg_h(-1.1, 0.9);
  for (int i = 0; i < 20000; ++i) loop.Step(w_deg_h * kDegHToRadS, d_deg_h, 1.0, false);
  const Eigen::Vector2d expected = g.K().inverse() * (w_deg_h - d_deg_h);
  EXPECT_LT((loop.Current_mA() - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT(loop.Deflection_rad().norm(), 1e-12);
}

TEST(RateSensorLoop, OpenLoopRotorStaysInInertialSpace) {
  // Open loop, no drift: theta_dot = -w (after the nutation has died out), so 1 deg/s about x
  // for 0.3 s deflects the rotor by 0.3 deg the other way.
  RateSensorLoop loop(LoopConstants{}, test::Table2Gyro(), 1e-3);
  for (int i = 0; i < 300; ++i)
    loop.Step({1.0 * kDegSToRadS, 0.0}, Eigen::Vector2d::Zero(), 1.0, false);
  EXPECT_NEAR(loop.Deflection_rad()(0) * kRadToDeg, -0.3, 0.01);
  EXPECT_EQ(loop.StopHits(), 0);
  EXPECT_TRUE(loop.Current_mA().isZero());
}

}  // namespace
}  // namespace dtg::sim::physics
