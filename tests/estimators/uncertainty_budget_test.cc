// The covariance and budget lines of a result (dtg/estimators/uncertainty_budget.h) against Monte
// Carlo with the static simulator, an independent generator of each source: white current noise
// per sample, random extra lock angles per visit, the turn-on drift's random walk in time, and a
// stand whose true angles differ from the held passport by draws from the passport's covariance.
// The estimator sees the same stated rows in every trial (sigma_J of the white noise alone, the
// lock column, the walk option, the passport with its covariance), so its weights never change;
// with one source switched on at a time, the scatter of the estimates must match that source's
// line, and with all on the full covariance, off-diagonal correlations included.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <random>

#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/fitted_outputs.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";
const Site kSite = MakeSite(55.75, 150.0);

constexpr double kNoise_mA = 0.01;        // per sample, 100 Hz
constexpr double kLock_arcsec = 30.0;     // per angle per lock
constexpr double kWalk_deg_h_rth = 0.02;  // drift random walk
constexpr double kStand_arcsec = 60.0;    // passport sigma, every angle, independent
constexpr double kTilt_arcsec = 300.0;    // plus a common alpha tilt of start s1's positions

struct Sources {
  bool noise = false, lock = false, drift = false, stand = false;
};

class BudgetMonteCarlo {
 public:
  BudgetMonteCarlo() : plan_(ReadTestPlanYaml(kData + "plans/eight-position.yaml")) {
    gyro_ = sim::ReadGyroDescriptionYaml(kData + "gyros/table2.yaml");
    gyro_.noise.adc_bits = 0;
    // Each start's true w0 the same in every trial: the scatter of the w0 estimates is then their
    // error (a spread of the truth is turn-on repeatability, which history reports).
    gyro_.noise.turn_on_spread_deg_h = 0.0;
    // The walk's covariance takes its time origin at a start's first sample (drift_walk.h): w0 is
    // the drift there. The simulator's truth is w0 at turn-on, so the first sample is taken at
    // turn-on (no settling before it) for the two to be one measurand.
    for (auto& s : plan_.starts) {
      s.positions.front().settle_s = 0.0;
      for (const auto& p : s.positions) labels_.push_back(p.label);
    }
    const int n = 3 * static_cast<int>(labels_.size());
    const double s = kStand_arcsec * kArcsecToRad, t = kTilt_arcsec * kArcsecToRad;
    Eigen::MatrixXd C = s * s * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd tilt = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < 4; ++i) tilt(3 * i) = 1.0;
    C += t * t * tilt * tilt.transpose();
    passport_.stand = "mc";
    for (const std::string& l : labels_) passport_.positions[l] = PassportEntry{};
    passport_.covariance_labels = labels_;
    passport_.covariance_rad2 = C;
    L_ = C.llt().matrixL();
    // The stated sigma_J: the white noise's alone (deterministic given the plan).
    Sources white;
    white.noise = true;
    std::mt19937_64 rng(1);
    stated_sigma_ = Simulate(white, rng).rows;
  }

  CalibrationOptions Options(Method m) const {
    CalibrationOptions o;
    o.method = m;
    o.drift_walk_deg_h_rth = kWalk_deg_h_rth;
    o.gate.accept_inconsistent = true;
    return o;
  }

  // One simulated session with the given sources on, as the estimator is given it.
  MeasurementSet Simulate(const Sources& on, std::mt19937_64& rng) const {
    sim::GyroDescription g = gyro_;
    g.noise.noise_current_sigma_mA = on.noise ? kNoise_mA : 0.0;
    g.noise.lock_repeatability_arcsec = on.lock ? kLock_arcsec : 0.0;
    g.noise.drift_random_walk_deg_h_per_rth = on.drift ? kWalk_deg_h_rth : 0.0;
    StandPassport truth;
    std::normal_distribution<double> n01;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(L_.rows());
    if (on.stand) {
      Eigen::VectorXd z(L_.rows());
      for (int i = 0; i < z.size(); ++i) z(i) = n01(rng);
      e = L_ * z;
    }
    for (size_t i = 0; i < labels_.size(); ++i)
      truth.positions[labels_[i]].angles_rad = {e(3 * i), e(3 * i + 1), e(3 * i + 2)};
    sim::NormalSource normal(rng());
    sim::StaticSimulationOptions so;
    so.level = sim::StaticSimulationOptions::Level::kMeans;
    const sim::StaticSimulation s = sim::SimulateStatic(plan_, g, truth, kSite, normal, so);
    MeasurementSet set = s.measurements;
    for (size_t i = 0; i < set.rows.size(); ++i) {
      set.rows[i].t_start_s = s.truth.visits[i].dwell_start_s;
      set.rows[i].lock_repeatability_arcsec = kLock_arcsec;
      if (!stated_sigma_.empty()) set.rows[i].sigma_J_mA = stated_sigma_[i].sigma_J_mA;
    }
    return set;
  }

  // Sample covariance of the fitted estimates over `trials` sessions.
  Eigen::MatrixXd Scatter(const Sources& on, Method m, int trials, unsigned seed) const {
    std::mt19937_64 rng(seed);
    CalibrationOptions o = Options(m);
    o.analyse_residuals = false;  // values only: the estimate does not depend on it
    o.propagate_passport = false;
    std::vector<std::vector<double>> x;
    for (int t = 0; t < trials; ++t)
      x.push_back(FittedValues(Calibrate(Simulate(on, rng), passport_, kSite, o)));
    const int n = static_cast<int>(x[0].size());
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
    for (const auto& v : x) mean += Eigen::Map<const Eigen::VectorXd>(v.data(), n) / trials;
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    for (const auto& v : x) {
      const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(v.data(), n) - mean;
      C += d * d.transpose() / (trials - 1);
    }
    return C;
  }

  // The stated result on one session with every source on.
  CalibrationResult Stated(Method m) const {
    std::mt19937_64 rng(99);
    return Calibrate(Simulate({true, true, true, true}, rng), passport_, kSite, Options(m));
  }

 private:
  TestPlan plan_;
  sim::GyroDescription gyro_;
  std::vector<std::string> labels_;
  StandPassport passport_;
  Eigen::MatrixXd L_;
  std::vector<MeasurementRow> stated_sigma_;
};

