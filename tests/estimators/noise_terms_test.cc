// The lock term inferred by the estimators (dtg/estimators/noise_terms.h) against the static
// simulator's exact sigma, an independent computation: the simulator knows the true gyro and
// adds diag(G G^T) s_lock^2 to each mean's variance itself. Given rows whose sigma_J lacks that
// term and a lock_repeatability_arcsec column instead, Calibrate must come back with the sigmas
// it gives when the rows carry the exact total.
#include <gtest/gtest.h>

#include "dtg/current_model.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/noise_terms.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/units.h"

namespace dtg {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

TEST(NoiseTerms, EstimatorsAddTheLockTermTheSimulatorPutIn) {
  const Site site = MakeSite(55.75, 0.0);
  const TestPlan plan = ReadTestPlanYaml(kData + "plans/four-azimuths.yaml");
  const sim::GyroDescription gyro = sim::ReadGyroDescriptionYaml(kData + "gyros/table2.yaml");
  ASSERT_GT(gyro.noise.lock_repeatability_arcsec, 0.0);
  sim::NormalSource rng(3);
  sim::StaticSimulationOptions so;
  so.level = sim::StaticSimulationOptions::Level::kMeans;
  const MeasurementSet exact =
      sim::SimulateStatic(plan, gyro, StandPassport{}, site, rng, so).measurements;
  // The same rows as an export writes them: sigma_J without the lock term, the lock column.
  MeasurementSet exported = exact;
  const double lock_rad = gyro.noise.lock_repeatability_arcsec * kArcsecToRad;
  for (MeasurementRow& r : exported.rows) {
    const Eigen::Vector2d lock_var =
        LockRepeatabilityVariance_mA2(gyro.parameters,
                                      SetPosition(r.theta_deg * kDegToRad, r.phi_deg * kDegToRad) *
                                          R3(r.base_azimuth_deg * kDegToRad),
                                      {0.0, 0.0, 0.0}, site.EarthRate_g_deg_h(), lock_rad);
    ASSERT_GT(lock_var.minCoeff(), 0.0);
    r.sigma_J_mA = (r.sigma_J_mA->cwiseAbs2() - lock_var).cwiseSqrt();
    r.lock_repeatability_arcsec = gyro.noise.lock_repeatability_arcsec;
  }
  ASSERT_TRUE(HasLockTerm(exported));
  ASSERT_FALSE(HasLockTerm(exact));
  for (Method m : {Method::kAnalytic, Method::kJoint}) {
    CalibrationOptions o;
    o.method = m;
    const CalibrationResult want = Calibrate(exact, StandPassport{}, site, o);
    const CalibrationResult got = Calibrate(exported, StandPassport{}, site, o);
    CalibrationOptions no_term = o;
    no_term.noise_term_passes = 0;  // the batch sigmas alone: too small
    const CalibrationResult low = Calibrate(exported, StandPassport{}, site, no_term);
    for (const ParameterInfo& p : kGyroParameterTable) {
      if (!p.seed) continue;
      const double s_want = *want.gyros[0].parameters.at(p.name).sigma;
      EXPECT_NEAR(*got.gyros[0].parameters.at(p.name).sigma, s_want, 1e-3 * s_want)
          << MethodName(m) << " " << p.name;
      EXPECT_NEAR(got.gyros[0].parameters.at(p.name).value,
                  want.gyros[0].parameters.at(p.name).value, 1e-3 * s_want);
      EXPECT_LT(*low.gyros[0].parameters.at(p.name).sigma, s_want) << p.name;
    }
    EXPECT_NEAR(*got.chi2, *want.chi2, 1e-3 * *want.chi2) << MethodName(m);
  }
}

}  // namespace
}  // namespace dtg
