// The drift walk estimated from a session's rows (dtg/estimators/consistency/drift_walk_estimate.h)
// against the static simulator, whose walk is an input (the gyro description's
// drift_random_walk_deg_h_per_rth): the truth is that input, never the estimator's output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/consistency/drift_walk_estimate.h"
#include "dtg/estimators/noise_terms.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";
const Site kSite = MakeSite(55.75, 150.0);
constexpr double kLock_arcsec = 30.0;

// The seed's plan with each start's four positions visited `rounds` times in turn.
TestPlan RepeatedPlan(int rounds) {
  TestPlan seed = ReadTestPlanYaml(kData + "plans/eight-position.yaml");
  TestPlan plan = seed;
  for (PlannedStart& s : plan.starts) {
    const std::vector<PlannedPosition> once = s.positions;
    s.positions.clear();
    for (int r = 0; r < rounds; ++r)
      for (const PlannedPosition& p : once) s.positions.push_back(p);
  }
  return plan;
}

struct Session {
  MeasurementSet rows;
};

// One simulated session as the estimator is given it: sigma_J of the white noise (and ADC)
// alone, as the batch means of the samples would give it, and the lock column.
MeasurementSet Simulate(const TestPlan& plan, const sim::GyroDescription& gyro,
                        std::mt19937_64& rng) {
  sim::NormalSource normal(rng());
  sim::StaticSimulationOptions so;
  so.level = sim::StaticSimulationOptions::Level::kMeans;
  const sim::StaticSimulation s = sim::SimulateStatic(plan, gyro, StandPassport{}, kSite, normal, so);
  MeasurementSet set = s.measurements;
  const double step = gyro.noise.AdcStep_mA();
  const double sigma = gyro.noise.noise_current_sigma_mA;
  for (std::size_t i = 0; i < set.rows.size(); ++i) {
    MeasurementRow& r = set.rows[i];
    r.t_start_s = s.truth.visits[i].dwell_start_s;
    r.lock_repeatability_arcsec = kLock_arcsec;
    const double white = std::sqrt((sigma * sigma + step * step / 12.0) / *r.samples);
    r.sigma_J_mA = Eigen::Vector2d(white, white);
  }
  return set;
}

CalibrationOptions EstimatingOptions(Method m) {
  CalibrationOptions o;
  o.method = m;
  o.drift_walk_source = DriftWalkSource::kEstimated;
  o.gate.accept_inconsistent = true;
  o.propagate_passport = false;
  return o;
}

TEST(DriftWalkEstimate, Explore) {
  sim::GyroDescription gyro = sim::ReadGyroDescriptionYaml(kData + "gyros/table2.yaml");
  gyro.noise.lock_repeatability_arcsec = kLock_arcsec;
  for (int rounds : {1, 6}) {
    const TestPlan plan = RepeatedPlan(rounds);
    const Method m = rounds == 1 ? Method::kAnalytic : Method::kJoint;
    for (double q : {0.0, 0.01, 0.03, 0.1}) {
      gyro.noise.drift_random_walk_deg_h_per_rth = q;
      std::mt19937_64 rng(17);
      double sq = 0, sz = 0, sz2 = 0;
      int shown = 0, below = 0, above = 0, n = 100;
      for (int t = 0; t < n; ++t) {
        const CalibrationResult r = Calibrate(Simulate(plan, gyro, rng), StandPassport{}, kSite,
                                              EstimatingOptions(m));
        const DriftWalkNote& w = *r.noise.drift_walk;
        const DriftWalkEstimateNote& e = *w.estimate;
        sq += e.value_deg_h_rth;
        if (w.source == DriftWalkSource::kEstimated) ++shown;
        if (q <= e.upper95_deg_h_rth) ++below;
        if (q >= e.lower95_deg_h_rth) ++above;
        if (e.u_deg_h_rth) {
          const double z = (e.value_deg_h_rth - q) / *e.u_deg_h_rth;
          sz += z;
          sz2 += z * z;
        }
        if (t < 2) std::printf("  %s\n", FormatDriftWalkNote(w).c_str());
      }
      std::printf("rounds %d q %.3f: mean q^ %.4f, shown %d/%d, q <= upper %d, q >= lower %d, z %.2f %.2f\n", rounds,
                  q, sq / n, shown, n, below, above, sz / n, sz2 / n);
    }
  }
}

}  // namespace
}  // namespace dtg
namespace dtg {
namespace {
TEST(DriftWalkEstimate, Explore2) {
  sim::GyroDescription gyro = sim::ReadGyroDescriptionYaml(kData + "gyros/table2.yaml");
  gyro.noise.lock_repeatability_arcsec = kLock_arcsec;
  for (int rounds : {6, 12}) {
  const TestPlan plan = RepeatedPlan(rounds);
  for (double q : {0.03, 0.1}) {
    gyro.noise.drift_random_walk_deg_h_per_rth = q;
    std::mt19937_64 rng(5);
    const int n = 300;
    std::vector<double> th, u;
    for (int t = 0; t < n; ++t) {
      CalibrationOptions o = EstimatingOptions(Method::kJoint);
      MeasurementSet set = Simulate(plan, gyro, rng);
      CalibrationOptions o0 = o;
      o0.drift_walk_source.reset();
      o0.analyse_residuals = false;
      const CalibrationResult fit = Calibrate(set, StandPassport{}, kSite, o0);
      // rows with the lock term as Calibrate forms them
      std::map<std::string, GyroParameters> g;
      for (const auto& gc : fit.gyros) g[gc.id] = gc.Values();
      const MeasurementSet eff = WithLockTerm(set, g, StandPassport{}, kSite);
      const DriftWalkEstimate e = EstimateDriftWalk(eff, fit, StandPassport{}, kSite);
      th.push_back(e.q2_deg2_h2_per_h);
      u.push_back(e.u_q2_deg2_h2_per_h);
    }
    double m = 0, v = 0, mu = 0, z2 = 0;
    for (int i = 0; i < n; ++i) { m += th[i] / n; mu += u[i] / n; }
    for (int i = 0; i < n; ++i) { v += (th[i] - m) * (th[i] - m) / (n - 1); z2 += std::pow((th[i]-q*q)/u[i],2)/n; }
    std::printf("rounds %d q %.3f: q2 %.3g mean q2^ %.3g sd %.3g mean u %.3g z2 %.2f\n", rounds, q, q * q, m, std::sqrt(v), mu, z2);
  }
  }
}
}  // namespace
}  // namespace dtg