// Every fitted estimate of the first gyro, in covariance order.
std::vector<Estimate*> Estimates(CalibrationResult* r) {
  std::vector<Estimate*> out;
  for (const FittedOutput& f : FittedOutputs(r))
    if (f.gyro == 0) out.push_back(f.estimate);
  return out;
}

TEST(UncertaintyBudget, CovarianceDiagonalIsTheSigmasAndTheLinesAddUpToU) {
  const BudgetMonteCarlo mc;
  for (Method m : {Method::kAnalytic, Method::kJoint}) {
    CalibrationResult r = mc.Stated(m);
    const GyroCalibration& g = r.gyros[0];
    const std::vector<Estimate*> est = Estimates(&r);
    ASSERT_EQ(g.covariance.rows(), static_cast<int>(est.size())) << MethodName(m);
    ASSERT_EQ(g.covariance_labels.size(), est.size());
    EXPECT_EQ(g.covariance_labels.front(), "Kx");
    EXPECT_EQ(g.covariance_labels.back(), "w0y[s2]");
    // The propagation D C D^T + S C S^T reproduces the method's own sigmas: the joint fit's
    // closed form to round-off, the seed's differences to the curvature of their solve.
    const double closure_max = m == Method::kJoint ? 1e-12 : 1e-7;
    ASSERT_TRUE(r.noise.budget.has_value());
    EXPECT_LT(r.noise.budget->closure, closure_max);
    if (m == Method::kJoint) EXPECT_EQ(r.noise.budget->method, "closed form (G^T W G)^-1 G^T W");
    for (size_t i = 0; i < est.size(); ++i) {
      const Estimate& e = *est[i];
      const double u = *e.sigma;
      EXPECT_NEAR(g.covariance(i, i), u * u, 1e-12 * u * u) << g.covariance_labels[i];
      const double sum = std::pow(test::BudgetLine(e.budget, "noise"), 2) +
                         std::pow(test::BudgetLine(e.budget, "lock"), 2) +
                         std::pow(test::BudgetLine(e.budget, "drift"), 2) +
                         std::pow(test::BudgetLine(e.budget, "stand"), 2);
      EXPECT_NEAR(std::sqrt(sum) / u, 1.0, closure_max)
          << MethodName(m) << " " << g.covariance_labels[i];
      for (const char* line : {"noise", "lock", "drift"})
        EXPECT_GT(test::BudgetLine(e.budget, line), 0.0) << g.covariance_labels[i] << " " << line;
      EXPECT_NEAR(std::hypot(test::BudgetLine(e.budget, "measurement"),
                             test::BudgetLine(e.budget, "stand")),
                  u, 1e-12 * u);
    }
    EXPECT_TRUE((g.covariance - g.covariance.transpose()).cwiseAbs().maxCoeff() <=
                1e-15 * g.covariance.cwiseAbs().maxCoeff());
  }
}

