// The passport's uncertainty in a gyro result (dtg/estimators/stand_uncertainty.h) against Monte
// Carlo: the stand's true angles differ from the passport's by draws from the passport's own
// covariance; the scatter of the estimates must match the stated stand term. The covariance has
// a large common tilt of the first theta group's positions (absorbed by that start's w0): with
// the full covariance it costs nothing, as the scatter shows, while its diagonal alone would
// charge it.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cstdio>
#include <random>

#include "dtg/estimators/calibrate.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const Site kMoscow = MakeSite(55.75, 150.0);
const std::map<std::string, Eigen::Vector2d> kDrifts = {{"s1", {-1.101, -0.881}},
                                                        {"s2", {-1.105, -0.867}}};

TEST(StandUncertainty, MatchesMonteCarloAndFullCovarianceAbsorbsCommonTilts) {
  const auto plan = test::EightPositionPlan();
  std::vector<std::string> labels;
  for (const auto& p : plan) labels.push_back(p.label);
  const int n = 3 * static_cast<int>(labels.size());
  // 20 arcsec independent on every angle, plus 600 arcsec of common alpha tilt on 1A..1D.
  const double s_ind = 20.0 * kArcsecToRad, s_tilt = 600.0 * kArcsecToRad;
  Eigen::MatrixXd C = s_ind * s_ind * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd tilt = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < 4; ++i) tilt(3 * i) = 1.0;  // alpha of 1A..1D (theta 0, start s1)
  C += s_tilt * s_tilt * tilt * tilt.transpose();
  StandPassport passport;  // the passport: ideal values, with that covariance
  passport.stand = "mc";
  for (const std::string& l : labels) passport.positions[l] = PassportEntry{};
  passport.covariance_labels = labels;
  passport.covariance_rad2 = C;

  const GyroParameters truth = test::Table2Gyro();
  MeasurementSet clean =
      test::SyntheticMeasurements(plan, truth, kDrifts, StandPassport{}, kMoscow);
  for (MeasurementRow& r : clean.rows) r.sigma_J_mA = Eigen::Vector2d(1e-9, 1e-9);
  CalibrationOptions o;
  o.gate.accept_inconsistent = true;
  o.analyse_residuals = false;
  const CalibrationResult stated = Calibrate(clean, passport, kMoscow, o);
  // Diagonal only: what the passport's sigmas alone would say.
  StandPassport diagonal = passport;
  diagonal.covariance_rad2 = C.diagonal().asDiagonal();
  const CalibrationResult diag = Calibrate(clean, diagonal, kMoscow, o);

  const Eigen::MatrixXd L = C.llt().matrixL();
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n01;
  const int trials = 2000;
  std::map<std::string, double> ss;
  o.propagate_passport = false;
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z(i) = n01(rng);
    const Eigen::VectorXd e = L * z;
    StandPassport true_stand;  // the stand really is off by e; the fit holds the ideal passport
    for (size_t i = 0; i < labels.size(); ++i)
      true_stand.positions[labels[i]].angles_rad = {e(3 * i), e(3 * i + 1), e(3 * i + 2)};
    MeasurementSet set = test::SyntheticMeasurements(plan, truth, kDrifts, true_stand, kMoscow);
    for (MeasurementRow& r : set.rows) r.sigma_J_mA = Eigen::Vector2d(1e-9, 1e-9);
    const CalibrationResult c = Calibrate(set, passport, kMoscow, o);
    for (const ParameterInfo& p : kGyroParameterTable) {
      if (!p.seed) continue;
      const double d = c.gyros[0].parameters.at(p.name).value - truth.Value(p);
      ss[p.name] += d * d / trials;
    }
  }
  for (const auto& [name, var] : ss) {
    const Estimate& e = stated.gyros[0].parameters.at(name);
    ASSERT_TRUE(e.budget.stand.has_value()) << name;
    // 2000 trials: a sigma estimate's relative standard error is 1/sqrt(4000) = 1.6 %.
    EXPECT_NEAR(std::sqrt(var) / test::BudgetLine(e.budget, "stand"), 1.0, 0.08) << name;
    EXPECT_NEAR(
        *e.sigma,
        std::hypot(test::BudgetLine(e.budget, "measurement"), test::BudgetLine(e.budget, "stand")),
        1e-15);
  }
  double worst_ratio = 0.0;  // diagonal / full over the gyro parameters
  for (const auto& [name, var] : ss)
    worst_ratio = std::max(
        worst_ratio, test::BudgetLine(diag.gyros[0].parameters.at(name).budget, "stand") /
                         test::BudgetLine(stated.gyros[0].parameters.at(name).budget, "stand"));
  std::printf("diagonal / full stand term, worst gyro parameter: %.1f\n", worst_ratio);
  EXPECT_GT(worst_ratio, 3.0) << "the diagonal should overcharge the gyro parameters";
}

}  // namespace
}  // namespace dtg
