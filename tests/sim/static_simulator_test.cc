// The static generator against numbers derived independently: the seed's analytic solution
// (estimators/dtg/estimators/seed) solves its data back to the gyro it was given; its reported
// sigmas are the scatter it produces; white noise averages as 1/sqrt(N); the ADC step shows at 10
// bits only.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "dtg/error.h"
#include "dtg/measurements.h"
#include "dtg/sim/current_adc.h"
#include "dtg/units.h"
#include "sim_test_helpers.h"

namespace dtg::sim {
namespace {

using test::NoiseFree;
using test::ShippedEightPositionPlan;
using test::ShippedTable2Gyro;
using test::SolveAnalytic;
using test::TrueParameters;

// The seed's Table 3 passport: base turned 10.75 deg, expressed as per-position angles.
StandPassport Table3Passport() {
  StandPassport p;
  const double a = 10.75 * kDegToRad;
  auto set = [&](const char* label, double al, double be, double ga) {
    p.positions[label].angles_rad = {al, be, ga};
  };
  for (const char* l : {"1A", "1B", "1C", "1D"}) set(l, 0, 0, a);
  set("2A", 0, a, 0);
  set("2B", a, 0, 0);
  set("2C", 0, -a, 0);
  set("2D", -a, 0, 0);
  return p;
}

TEST(StaticSimulator, NoiseFreeCurrentsAreModelMdReferenceNumbers) {
  // docs/physics.md section 14 (checked): Table 2 gyro, ideal stand, lat 55.75, with the Table 2
  // one-start drifts: group 1 w0 = (-1.101, -0.881), group 2 w0 = (-1.105, -0.867) deg/h.
  GyroDescription g = NoiseFree(ShippedTable2Gyro());
  const Site site = MakeSite(55.75, 0);
  NormalSource rng(1);
  g.w0_mean_deg_h = {-1.101, -0.881};
  const StaticSimulation s1 = SimulateStatic(ShippedEightPositionPlan(), g, {}, site, rng);
  g.w0_mean_deg_h = {-1.105, -0.867};
  const StaticSimulation s2 = SimulateStatic(ShippedEightPositionPlan(), g, {}, site, rng);
  ASSERT_EQ(s1.measurements.rows.size(), 8u);
  EXPECT_NEAR(s1.measurements.rows[0].J_mA(0), 0.01217, 5e-6);  // 1A
  EXPECT_NEAR(s1.measurements.rows[0].J_mA(1), 0.12579, 5e-6);
  EXPECT_NEAR(s2.measurements.rows[4].J_mA(0), 0.01544, 5e-6);  // 2A
  EXPECT_NEAR(s2.measurements.rows[4].J_mA(1), 0.15116, 5e-6);
  EXPECT_FALSE(s1.measurements.rows[0].sigma_J_mA.has_value());  // zero sigma is not written
}

TEST(StaticSimulator, NoiseFreeSolvesBackExactlyWithTurnedBaseAndPassport) {
  const GyroDescription g = NoiseFree(ShippedTable2Gyro());
  const Site site = MakeSite(55.75, 150);
  for (double psi_deg : {0.0, 10.75, -37.0}) {
    TestPlan plan = ShippedEightPositionPlan();
    for (PlannedStart& st : plan.starts) st.base_azimuth_deg = psi_deg;
    const StandPassport passport = Table3Passport();
    NormalSource rng(3);
    const StaticSimulation s = SimulateStatic(plan, g, passport, site, rng);
    const CalibrationResult r = SolveAnalytic(s, passport, site);
    for (const auto& [name, truth] : TrueParameters(g.parameters))
      EXPECT_NEAR(r.gyros[0].parameters.at(name).value, truth, 1e-9) << name << " psi " << psi_deg;
    for (const StartTruth& st : s.truth.starts)
      for (int a = 0; a < 2; ++a)
        EXPECT_NEAR(r.gyros[0].drift_deg_h.at(st.id)[a].value, st.w0_deg_h(a), 1e-10);
  }
}

TEST(StaticSimulator, MatchesTheIndependentNumpyModelOfDataExamples) {
  // data/examples/table2-turned-base.csv comes from scripts/make_examples.py, a numpy
  // implementation of docs/physics.md that shares no code with this one: Table 2 gyro, Table 3
  // passport, lat 55.75, w0 per start (-1.101, -0.881) and (-1.105, -0.867).
  const std::string dir = std::string(DTG_SOURCE_DIR) + "/data/examples/";
  const MeasurementSet numpy = ReadMeasurementsCsv(dir + "table2-turned-base.csv");
  const StandPassport passport = ReadPassportJson(dir + "table3-passport.json");
  GyroDescription g = NoiseFree(ShippedTable2Gyro());
  const Site site = MakeSite(55.75, 0);
  int compared = 0;
  for (const auto& [start, w0] :
       std::map<std::string, Eigen::Vector2d>{{"s1", {-1.101, -0.881}}, {"s2", {-1.105, -0.867}}}) {
    g.w0_mean_deg_h = w0;
    NormalSource rng(1);
    const StaticSimulation s = SimulateStatic(ShippedEightPositionPlan(), g, passport, site, rng);
    for (const MeasurementRow& want : numpy.rows) {
      if (want.start != start) continue;
      for (const MeasurementRow& got : s.measurements.rows) {
        if (got.position == want.position) {
          EXPECT_LT((got.J_mA - want.J_mA).norm(), 1e-12) << want.position;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 8);
}

TEST(StaticSimulator, TruthIsReturnedAndConsistent) {
  const GyroDescription g = ShippedTable2Gyro();
  const Site site = MakeSite(55.75, 0);
  NormalSource rng(11);
  const StaticSimulation s =
      SimulateStatic(ShippedEightPositionPlan(), g, Table3Passport(), site, rng);
  ASSERT_EQ(s.truth.visits.size(), s.measurements.rows.size());
  ASSERT_EQ(s.truth.starts.size(), 2u);
  // Turn-on spread 0.03 deg/h: two starts do not draw the same w0.
  EXPECT_NE(s.truth.starts[0].w0_deg_h(0), s.truth.starts[1].w0_deg_h(0));
  for (const VisitTruth& v : s.truth.visits) {
    const MeasurementRow& row = s.measurements.rows[static_cast<size_t>(v.row)];
    const Eigen::Vector2d w0 = s.truth.starts[row.start == "s1" ? 0 : 1].w0_deg_h;
    const Eigen::Vector2d J =
        SteadyStateCurrents_mA(g.parameters, w0, row.theta_deg * kDegToRad, row.phi_deg * kDegToRad,
                               0, v.angles_rad, site);
    EXPECT_TRUE(J.isApprox(v.J_steady_mA, 1e-14));
    // Lock extras: 30 arcsec 1-sigma, so a draw beyond 6 sigma means a unit slip.
    for (double e : v.lock_extra_rad) EXPECT_LT(std::fabs(e), 180 * kArcsecToRad);
    // The mean is the steady state plus noise of the size the row reports.
    for (int a = 0; a < 2; ++a)
      EXPECT_LT(std::fabs(row.J_mA(a) - v.J_steady_mA(a)), 6 * (*row.sigma_J_mA)(a));
  }
}

TEST(StaticSimulator, SameSeedSameNumbersOtherSeedOthers) {
  const GyroDescription g = ShippedTable2Gyro();
  const Site site = MakeSite(55.75, 0);
  NormalSource a(5), b(5), c(6);
  const StaticSimulation sa = SimulateStatic(ShippedEightPositionPlan(), g, {}, site, a);
  const StaticSimulation sb = SimulateStatic(ShippedEightPositionPlan(), g, {}, site, b);
  const StaticSimulation sc = SimulateStatic(ShippedEightPositionPlan(), g, {}, site, c);
  for (size_t i = 0; i < sa.measurements.rows.size(); ++i) {
    EXPECT_EQ(sa.measurements.rows[i].J_mA, sb.measurements.rows[i].J_mA);
    EXPECT_NE(sa.measurements.rows[i].J_mA, sc.measurements.rows[i].J_mA);
  }
}

// Runs `runs` seeds, solves each with the analytic solution using the passport the simulation
// used, and returns the mean of ((estimate - truth) / reported sigma)^2 over the 8 gyro
// parameters and the worst |z|. A consistent sigma gives a mean near 1 (NEES-style check).
struct Consistency {
  double mean_z2 = 0, max_abs_z = 0;
};
Consistency RunConsistency(const GyroDescription& g, StaticSimulationOptions::Level level,
                           int runs) {
  const Site site = MakeSite(55.75, 0);
  const StandPassport passport = Table3Passport();
  StaticSimulationOptions options;
  options.level = level;
  Consistency c;
  int n = 0;
  for (int run = 0; run < runs; ++run) {
    NormalSource rng(1000 + static_cast<std::uint64_t>(run));
    const StaticSimulation s =
        SimulateStatic(ShippedEightPositionPlan(), g, passport, site, rng, options);
    const CalibrationResult r = SolveAnalytic(s, passport, site);
    for (const auto& [name, truth] : TrueParameters(g.parameters)) {
      const Estimate& e = r.gyros[0].parameters.at(name);
      const double z = (e.value - truth) / *e.sigma;
      c.mean_z2 += z * z;
      c.max_abs_z = std::max(c.max_abs_z, std::fabs(z));
      ++n;
    }
  }
  c.mean_z2 /= n;
  ::testing::Test::RecordProperty("mean_z2", std::to_string(c.mean_z2));
  ::testing::Test::RecordProperty("max_abs_z", std::to_string(c.max_abs_z));
  return c;
}

TEST(StaticSimulator, ReportedSigmasAreTheScatterWhiteNoiseAdcAndLock) {
  // No random walk: the row sigmas are then exact, so the propagated ones must be too.
  GyroDescription g = ShippedTable2Gyro();
  g.noise.drift_random_walk_deg_h_per_rth = 0;
  // 400 runs x 8 parameters: the mean of z^2 has a standard error of about 0.05 (the eight
  // are correlated within a run), so [0.8, 1.2] fails for a sigma wrong by 10 %.
  const Consistency c = RunConsistency(g, StaticSimulationOptions::Level::kMeans, 400);
  EXPECT_GT(c.mean_z2, 0.8);
  EXPECT_LT(c.mean_z2, 1.2);
  EXPECT_LT(c.max_abs_z, 4.5);
}

TEST(StaticSimulator, SigmasStayHonestWithRandomWalkDrift) {
  // The walk's share is counted from turn-on, which is conservative for differences: mean z^2
  // may fall below 1 but must not exceed it, and every estimate stays within 4 sigma.
  GyroDescription g = ShippedTable2Gyro();
  g.noise.drift_random_walk_deg_h_per_rth = 0.05;  // five times the shipped gyro's
  const Consistency c = RunConsistency(g, StaticSimulationOptions::Level::kMeans, 300);
  EXPECT_LT(c.mean_z2, 1.15);
  EXPECT_LT(c.max_abs_z, 4.0);
}

TEST(StaticSimulator, SampleLevelAgreesWithMeanLevel) {
  // The per-sample path has the same statistics as the exact draw of the means.
  const Consistency c =
      RunConsistency(ShippedTable2Gyro(), StaticSimulationOptions::Level::kSamples, 60);
  EXPECT_GT(c.mean_z2, 0.5);
  EXPECT_LT(c.mean_z2, 1.5);
  EXPECT_LT(c.max_abs_z, 4.0);
}

// Standard deviation over seeds of the first row's mean Jx, white noise only.
double ScatterOfMean_mA(double dwell_s, double* reported_sigma) {
  GyroDescription g = NoiseFree(ShippedTable2Gyro());
  g.noise.noise_current_sigma_mA = 0.01;
  TestPlan plan = ShippedEightPositionPlan();
  for (PlannedStart& st : plan.starts)
    for (PlannedPosition& p : st.positions) p.dwell_s = dwell_s;
  double sum = 0, sum2 = 0;
  const int runs = 2000;
  StaticSimulationOptions options;
  options.level = StaticSimulationOptions::Level::kSamples;
  for (int run = 0; run < runs; ++run) {
    NormalSource rng(77 + static_cast<std::uint64_t>(run));
    const StaticSimulation s = SimulateStatic(plan, g, {}, MakeSite(55.75, 0), rng, options);
    const double x = s.measurements.rows[0].J_mA(0);
    sum += x;
    sum2 += x * x;
    *reported_sigma = (*s.measurements.rows[0].sigma_J_mA)(0);
  }
  const double mean = sum / runs;
  return std::sqrt((sum2 / runs - mean * mean) * runs / (runs - 1));
}

TEST(StaticSimulator, SigmaOfMeanShrinksAsOneOverRootN) {
  double reported_short = 0, reported_long = 0;
  // 100 Hz: 1 s -> 100 samples, 16 s -> 1600 samples; ratio 4 expected.
  const double short_dwell = ScatterOfMean_mA(1.0, &reported_short);
  const double long_dwell = ScatterOfMean_mA(16.0, &reported_long);
  EXPECT_NEAR(short_dwell, 0.01 / std::sqrt(100.0), 0.01 / 10 * 0.05);  // 2000 runs: 1.6 % s.e.
  EXPECT_NEAR(short_dwell / long_dwell, 4.0, 4.0 * 0.07);
  EXPECT_NEAR(reported_short, 0.001, 1e-12);
  EXPECT_NEAR(reported_long, 0.00025, 1e-12);
}

TEST(StaticSimulator, AdcStepVisibleAtTenBitsNotAtFourteen) {
  // Noise 1 uA per sample: below the 10-bit step (3.9 uA over +-2 mA) and above the 14-bit
  // one (0.24 uA). At 10 bits the noise cannot dither the converter, so each mean sits on the
  // staircase, off the true current by up to half a step (far more than sigma/sqrt(N) = 13 nA).
  // At 14 bits it is dithered and the error of the mean is the noise's.
  GyroDescription g = NoiseFree(ShippedTable2Gyro());
  g.noise.noise_current_sigma_mA = 0.001;
  g.noise.adc_range_mA = 2.0;
  const double noise_of_mean = 0.001 / std::sqrt(6000.0);
  double worst10 = 0, worst14 = 0;
  for (int bits : {10, 14}) {
    g.noise.adc_bits = bits;
    const CurrentAdc adc(bits, 2.0);
    StaticSimulationOptions options;
    options.keep_samples = true;
    NormalSource rng(21);
    const StaticSimulation s =
        SimulateStatic(ShippedEightPositionPlan(), g, {}, MakeSite(55.75, 0), rng, options);
    for (const VisitTruth& v : s.truth.visits)
      for (int a = 0; a < 2; ++a) {
        const double err =
            std::fabs(s.measurements.rows[static_cast<size_t>(v.row)].J_mA(a) - v.J_steady_mA(a));
        (bits == 10 ? worst10 : worst14) = std::max(bits == 10 ? worst10 : worst14, err);
        EXPECT_LT(err, adc.step_mA() / 2 + 5 * noise_of_mean);
      }
    for (const Eigen::Vector2d& J : s.samples[0].J_mA)  // every sample is a code times the step
      for (int a = 0; a < 2; ++a)
        EXPECT_NEAR(J(a) / adc.step_mA(), std::nearbyint(J(a) / adc.step_mA()), 1e-9);
  }
  EXPECT_GT(worst10, 20 * noise_of_mean);  // the staircase shows
  EXPECT_LT(worst14, 5 * noise_of_mean);   // it does not
}

TEST(StaticSimulator, MeansLevelFallsBackToSamplesWhenTheAdcIsNotDithered) {
  // Noise 1 uA below the 10-bit step: the exact-mean shortcut would be wrong, so the fast level
  // must simulate the samples, and then it makes exactly the draws of the sample level.
  GyroDescription g = NoiseFree(ShippedTable2Gyro());
  g.noise.noise_current_sigma_mA = 0.001;
  g.noise.adc_bits = 10;
  g.noise.adc_range_mA = 2.0;
  StaticSimulationOptions fast, full;
  fast.level = StaticSimulationOptions::Level::kMeans;
  full.level = StaticSimulationOptions::Level::kSamples;
  NormalSource a(8), b(8);
  const StaticSimulation sa =
      SimulateStatic(ShippedEightPositionPlan(), g, {}, MakeSite(55.75, 0), a, fast);
  const StaticSimulation sb =
      SimulateStatic(ShippedEightPositionPlan(), g, {}, MakeSite(55.75, 0), b, full);
  for (size_t i = 0; i < sa.measurements.rows.size(); ++i)
    EXPECT_EQ(sa.measurements.rows[i].J_mA, sb.measurements.rows[i].J_mA);
  // Not dithered: the sigma carries the whole q^2/12 of the staircase, not q^2/12/N.
  EXPECT_NEAR((*sa.measurements.rows[0].sigma_J_mA)(0),
              std::sqrt(1e-6 / 6000 + std::pow(4.0 / 1024, 2) / 12), 1e-12);
}

TEST(CurrentAdc, ClipsAtFullScale) {
  const CurrentAdc adc(10, 2.0);
  EXPECT_DOUBLE_EQ(adc.step_mA(), 4.0 / 1024);
  EXPECT_DOUBLE_EQ(adc.Convert(5.0), 511 * 4.0 / 1024);
  EXPECT_DOUBLE_EQ(adc.Convert(-5.0), -2.0);
  EXPECT_DOUBLE_EQ(adc.Convert(0.0019), 0.0);  // below half a step
  EXPECT_DOUBLE_EQ(adc.Convert(0.0020), 4.0 / 1024);
  EXPECT_DOUBLE_EQ(CurrentAdc(0, 2.0).Convert(0.123456), 0.123456);
}

TEST(NormalSource, MomentsAndDeterminism) {
  NormalSource a(42), b(42);
  double s = 0, s2 = 0, s4 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.Standard();
    EXPECT_EQ(x, b.Standard());
    s += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(s2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0 / n));  // Gaussian kurtosis
}

// Samples kept with means drawn directly: refused, naming the request fields (samples,
// level=samples) and no command-line option.
TEST(StaticSimulator, OptionsRefuseSamplesWithMeans) {
  StaticSimulationOptions o;
  o.keep_samples = true;
  EXPECT_NO_THROW(o.Validate());
  o.level = StaticSimulationOptions::Level::kMeans;
  try {
    o.Validate();
    ADD_FAILURE() << "kept samples with kMeans accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "request.level");
    EXPECT_EQ(e.facts().field, "samples");
    EXPECT_EQ(std::string(e.what()), "samples needs level=samples [request.level]");
  }
}

}  // namespace
}  // namespace dtg::sim
