// The drift walk estimated from a session's rows (dtg/estimators/consistency/drift_walk_estimate.h)
// against the static simulator, whose walk is an input (the gyro description's
// drift_random_walk_deg_h_per_rth): the truth is that input, never the estimator's output. Each
// simulated session is given to the estimator as an export gives it: the dwell means, sigma_J of
// the white noise and ADC alone (what the samples' batch means estimate), the stand's lock
// column and the dwell times.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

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

// The seed's plan with each start's four positions visited `rounds` times in turn (rounds 1: the
// seed's plan itself).
TestPlan RepeatedPlan(int rounds) {
  TestPlan plan = ReadTestPlanYaml(kData + "plans/eight-position.yaml");
  for (PlannedStart& s : plan.starts) {
    const std::vector<PlannedPosition> once = s.positions;
    s.positions.clear();
    for (int r = 0; r < rounds; ++r)
      for (const PlannedPosition& p : once) s.positions.push_back(p);
  }
  return plan;
}

sim::GyroDescription Gyro(double walk_deg_h_rth) {
  sim::GyroDescription g = sim::ReadGyroDescriptionYaml(kData + "gyros/table2.yaml");
  g.noise.lock_repeatability_arcsec = kLock_arcsec;
  g.noise.drift_random_walk_deg_h_per_rth = walk_deg_h_rth;
  return g;
}

MeasurementSet Simulate(const TestPlan& plan, const sim::GyroDescription& gyro,
                        std::mt19937_64& rng) {
  sim::NormalSource normal(rng());
  sim::StaticSimulationOptions so;
  so.level = sim::StaticSimulationOptions::Level::kMeans;
  const sim::StaticSimulation s =
      sim::SimulateStatic(plan, gyro, StandPassport{}, kSite, normal, so);
  MeasurementSet set = s.measurements;
  const double step = gyro.noise.AdcStep_mA(), sigma = gyro.noise.noise_current_sigma_mA;
  for (std::size_t i = 0; i < set.rows.size(); ++i) {
    MeasurementRow& r = set.rows[i];
    r.t_start_s = s.truth.visits[i].dwell_start_s;
    r.lock_repeatability_arcsec = kLock_arcsec;
    const double white = std::sqrt((sigma * sigma + step * step / 12.0) / *r.samples);
    r.sigma_J_mA = Eigen::Vector2d(white, white);
  }
  return set;
}

// The estimate as Calibrate makes it: the fit without a walk, the rows with its lock term.
DriftWalkEstimate EstimateFrom(const MeasurementSet& set, Method method) {
  CalibrationOptions o;
  o.method = method;
  o.analyse_residuals = false;
  o.propagate_passport = false;
  const CalibrationResult fit = Calibrate(set, StandPassport{}, kSite, o);
  std::map<std::string, GyroParameters> gyros;
  for (const GyroCalibration& g : fit.gyros) gyros[g.id] = g.Values();
  return EstimateDriftWalk(WithLockTerm(set, gyros, StandPassport{}, kSite), fit, StandPassport{},
                           kSite);
}

struct Summary {
  int sessions = 0, shown = 0, upper_covers = 0, lower_covers = 0;
  double mean_q2 = 0.0, sd_q2 = 0.0, mean_u_q2 = 0.0, mean_u_q2_at_zero = 0.0;
};

Summary RunSessions(const TestPlan& plan, Method method, double q, int sessions, unsigned seed) {
  std::mt19937_64 rng(seed);
  const sim::GyroDescription gyro = Gyro(q);
  Summary s;
  s.sessions = sessions;
  std::vector<double> q2;
  for (int t = 0; t < sessions; ++t) {
    const DriftWalkEstimate e = EstimateFrom(Simulate(plan, gyro, rng), method);
    EXPECT_TRUE(e.not_estimated.empty()) << e.not_estimated;
    q2.push_back(e.q2_deg2_h2_per_h);
    s.mean_q2 += e.q2_deg2_h2_per_h / sessions;
    s.mean_u_q2 += e.u_q2_deg2_h2_per_h / sessions;
    s.mean_u_q2_at_zero += e.u_q2_at_zero_deg2_h2_per_h / sessions;
    s.shown += e.Shows();
    s.upper_covers += q <= e.upper95_deg_h_rth;
    s.lower_covers += q >= e.lower95_deg_h_rth;
  }
  for (double v : q2) s.sd_q2 += (v - s.mean_q2) * (v - s.mean_q2) / (sessions - 1);
  s.sd_q2 = std::sqrt(s.sd_q2);
  std::printf(
      "q %.3f: mean q2 %.3g (truth %.3g), sd %.3g, mean u %.3g, u at 0 %.3g; shown %d, upper "
      "covers %d, lower covers %d of %d\n",
      q, s.mean_q2, q * q, s.sd_q2, s.mean_u_q2, s.mean_u_q2_at_zero, s.shown, s.upper_covers,
      s.lower_covers, sessions);
  return s;
}

