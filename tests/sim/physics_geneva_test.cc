// Geneva drive and stand axis against the seed's numbers (eq. 3, section 6 of docs/physics.md).
#include <gtest/gtest.h>

#include <cmath>

#include "dtg/sim/physics/geneva_drive.h"
#include "dtg/sim/physics/stand_axis_model.h"
#include "dtg/units.h"

namespace dtg::sim::physics {
namespace {

TEST(GenevaDrive, PeakRateIsSeedsThirteenPointSix) {
  const GenevaDrive g(8);
  // lambda / (1 - lambda) * 22 deg/s with lambda = sin(22.5 deg) (seed: 13.6 deg/s).
  EXPECT_NEAR(g.PeakRateRatio() * 22.0, 13.6, 0.1);
  EXPECT_NEAR(g.RateRatio(0.0), g.PeakRateRatio(), 1e-15);  // at mid-stroke
}

TEST(GenevaDrive, AngleIsContinuousAndRateIsItsDerivative) {
  const GenevaDrive g(8);
  const double h = 1e-6;
  for (double c = -kPi; c < 3 * kPi; c += 0.01) {
    const double numeric = (g.CrossAngle_rad(c + h) - g.CrossAngle_rad(c - h)) / (2 * h);
    EXPECT_NEAR(numeric, g.RateRatio(c), 1e-6) << c;
  }
  // Engagement boundaries: the cross enters and leaves with zero rate and no jump.
  const double a = g.engaged_half_angle_rad();
  EXPECT_NEAR(a, 67.5 * kDegToRad, 1e-15);
  EXPECT_NEAR(g.CrossAngle_rad(-a - 1e-9), g.CrossAngle_rad(-a + 1e-9), 1e-8);
  EXPECT_NEAR(g.CrossAngle_rad(a - 1e-9), g.CrossAngle_rad(a + 1e-9), 1e-8);
  EXPECT_NEAR(g.RateRatio(a - 1e-9), 0.0, 1e-8);
  EXPECT_DOUBLE_EQ(g.CrossAngle_rad(GenevaDrive::DwellCentre_rad(3)), 3 * 45 * kDegToRad);
}

TEST(StandAxisModel, OneIndexIsFortyFiveDegreesAtUpToThirteenPointSixDegPerSecond) {
  StandAxisModel axis(StandConstants{}, 0);
  EXPECT_EQ(axis.PositionCode(), 0);
  axis.MoveToIndex(1);
  double peak_deg_s = 0, t = 0, t_lock = 0;
  const double dt = 1e-3;
  bool saw_no_code = false;
  while (!axis.MoveDone() && t < 60) {
    axis.Step(dt);
    t += dt;
    if (t_lock == 0 && axis.LockEvents() == 1) t_lock = t;
    peak_deg_s = std::max(peak_deg_s, axis.MeanRate_rad_s() * kRadToDeg);
    saw_no_code |= axis.PositionCode() == StandAxisModel::kNoCode;
  }
  EXPECT_TRUE(saw_no_code);  // between positions the microswitches show no code
  EXPECT_NEAR(peak_deg_s, 13.6, 0.1);
  EXPECT_DOUBLE_EQ(axis.Angle_rad() * kRadToDeg, 45.0);  // locked: exactly one slot pitch
  EXPECT_TRUE(axis.Locked());
  EXPECT_EQ(axis.PositionCode(), 1);
  // From mid-dwell to the end of the stroke: 180 + 67.5 deg of crank at 22 deg/s = 11.25 s,
  // plus the motor's lag (50 ms); then the braked crank coasts to rest inside the dwell.
  EXPECT_NEAR(t_lock, 247.5 / 22.0 + 0.05, 0.01);
  EXPECT_LT(t - t_lock, 1.0);
}

TEST(StandAxisModel, CodesEveryFortyFiveDegreesBothWays) {
  StandAxisModel axis(StandConstants{}, 0);
  for (int target : {2, -1, 7}) {
    axis.MoveToIndex(target);
    double t = 0;
    while (!axis.MoveDone() && t < 400) {
      axis.Step(1e-3);
      t += 1e-3;
    }
    EXPECT_DOUBLE_EQ(axis.Angle_rad() * kRadToDeg, 45.0 * target);
    EXPECT_EQ(axis.PositionCode(), ((target % 8) + 8) % 8);
  }
  EXPECT_EQ(axis.LockEvents(), 2 + 3 + 8);  // one lock per slot passed
}

TEST(StandAxisModel, JammedMotorDoesNotMove) {
  StandAxisModel axis(StandConstants{}, 0);
  axis.SetJammed(true);
  axis.MoveToIndex(1);
  for (int i = 0; i < 20000; ++i) axis.Step(1e-3);
  EXPECT_DOUBLE_EQ(axis.Angle_rad(), 0.0);
  EXPECT_FALSE(axis.MoveDone());
}

}  // namespace
}  // namespace dtg::sim::physics
