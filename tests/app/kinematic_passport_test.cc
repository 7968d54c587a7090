// A kinematic passport end to end, in process: a stand with every physical error source (base
// level, frame axis, platform axis, index errors, mounting) measured by the simulator on the
// four-azimuth plan; `passport estimate --model kinematic` recovers the minimal set within its
// sigmas; and the passport then certifies a plan with a frame stop (45 deg) no session visited:
// K and Wn unbiased, where the same data fitted on an ideal stand are not.
#include <gtest/gtest.h>

#include <cmath>

#include "dtg/app/passport_estimate.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/parameters.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/units.h"
#include "support/test_support.h"
#include "support/tilted_plan.h"

namespace dtg::app {
namespace {

// Arcminute-level sources (the truth below times 4: 100-320 arcsec), as a cheap stand has.
constexpr double kAs = 4 * kArcsecToRad;

KinematicStand TruthStand(const std::vector<StandStop>& source) {
  KinematicStand s;
  s.stand = "K-STAND";
  s.base_level_x_rad = 40 * kAs;
  s.base_level_y_rad = -60 * kAs;
  s.frame_axis_elevation_rad = 30 * kAs;
  s.frame_axis_azimuth_rad = 90 * kAs;
  s.platform_axis_x_rad = 25 * kAs;
  s.platform_nonorthogonality_rad = -70 * kAs;
  // The stops' own index errors average 0 and the unvisited 45 has none: the model's assumption
  // (an unvisited stop has its drive's mean index error) holds exactly here.
  s.frame_index_rad = {{0, 65 * kAs}, {90, -65 * kAs}};
  s.platform_index_rad = {{0, 30 * kAs}, {90, -45 * kAs}, {180, 60 * kAs}, {270, -20 * kAs}};
  s.mounting_rad = {35 * kAs, -25 * kAs, 0.0};
  // In the passport's gauge: mean gamma over the source positions 0 (mz turns every gamma).
  double mean_gamma = 0;
  for (const StandStop& st : source) mean_gamma += s.AnglesAt(st.theta_deg, st.phi_deg)[2];
  s.mounting_rad[2] = -mean_gamma / static_cast<double>(source.size());
  return s;
}

StandPassport AsPassport(const KinematicStand& s) {
  StandPassport p;
  p.model = "kinematic";
  p.stand = s.stand;
  KinematicPassportModel m;
  m.stand = s;
  p.kinematic = m;
  return p;
}

sim::GyroDescription QuietTable2() {
  sim::GyroDescription g =
      sim::ReadGyroDescriptionYaml(std::string(DTG_SOURCE_DIR) + "/data/gyros/table2.yaml");
  // 3 % of the seed's noise, no ADC step, no lock scatter: the stand's errors, not the noise,
  // decide.
  g.noise.noise_current_sigma_mA *= 0.03;
  g.noise.drift_random_walk_deg_h_per_rth = 0.0;
  g.noise.lock_repeatability_arcsec = 0.0;
  g.noise.adc_bits = 0;  // ideal ADC: its step would otherwise set the noise floor
  return g;
}

MeasurementSet Simulate(const TestPlan& plan, const KinematicStand& truth, std::uint64_t seed) {
  sim::NormalSource rng(seed);
  sim::StaticSimulationOptions o;
  o.level = sim::StaticSimulationOptions::Level::kMeans;
  return sim::SimulateStatic(plan, QuietTable2(),
                             PassportAtPositions(AsPassport(truth), StandStopsOf(plan), "truth"),
                             MakeSite(55.75, 0.0), rng, o)
      .measurements;
}

TEST(KinematicPassport, EstimatedOnFourAzimuthsCertifiesAFrameStopItNeverVisited) {
  test::ScratchDir dir;
  const TestPlan four =
      ReadTestPlanYaml(std::string(DTG_SOURCE_DIR) + "/data/plans/four-azimuths.yaml");
  const KinematicStand truth = TruthStand(StandStopsOf(four));
  WriteMeasurementsCsv(dir.File("four.csv"), Simulate(four, truth, 5), "four azimuths");

  PassportEstimateRequest o;
  o.files = {dir.File("four.csv")};
  o.site = MakeSite(55.75, 0.0);
  o.model = "kinematic";
  // The free fit the reduction starts from needs a level prior to converge on four azimuths (the
  // common tilt of each start is otherwise nearly flat); 900 arcsec is far wider than the stand.
  o.fit.level_prior_arcsec = 900.0;
  o.fit.drift_walk_deg_h_rth = 0.0;
  const PassportEstimate e = EstimatePassport(o);
  ASSERT_TRUE(e.passport.kinematic);
  const KinematicPassportModel& m = *e.passport.kinematic;
  const Eigen::VectorXd expected = m.parameterization.ParametersOf(truth);
  for (int i = 0; i < m.parameterization.size(); ++i) {
    const double sigma = std::sqrt(m.covariance_rad2(i, i));
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(std::fabs(m.values_rad[i] - expected[i]), 4.5 * sigma)
        << m.parameterization.names[i] << ": " << m.values_rad[i] / kAs << " +- " << sigma / kAs
        << " arcsec, truth " << expected[i] / kAs;
  }
  EXPECT_LT(e.kinematic->chi2, e.kinematic->dof + 6 * std::sqrt(2.0 * e.kinematic->dof));

  // The tilted plan: its theta = 45 positions come from the model alone.
  const TestPlan tilted = ParseTestPlanYaml(test::kTiltedPlanYaml, "tilted.yaml");
  const MeasurementSet set = Simulate(tilted, truth, 9);
  CalibrationOptions c;
  c.method = Method::kJoint;
  c.joint.fit_wh = true;
  c.drift_walk_deg_h_rth = 0.0;
  const Site site = MakeSite(55.75, 0.0);
  const CalibrationResult with =
      Calibrate(set, PassportAtPositions(e.passport, StandStopsOf(set), "p.json"), site, c);
  // Ignoring the stand: the gate refuses the data (kept here to show the bias as well).
  CalibrationOptions c_ideal = c;
  c_ideal.gate.accept_inconsistent = true;
  const CalibrationResult ideal = Calibrate(set, StandPassport{}, site, c_ideal);
  ASSERT_TRUE(ideal.consistent && with.consistent);
  EXPECT_FALSE(*ideal.consistent);
  EXPECT_TRUE(*with.consistent);
  const sim::GyroDescription g = QuietTable2();
  double worst_with = 0, worst_ideal = 0;
  for (const ParameterInfo& p : kGyroParameterTable) {
    const Estimate& a = with.gyros.at(0).parameters.at(p.name);
    const Estimate& b = ideal.gyros.at(0).parameters.at(p.name);
    ASSERT_TRUE(a.sigma && b.sigma) << p.name;
    const double za = std::fabs(a.value - g.parameters.Value(p)) / *a.sigma;
    const double zb = std::fabs(b.value - g.parameters.Value(p)) / *b.sigma;
    EXPECT_LT(za, 4.5) << p.name << " with the kinematic passport: " << a.value << " +- "
                       << *a.sigma << ", truth " << g.parameters.Value(p);
    worst_with = std::max(worst_with, za);
    worst_ideal = std::max(worst_ideal, zb);
  }
  EXPECT_GT(worst_ideal, 8.0) << "the stand's errors should bias an ideal-stand fit";
  EXPECT_LT(worst_with, 4.5);
}

}  // namespace
}  // namespace dtg::app