// The likelihood over the eigen-decomposition is the Gaussian density of the contrasts itself.
TEST(DriftWalkEstimate, LikelihoodIsTheContrastsGaussianDensity) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  const int m = 6;
  Eigen::MatrixXd X(m, m), Y(m, 2);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) X(i, j) = n01(rng);
    for (int j = 0; j < 2; ++j) Y(i, j) = n01(rng);
  }
  const Eigen::MatrixXd A = X * X.transpose() + Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd B = Y * Y.transpose();  // rank 2, as a walk seen by few contrasts
  Eigen::VectorXd z(m);
  for (int i = 0; i < m; ++i) z(i) = n01(rng);
  // The estimator's form: A = L L^T, L^-1 B L^-T = U diag(lambda) U^T, w = U^T L^-1 z.
  const Eigen::MatrixXd L = A.llt().matrixL();
  const Eigen::MatrixXd Li = L.inverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Li * B * Li.transpose());
  WalkLikelihood l;
  const Eigen::VectorXd w = es.eigenvectors().transpose() * (Li * z);
  for (int k = 0; k < m; ++k) {
    l.lambda.push_back(std::max(0.0, es.eigenvalues()(k)));
    l.w.push_back(w(k));
  }
  auto direct = [&](double q2) {
    const Eigen::MatrixXd V = A + q2 * B;
    const Eigen::LLT<Eigen::MatrixXd> c(V);
    const double logdet = 2.0 * c.matrixLLT().diagonal().array().log().sum();
    return -0.5 * (logdet + z.dot(c.solve(z)));
  };
  const double at0 = direct(0.0) - l.LogLikelihood(0.0);  // the constant log det A
  for (double q2 : {0.0, 0.3, 2.0, 17.0}) {
    EXPECT_NEAR(l.LogLikelihood(q2) + at0, direct(q2), 1e-10) << q2;
    const double h = 1e-6 * (1.0 + q2);
    EXPECT_NEAR(l.Score(q2), (l.LogLikelihood(q2 + h) - l.LogLikelihood(q2 - h)) / (2 * h), 1e-6)
        << q2;
    // Fisher information: 1/2 tr((V^-1 B)^2).
    const Eigen::MatrixXd VB = (A + q2 * B).llt().solve(B);
    EXPECT_NEAR(l.Information(q2), 0.5 * (VB * VB).trace(), 1e-10 * (1.0 + l.Information(q2)));
  }
}

// Long starts (each start's four positions six times over, 48 rows, 84 residual contrasts): the
// walk is identifiable. For every walk in the simulator's input, 0 included, the estimates of q^2
// average to the truth, scatter as their stated uncertainty says, and the one-sided 95 % bounds
// hold the truth about 95 % of the time; a gyro without a walk is said to show one at about the
// 5 % the test allows.
TEST(DriftWalkEstimate, RecoversTheSimulatorsWalkOnLongStarts) {
  const TestPlan plan = RepeatedPlan(6);
  const int n = 150;
  for (double q : {0.0, 0.01, 0.03, 0.1}) {
    const Summary s = RunSessions(plan, Method::kJoint, q, n, 11);
    const double se = s.sd_q2 / std::sqrt(static_cast<double>(n));
    // Binomial at 0.95 over 150 sessions: sd 1.8 %, so 88 % is 4 sd below.
    EXPECT_GE(s.upper_covers, 0.88 * n) << q;
    EXPECT_GE(s.lower_covers, 0.88 * n) << q;
    if (q == 0.0) {
      EXPECT_LE(s.shown, 0.10 * n);  // nominal 5 %
      continue;
    }
    if (q >= 0.03) {
      // Identified: q^2 is never held at 0 here, so its mean is unbiased, and its scatter is the
      // stated uncertainty.
      EXPECT_NEAR(s.mean_q2, q * q, 3.0 * se) << q;
      EXPECT_GT(s.sd_q2 / s.mean_u_q2, 0.8) << q;
      EXPECT_LT(s.sd_q2 / s.mean_u_q2, 1.25) << q;
      EXPECT_GE(s.shown, 0.95 * n) << q;
    }
  }
}