// One source at a time: the scatter's standard deviation over its line. 1000 trials: a standard
// deviation's relative standard error is 1/sqrt(2000) = 2.2 %; 10 % is 4.5 of them.
TEST(UncertaintyBudget, EachLineMatchesMonteCarloWithOnlyThatSourceOn) {
  const BudgetMonteCarlo mc;
  CalibrationResult stated = mc.Stated(Method::kAnalytic);
  const std::vector<Estimate*> est = Estimates(&stated);
  const std::vector<std::pair<const char*, Sources>> cases = {
      {"noise", {true, false, false, false}},
      {"lock", {false, true, false, false}},
      {"drift", {false, false, true, false}},
      {"stand", {false, false, false, true}}};
  unsigned seed = 10;
  for (const auto& [line, on] : cases) {
    const Eigen::MatrixXd C = mc.Scatter(on, Method::kAnalytic, 1000, ++seed);
    double lo = 1e9, hi = 0.0;
    for (size_t i = 0; i < est.size(); ++i) {
      const double want = test::BudgetLine(est[i]->budget, line);
      if (want < 1e-9 * *est[i]->sigma) continue;  // a source the estimate does not feel
      const double ratio = std::sqrt(C(i, i)) / want;
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
      EXPECT_NEAR(ratio, 1.0, 0.10) << line << " " << stated.gyros[0].covariance_labels[i];
    }
    std::printf("%-5s line: Monte Carlo sd / stated line over the parameters %.3f .. %.3f\n", line,
                lo, hi);
  }
}

// Every source on: the scatter's covariance against the stated one, correlations included. A
// correlation's standard error is (1 - rho^2) / sqrt(N): 0.032 at N = 1000 (analytic), 0.05 at
// 400 (joint); the tolerance is four of them.
TEST(UncertaintyBudget, CovarianceMatchesMonteCarloScatterWithCorrelations) {
  const BudgetMonteCarlo mc;
  for (const auto& [m, trials] : {std::pair{Method::kAnalytic, 1000}, {Method::kJoint, 400}}) {
    const CalibrationResult stated = mc.Stated(m);
    const Eigen::MatrixXd& S = stated.gyros[0].covariance;
    const Eigen::MatrixXd C = mc.Scatter({true, true, true, true}, m, trials, 7);
    ASSERT_EQ(C.rows(), S.rows());
    const double se_sd = 1.0 / std::sqrt(2.0 * trials);
    int strong = 0;
    for (int i = 0; i < S.rows(); ++i) {
      EXPECT_NEAR(std::sqrt(C(i, i) / S(i, i)), 1.0, 4.5 * se_sd)
          << MethodName(m) << " " << stated.gyros[0].covariance_labels[i];
      for (int j = 0; j < i; ++j) {
        const double rho_s = S(i, j) / std::sqrt(S(i, i) * S(j, j));
        const double rho_c = C(i, j) / std::sqrt(C(i, i) * C(j, j));
        if (std::abs(rho_s) > 0.3) ++strong;
        EXPECT_NEAR(rho_c, rho_s, 4.0 * (1.0 - rho_s * rho_s) / std::sqrt(trials) + 0.01)
            << MethodName(m) << " " << stated.gyros[0].covariance_labels[i] << " x "
            << stated.gyros[0].covariance_labels[j];
      }
    }
    EXPECT_GT(strong, 0) << "the check needs some strongly correlated pairs";
  }
}

}  // namespace
}  // namespace dtg
