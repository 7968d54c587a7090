// The dynamic model of the gyro on the stand: its steady state is the static model's, the
// Geneva rate about xi loses the gyro with the loop closed, the seed's procedure does not.
#include <gtest/gtest.h>

#include <cmath>

#include "dtg/error.h"
#include "dtg/sim/physics/gyro_on_stand.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::sim::physics {
namespace {

sim::GyroDescription Table2(bool noisy) {
  sim::GyroDescription g;
  g.id = "T2";
  g.parameters = test::Table2Gyro();
  g.parameters.wh_deg_h_g2 = 0.05;  // visible at tilted positions only; exercised anyway
  g.w0_mean_deg_h = {-1.103, -0.874};
  if (noisy) {
    g.noise.noise_current_sigma_mA = 0.01;
    g.noise.turn_on_spread_deg_h = 0.03;
    g.noise.adc_bits = 10;
    g.noise.adc_range_mA = 2.0;
  } else {
    g.noise.lock_repeatability_arcsec = 30.0;  // kept: the lock angles are truth to compare with
  }
  return g;
}

GyroOnStandConfig Config(int xi, int z, bool noisy = false) {
  GyroOnStandConfig c;
  c.gyro = Table2(noisy);
  c.site = MakeSite(55.75, 150);
  c.base_azimuth_deg = 10.75;
  c.passport[{xi, z}] = {0.01, -0.02, 0.03};  // rad, a badly made position
  c.initial_xi_index = xi;
  c.initial_z_index = z;
  c.seed = 99;
  return c;
}

// Drive on, wait for synchronous speed, close the loop, settle.
void SpinUpAndClose(GyroOnStand& g, double settle_s = 5.0) {
  g.SetDrive(true);
  while (!g.SpunUp()) g.Step();
  g.SetLoopClosed(true);
  g.Advance(settle_s);
}

TEST(GyroOnStand, SteadyStateEqualsStaticModelAtEveryPosition) {
  for (int xi : {0, 1, 2})
    for (int z : {0, 1, 2, 3, 5}) {
      GyroOnStand g(Config(xi, z));
      SpinUpAndClose(g, 30.0);
      // The static generator's function, fed with the truth the dynamic model reports.
      const Eigen::Vector2d expected = sim::SteadyStateCurrents_mA(
          g.config().gyro.parameters, g.StartDrift_deg_h(), 45.0 * xi * kDegToRad,
          45.0 * z * kDegToRad, 10.75 * kDegToRad, g.OrientationAngles_rad(), g.config().site);
      const Eigen::Vector2d J = g.TorquerCurrents_mA();
      EXPECT_LT((J - expected).norm(), 1e-6 * expected.norm()) << "xi " << xi << " z " << z;
      EXPECT_EQ(g.RotorStopHits(), 0);
      EXPECT_LT(g.RotorDeflection_rad().norm(), 1e-12);
    }
}

TEST(GyroOnStand, XiRotationAtGenevaRateWithLoopClosedHitsTheStop) {
  GyroOnStand g(Config(0, 0));
  SpinUpAndClose(g);
  g.MoveAxisToIndex(Axis::kXi, 1);
  while (!g.AxisMoveDone(Axis::kXi)) g.Step();
  EXPECT_GE(g.RotorStopHits(), 1);
}

TEST(GyroOnStand, ZRotationWithLoopClosedDoesNot) {
  GyroOnStand g(Config(0, 0));
  SpinUpAndClose(g);
  g.MoveAxisToIndex(Axis::kZ, 2);
  double peak_deg = 0;
  while (!g.AxisMoveDone(Axis::kZ)) {
    g.Step();
    peak_deg = std::max(peak_deg, g.RotorDeflection_rad().norm() * kRadToDeg);
  }
  EXPECT_EQ(g.RotorStopHits(), 0);
  EXPECT_LT(peak_deg, 0.01);  // only the lock errors couple the spin-axis rate in
  EXPECT_EQ(g.PositionCode(Axis::kZ), 2);
}

TEST(GyroOnStand, SlowXiRotationBelowMaxPrecessionRateDoesNot) {
  // A crank of 8 deg/s gives a Geneva peak of 8 * 0.618 = 4.9 deg/s < 6 deg/s.
  GyroOnStandConfig c = Config(0, 0);
  c.constants.stand.crank_rate_deg_s = 8.0;
  GyroOnStand g(c);
  SpinUpAndClose(g);
  g.MoveAxisToIndex(Axis::kXi, 2);
  double peak_rate_deg_s = 0;
  while (!g.AxisMoveDone(Axis::kXi)) {
    g.Step();
    peak_rate_deg_s = std::max(peak_rate_deg_s, g.CaseRate_rad_s().head<2>().norm() * kRadToDeg);
  }
  EXPECT_NEAR(peak_rate_deg_s, 8.0 * std::sin(kPi / 8) / (1 - std::sin(kPi / 8)), 0.05);
  EXPECT_EQ(g.RotorStopHits(), 0);
  EXPECT_FALSE(g.LoopSaturated());
}

TEST(GyroOnStand, SeedProcedureOpenLoopDriveOffRunDownThenTurn) {
  GyroOnStand g(Config(0, 0));
  SpinUpAndClose(g);
  // Loop open but the rotor still at speed: the free rotor stays put while the case turns.
  {
    GyroOnStand h(Config(0, 0));
    SpinUpAndClose(h);
    h.SetLoopClosed(false);
    h.MoveAxisToIndex(Axis::kXi, 1);
    while (!h.AxisMoveDone(Axis::kXi)) h.Step();
    EXPECT_GE(h.RotorStopHits(), 1);
  }
  g.SetLoopClosed(false);
  g.SetDrive(false);
  while (g.SpinFraction() >= g.config().constants.drive.caged_spin_fraction) g.Step();
  EXPECT_NEAR(g.time_s(), 20.0 + 5.0 + 5.0 * std::log(10.0), 0.01);  // spin-up, settle, run-down
  g.MoveAxisToIndex(Axis::kXi, 2);
  while (!g.AxisMoveDone(Axis::kXi)) g.Step();
  EXPECT_EQ(g.RotorStopHits(), 0);
  EXPECT_EQ(g.PositionCode(Axis::kXi), 2);
  // After locking: spin up (a new start), close, settle: the steady state of the new position.
  SpinUpAndClose(g, 30.0);
  EXPECT_EQ(g.Starts(), 2);
  EXPECT_LT((g.TorquerCurrents_mA() - g.SteadyStateCurrents_mA()).norm(),
            1e-6 * g.SteadyStateCurrents_mA().norm());
}

TEST(GyroOnStand, ReadingsAreQuantisedAndDeterministic) {
  GyroOnStand a(Config(0, 0, true)), b(Config(0, 0, true));
  SpinUpAndClose(a);
  SpinUpAndClose(b);
  const double step = 4.0 / 1024;
  double sum = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    a.Step();
    b.Step();
    const Eigen::Vector2d ra = a.ReadCurrents_mA();
    EXPECT_EQ(ra, b.ReadCurrents_mA());
    EXPECT_NEAR(ra(0) / step, std::nearbyint(ra(0) / step), 1e-9);
    sum += ra(0);
  }
  EXPECT_EQ(a.StartDrift_deg_h(), b.StartDrift_deg_h());
  EXPECT_NE(a.StartDrift_deg_h(), a.config().gyro.w0_mean_deg_h);  // drawn with the spread
  // The mean of the readings is the steady state within the noise of the mean (0.01 / sqrt(n)).
  EXPECT_NEAR(sum / n, a.SteadyStateCurrents_mA()(0), 5 * 0.01 / std::sqrt(n));
}