// The seed's 8-position plan with the shipped gyro (0.01 deg/h/rt(h)): 4 residual contrasts, in
// which the walk is about 1 % of the variance. The plan cannot tell the walk from none: the
// uncertainty of q^2 at 0 is tens of times q^2 itself, the data say they show a walk no more
// often than for a gyro without one, and the upper bound still holds the truth.
TEST(DriftWalkEstimate, TheSeedPlanCannotTellTheShippedGyrosWalk) {
  const double q = Gyro(0.01).noise.drift_random_walk_deg_h_per_rth;
  const int n = 300;
  const Summary s = RunSessions(RepeatedPlan(1), Method::kAnalytic, q, n, 5);
  EXPECT_GT(s.mean_u_q2_at_zero, 20.0 * q * q);
  EXPECT_LE(s.shown, 0.10 * n);
  EXPECT_GE(s.upper_covers, 0.90 * n);
}

// Through Calibrate: an estimate the data support is the walk the fit and its budget use, with
// its degrees of freedom in the parameters'; one they do not is none, and the budget has no walk.
TEST(DriftWalkEstimate, CalibrateAppliesOnlyAWalkTheDataShow) {
  CalibrationOptions o;
  o.method = Method::kJoint;
  o.drift_walk_source = DriftWalkSource::kEstimated;
  o.drift_walk_deg_h_rth = 0.5;  // not used when estimating
  o.propagate_passport = false;
  std::mt19937_64 rng(2);
  {
    const MeasurementSet set = Simulate(RepeatedPlan(6), Gyro(0.1), rng);
    const CalibrationResult r = Calibrate(set, StandPassport{}, kSite, o);
    ASSERT_TRUE(r.noise.drift_walk);
    const DriftWalkNote& w = *r.noise.drift_walk;
    EXPECT_EQ(w.source, DriftWalkSource::kEstimated);
    ASSERT_TRUE(w.estimate);
    EXPECT_EQ(w.value_deg_h_rth, w.estimate->value_deg_h_rth);
    EXPECT_LT(w.estimate->lower95_deg_h_rth, 0.1);
    EXPECT_GT(w.estimate->upper95_deg_h_rth, 0.1);
    EXPECT_EQ(r.noise.drift_walk_deg_h_rth.value_or(0.0), w.value_deg_h_rth);  // the gate's
    const Estimate& kx = *r.gyros.front().parameters.Find("Kx");
    ASSERT_TRUE(kx.budget.drift && kx.dof);
    EXPECT_GT(*kx.budget.drift, 0.0);
    // Welch-Satterthwaite: no more than the walk line alone allows.
    EXPECT_LE(*kx.dof, w.estimate->dof * std::pow(*kx.sigma / *kx.budget.drift, 4) * (1 + 1e-9));
  }
  {
    const MeasurementSet set = Simulate(RepeatedPlan(6), Gyro(0.0), rng);
    const CalibrationResult r = Calibrate(set, StandPassport{}, kSite, o);
    const DriftWalkNote& w = *r.noise.drift_walk;
    if (w.source == DriftWalkSource::kNone) {
      EXPECT_EQ(w.value_deg_h_rth, 0.0);
      EXPECT_FALSE(r.noise.drift_walk_deg_h_rth);
      EXPECT_EQ(r.gyros.front().parameters.Find("Kx")->budget.drift.value_or(0.0), 0.0);
      EXPECT_GE(w.estimate->p_value, kWalkSignificance);
    }
  }
  // Rows without dwell times: none, and why.
  MeasurementSet set = Simulate(RepeatedPlan(1), Gyro(0.01), rng);
  for (MeasurementRow& row : set.rows) row.t_start_s.reset();
  o.method = Method::kAnalytic;
  const CalibrationResult r = Calibrate(set, StandPassport{}, kSite, o);
  EXPECT_EQ(r.noise.drift_walk->source, DriftWalkSource::kNone);
  EXPECT_NE(r.noise.drift_walk->note.find("dwell times"), std::string::npos);
}

}  // namespace
}  // namespace dtg
