// The joint fit gives the same bits for any JointOptions::num_threads and on every run (issue 24,
// item 8), a second call in the same process included (Ceres orders a group's parameter blocks
// by address, so blocks in separate allocations changed the sums between calls): compared as
// the dtg-calibration/1 JSON text, which carries every value, sigma, the
// passport covariance and the observability report at full precision. Each configuration that
// takes another path through Ceres or the analysis is covered: one block per gyro (DENSE_SCHUR),
// one block per start (SPARSE_SCHUR, the reduced system above 200 parameters), wh fitted, a
// robust loss (Problem::Evaluate instead of the sparse Jacobian), the drift walk's GLS blocks.
#include <gtest/gtest.h>

#include "dtg/calibration_json.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

struct Scenario {
  MeasurementSet set;
  StandPassport priors;
  std::map<std::string, Eigen::Matrix2d> K;
};

// 24 gyros, 10-arcsec tilt priors, sigmas and dwell times on
// every row (so that the walk's GLS blocks apply).
Scenario ManyGyros() {
  const Site site = MakeSite(55.75, 150.0);
  // The seed plan at four azimuths and a start at theta = 45 deg at each (3A..3D), which makes
  // wh observable.
  auto plan = test::AzimuthPlan({0, 90, 180, 270});
  for (int a = 0; a < 4; ++a)
    for (int k = 0; k < 4; ++k)
      plan.push_back(
          {std::string("3") + "ABCD"[k], "t45a" + std::to_string(a), 45.0, 90.0 * k, 90.0 * a});
  std::mt19937_64 rng(24);
  const StandPassport truth =
      test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.05 * kDegToRad, rng);
  Scenario s;
  s.set.source = "synthetic";
  for (int g = 0; g < 24; ++g) {
    GyroParameters p = test::RandomGyro(rng);
    p.wh_deg_h_g2 = 0.02 * g;
    const std::string id = "g" + std::to_string(g);
    MeasurementSet one =
        test::SyntheticMeasurements(plan, p, test::RandomStartDrifts(plan, rng), truth, site, id);
    test::AddCurrentNoise(&one, 3e-4, rng);
    std::map<std::string, int> index_in_start;
    for (MeasurementRow& r : one.rows) {
      r.t_start_s = 30.0 + 100.0 * index_in_start[r.start]++;
      r.duration_s = 60.0;
    }
    test::Append(&s.set, one);
    s.K[id] = p.K();
  }
  s.priors = test::TiltPriorPassport(truth, 10.0 * kArcsecToRad);
  return s;
}

TEST(JointDeterminism, SameBitsForEveryThreadCountAndRun) {
  const Site site = MakeSite(55.75, 150.0);
  const Scenario s = ManyGyros();
  struct Config {
    const char* name;
    bool fit_wh;
    JointLoss loss;
    double walk;
    int max_starts_per_gyro_block;
  };
  for (const Config& c : {Config{"per gyro", false, JointLoss::kNone, 0.0, 32},
                          Config{"per start", false, JointLoss::kNone, 0.0, 0},
                          Config{"fitted wh", true, JointLoss::kNone, 0.0, 32},
                          Config{"huber", false, JointLoss::kHuber, 0.0, 32},
                          Config{"walk", false, JointLoss::kNone, 0.1, 32}}) {
    JointOptions o;
    o.estimate_passport = true;
    o.fit_wh = c.fit_wh;
    o.loss = c.loss;
    o.drift_walk_deg_h_rth = c.walk;
    o.walk_K_deg_h_mA = s.K;
    o.max_starts_per_gyro_block = c.max_starts_per_gyro_block;
    std::string first;
    for (int threads : {1, 2, 3, 2, 1}) {
      o.num_threads = threads;
      const CalibrationResult r = JointCalibration(s.set, s.priors, site, o);
      EXPECT_EQ(r.rank, r.parameter_count) << c.name;
      EXPECT_EQ(r.details.linear_solver,
                c.max_starts_per_gyro_block == 0 ? "SPARSE_SCHUR" : "DENSE_SCHUR")
          << c.name;
      if (c.walk > 0) {
        EXPECT_EQ(r.details.walk_covariance_starts.value_or(0), 24 * 12) << c.name;
      }
      const std::string text = ToJson(r).dump();
      if (first.empty()) {
        first = text;
      } else {
        EXPECT_TRUE(text == first)
            << c.name << ": a run on " << threads << " thread(s) differs from the first (1 thread)";
      }
    }
  }
}

}  // namespace
}  // namespace dtg