// The model's constants and configuration validate themselves (void Validate, Range constants):
// the defaults pass, a value out of range is refused with the physics area's id.
TEST(GyroOnStandConfig, ValidateRefusesConstantsOutOfRange) {
  GyroOnStandConfig c = Config(0, 0);
  EXPECT_NO_THROW(c.Validate());
  auto id_of = [](const GyroOnStandConfig& config) {
    try {
      config.Validate();
    } catch (const Error& e) {
      return e.id();
    }
    return std::string("accepted");
  };
  GyroOnStandConfig bad = c;
  bad.constants.loop_rate_hz = 10.0;  // below 1 kHz
  EXPECT_EQ(id_of(bad), "physics.constants");
  bad = c;
  bad.constants.loop.T1_s = 0.0;
  EXPECT_EQ(id_of(bad), "physics.loop");
  bad = c;
  bad.constants.drive.caged_spin_fraction = 1.0;  // (0, 1)
  EXPECT_EQ(id_of(bad), "physics.drive");
  bad = c;
  bad.constants.stand.geneva_slots = 2;
  EXPECT_EQ(id_of(bad), "physics.stand");
  bad = c;
  bad.base_azimuth_deg = 400.0;
  EXPECT_EQ(id_of(bad), "physics.azimuth");
}

}  // namespace
}  // namespace dtg::sim::physics
