// The joint fit with the drift's random walk (generalised least squares per start,
// joint/start_gls_residual.h) against Monte Carlo: the walk is simulated here directly (a
// Brownian path on a 1 s grid, averaged over each dwell), not from the covariance formula the
// estimator uses. With the walk in the fit the stated sigmas must cover the scatter (mean z^2
// near 1, chi2/dof near 1); fitted as independent rows, the same data must show the walk (the
// test's power: it can fail).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "dtg/estimators/calibrate.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const Site kMoscow = MakeSite(55.75, 150.0);

struct Coverage {
  std::map<std::string, double> mean_z2;
  double mean_chi2_per_dof = 0.0;
  int gls_starts = 0;
};

// The seed's plan at four base azimuths (8 starts of 4 rows), each start's dwells 60 s long,
// 100 s apart; white current noise sigma_mA; walk q (deg/h per root hour) in rate space.
Coverage RunCoverage(bool walk_in_fit, int trials) {
  std::vector<test::SyntheticPosition> plan;
  for (double az : {0.0, 90.0, 180.0, 270.0})
    for (const auto& p : test::EightPositionPlan(az, "_" + std::to_string(int(az))))
      plan.push_back(p);
  std::map<std::string, Eigen::Vector2d> w0;
  for (const auto& p : plan) w0[p.start] = {-1.1, -0.88};
  const GyroParameters truth = test::Table2Gyro();
  const MeasurementSet clean =
      test::SyntheticMeasurements(plan, truth, w0, StandPassport{}, kMoscow);
  const double sigma_mA = 2e-4, q_deg_h_rth = 0.15, dwell_s = 60.0, spacing_s = 100.0;
  const Eigen::Matrix2d Kinv = truth.K().inverse();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  Coverage out;
  for (int t = 0; t < trials; ++t) {
    MeasurementSet set = clean;
    std::map<std::string, int> index_in_start;
    std::map<std::string, std::vector<Eigen::Vector2d>> path;  // per start: walk at each second
    for (MeasurementRow& r : set.rows) {
      const int k = index_in_start[r.start]++;
      const double a_s = 30.0 + spacing_s * k;
      std::vector<Eigen::Vector2d>& b = path[r.start];
      const int end = static_cast<int>(a_s + dwell_s);
      const double step = q_deg_h_rth / std::sqrt(3600.0);  // deg/h per root second
      while (static_cast<int>(b.size()) <= end)
        b.push_back((b.empty() ? Eigen::Vector2d::Zero() : b.back()) +
                    step * Eigen::Vector2d(n01(rng), n01(rng)));
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (int s = static_cast<int>(a_s); s < end; ++s) mean += 0.5 * (b[s] + b[s + 1]);
      mean /= dwell_s;
      r.J_mA += -Kinv * mean + sigma_mA * Eigen::Vector2d(n01(rng), n01(rng));
      r.sigma_J_mA = Eigen::Vector2d::Constant(sigma_mA);
      r.t_start_s = a_s;
      r.duration_s = dwell_s;
    }
    CalibrationOptions o;
    o.method = Method::kJoint;
    o.drift_walk_deg_h_rth = walk_in_fit ? q_deg_h_rth : 0.0;
    o.gate.accept_inconsistent = true;
    const CalibrationResult c = Calibrate(set, StandPassport{}, kMoscow, o);
    for (const ParameterInfo& p : kGyroParameterTable) {
      if (!p.seed) continue;
      const Estimate& e = c.gyros[0].parameters.at(p.name);
      const double z = (e.value - truth.Value(p)) / *e.sigma;
      out.mean_z2[p.name] += z * z / trials;
    }
    out.mean_chi2_per_dof += *c.chi2 / c.dof / trials;
    if (c.details.walk_covariance_starts) out.gls_starts = *c.details.walk_covariance_starts;
  }
  std::printf("walk %s: chi2/dof %.3f, z^2", walk_in_fit ? "in the fit" : "ignored",
              out.mean_chi2_per_dof);
  for (const auto& [name, z2] : out.mean_z2) std::printf(" %s %.3f", name.c_str(), z2);
  std::printf("\n");
  return out;
}

TEST(JointWalk, SigmasCoverTheScatterOnlyWithTheWalk) {
  const int trials = 300;
  // se of a mean z^2: sqrt(2 / 300) = 0.082; of the mean chi2/dof (dof 40): 0.013.
  const Coverage gls = RunCoverage(true, trials);
  EXPECT_EQ(gls.gls_starts, 8);
  EXPECT_NEAR(gls.mean_chi2_per_dof, 1.0, 0.06);
  for (const auto& [name, z2] : gls.mean_z2) EXPECT_NEAR(z2, 1.0, 0.27) << name;
  const Coverage ols = RunCoverage(false, trials);
  EXPECT_EQ(ols.gls_starts, 0);
  EXPECT_GT(ols.mean_chi2_per_dof, 1.3);
  double worst = 0.0;
  for (const auto& [name, z2] : ols.mean_z2) worst = std::max(worst, z2);
  EXPECT_GT(worst, 1.5);
}

}  // namespace
}  // namespace dtg
