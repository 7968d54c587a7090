// The seed's analytic and iterative solutions against exact synthetic currents, the seed's
// turned-base experiment, the convergence criterion of the iteration and first-order sigmas.
#include <gtest/gtest.h>

#include <random>

#include "dtg/error.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/study/worst_pattern.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using test::EightPositionPlan;
using test::SyntheticMeasurements;

const Site kMoscow = MakeSite(55.75, 150.0);

std::map<std::string, Eigen::Vector2d> Table2Drifts() {
  return {{"s1", {-1.101, -0.881}}, {"s2", {-1.105, -0.867}}};
}

double RelErr(double est, double truth) {
  return std::fabs(est - truth) / std::max(std::fabs(truth), 1.0);
}

void ExpectRecovers(const SeedSolution& s, const GyroParameters& g,
                    const std::map<std::string, Eigen::Vector2d>& w0, const EightPositionProblem& p,
                    double tol, const std::string& what) {
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(RelErr(s.K_deg_h_mA(i), g.K()(i)), tol) << what << " K(" << i << ")";
    EXPECT_LT(RelErr(s.Wn_deg_h_g(i), g.Wn()(i)), tol) << what << " Wn(" << i << ")";
  }
  for (size_t k = 0; k < p.starts.size(); ++k)
    for (int c = 0; c < 2; ++c)
      EXPECT_LT(RelErr(s.w0_deg_h[k](c), w0.at(p.starts[k])(c)), tol) << what << " w0";
}

TEST(Analytic, IdealStandTable2GyroExact) {
  const auto plan = EightPositionPlan();
  const MeasurementSet set =
      SyntheticMeasurements(plan, test::Table2Gyro(), Table2Drifts(), StandPassport{}, kMoscow);
  const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
  ExpectRecovers(SolveAnalytic(p), test::Table2Gyro(), Table2Drifts(), p, 1e-12, "ideal");
}

// Random gyro, random misalignment up to 10 deg on every angle, known passport: exact recovery.
TEST(Analytic, RandomMisalignmentWithPassportRecoversEveryParameter) {
  std::mt19937_64 rng(20261213);
  const auto plan = EightPositionPlan();
  std::uniform_real_distribution<double> drift(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const GyroParameters g = test::RandomGyro(rng);
    const StandPassport passport = test::RandomPassport(plan, 10.0, rng);
    const std::map<std::string, Eigen::Vector2d> w0 = {{"s1", {drift(rng), drift(rng)}},
                                                       {"s2", {drift(rng), drift(rng)}}};
    const MeasurementSet set = SyntheticMeasurements(plan, g, w0, passport, kMoscow);
    const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", passport, kMoscow);
    ExpectRecovers(SolveAnalytic(p), g, w0, p, 1e-9, "trial " + std::to_string(trial));
  }
}

// The iterative method agrees wherever rho(T) < 1 and reports divergence where rho(T) > 1.
TEST(Iterative, AgreesWhereConvergentAndReportsDivergence) {
  std::mt19937_64 rng(7);
  const auto plan = EightPositionPlan();
  IterativeOptions opt;
  int converged = 0, diverged = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const GyroParameters g = test::RandomGyro(rng);
    const double max_deg = trial < 150 ? 10.0 : 25.0;  // push some cases beyond the region
    const StandPassport passport = test::RandomPassport(plan, max_deg, rng);
    const std::map<std::string, Eigen::Vector2d> w0 = {{"s1", {0.3, -0.2}}, {"s2", {-0.1, 0.5}}};
    const MeasurementSet set = SyntheticMeasurements(plan, g, w0, passport, kMoscow);
    const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", passport, kMoscow);
    const SeedSolution s = SolveIterative(p, opt);
    if (s.spectral_radius < 0.9) {
      ASSERT_TRUE(s.converged) << "rho " << s.spectral_radius;
      ExpectRecovers(s, g, w0, p, 1e-9, "trial " + std::to_string(trial));
      ++converged;
    } else if (s.spectral_radius > 1.0) {
      EXPECT_FALSE(s.converged) << "rho " << s.spectral_radius;
      ++diverged;
    }
  }
  EXPECT_GT(converged, 100);
  EXPECT_GT(diverged, 0) << "the 25-deg cases should include divergent ones";
}

// docs/physics.md section 10 says: worst sign pattern +-eps on every angle gives rho(T) = 0.30 at 5
// deg, 1.18 at 10 deg, 17 at 15 deg. A hill climb over the 2^24 sign patterns finds worse ones: an
// independent numpy implementation of docs/physics.md (30 random restarts, single-flip ascent)
// gives a maximum of 0.3569 at 5 deg, and that pattern gives 1.5426 at 10 deg and 24.39 at 15 deg.
// So docs/physics.md's figures are not the worst case (our note on issue 2 says so); the conclusion
// stands: the iteration can diverge below the seed's 15 deg claim for an adversarial pattern.
TEST(Iterative, SpectralRadiusOfWorstSignPattern) {
  const auto plan = EightPositionPlan();
  const GyroParameters g = test::Table2Gyro();
  std::vector<study::LabelledPosition> positions;
  for (const auto& p : plan) positions.push_back({p.label, p.start, p.theta_deg, p.phi_deg});
  const auto signs = study::WorstSignPattern(positions, g, kMoscow, 5.0);
  auto rho_for = [&](double eps_deg, bool all_plus) {
    StandPassport passport;
    for (const auto& pos : plan)
      for (int k = 0; k < 3; ++k)
        passport.positions[pos.label].angles_rad[k] =
            (all_plus ? 1 : signs.at(pos.label)[k]) * eps_deg * kDegToRad;
    const MeasurementSet set = SyntheticMeasurements(plan, g, Table2Drifts(), passport, kMoscow);
    return IterationSpectralRadius(BuildEightPositionProblem(set, "gyro", passport, kMoscow));
  };
  EXPECT_NEAR(rho_for(5.0, false), 0.3569, 0.002);
  EXPECT_NEAR(rho_for(10.0, false), 1.5426, 0.01);
  EXPECT_NEAR(rho_for(15.0, false), 24.39, 0.2);
  // Every pattern that is the same on all positions leaves the group-1 load factor differences
  // zero (N_1 = 0): rho = 0, the iteration is exact after one step.
  EXPECT_LT(rho_for(15.0, true), 1e-9);
}

// For random (not adversarial) misalignment the iteration converges far beyond 15 deg
// (docs/physics.md section 10): at 15 deg uniform on every angle, most cases converge.
TEST(Iterative, RandomMisalignmentConvergesBeyondFifteenDegrees) {
  std::mt19937_64 rng(11);
  const auto plan = EightPositionPlan();
  int converged = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const StandPassport passport = test::RandomPassport(plan, 15.0, rng);
    const MeasurementSet set =
        SyntheticMeasurements(plan, test::Table2Gyro(), Table2Drifts(), passport, kMoscow);
    const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", passport, kMoscow);
    if (SolveIterative(p, IterativeOptions{}).converged) ++converged;
  }
  EXPECT_GT(converged, trials * 9 / 10);
}

// The seed's turned-base experiment (Tables 3-5): a base turned 10.75 deg biases K when the
// stand is assumed ideal; the passport of Table 3 removes the bias.
TEST(Analytic, TurnedBaseBiasRemovedByTable3Passport) {
  const auto plan = EightPositionPlan(10.75);
  const GyroParameters g = test::Table2Gyro();
  const MeasurementSet set =
      SyntheticMeasurements(plan, g, Table2Drifts(), StandPassport{}, kMoscow);
  // The file says base azimuth 10.75 deg; the operator who does not know it writes 0.
  MeasurementSet unknown = set;
  for (MeasurementRow& r : unknown.rows) r.base_azimuth_deg = 0.0;
  const SeedSolution ideal =
      SolveAnalytic(BuildEightPositionProblem(unknown, "gyro", StandPassport{}, kMoscow));
  const double bias_Kx = std::fabs(ideal.K_deg_h_mA(0, 0) - 74.932) / 74.932;
  EXPECT_GT(bias_Kx, 0.005) << "ignoring a 10.75 deg turn must bias Kx";
  // Table 3 as a passport.
  StandPassport t3;
  const double a = 10.75 * kDegToRad;
  const std::map<std::string, std::array<double, 3>> table3 = {
      {"1A", {0, 0, a}}, {"1B", {0, 0, a}}, {"1C", {0, 0, a}},  {"1D", {0, 0, a}},
      {"2A", {0, a, 0}}, {"2B", {a, 0, 0}}, {"2C", {0, -a, 0}}, {"2D", {-a, 0, 0}}};
  for (const auto& [label, abg] : table3) t3.positions[label].angles_rad = abg;
  const EightPositionProblem p = BuildEightPositionProblem(unknown, "gyro", t3, kMoscow);
  // E = A R3(psi) A^T reproduces the turned base exactly (docs/physics.md section 14).
  ExpectRecovers(SolveAnalytic(p), g, Table2Drifts(), p, 1e-12, "table 3 passport");
}

// First-order sigmas against finite differences of the solve and against Monte Carlo.
TEST(Analytic, SigmasMatchMonteCarloScatter) {
  const auto plan = EightPositionPlan();
  const GyroParameters g = test::Table2Gyro();
  MeasurementSet clean = SyntheticMeasurements(plan, g, Table2Drifts(), StandPassport{}, kMoscow);
  const double sigma_mA = 2e-4;
  for (MeasurementRow& r : clean.rows) r.sigma_J_mA = Eigen::Vector2d(sigma_mA, 1.5 * sigma_mA);
  std::vector<EightPositionProblem> one = {
      BuildEightPositionProblem(clean, "gyro", StandPassport{}, kMoscow)};
  const CalibrationResult predicted = AnalyticCalibration(one);
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n01;
  const int trials = 4000;
  std::map<std::string, double> sum_sq;
  for (int t = 0; t < trials; ++t) {
    MeasurementSet noisy = clean;
    for (MeasurementRow& r : noisy.rows) {
      r.J_mA(0) += sigma_mA * n01(rng);
      r.J_mA(1) += 1.5 * sigma_mA * n01(rng);
    }
    const CalibrationResult c =
        AnalyticCalibration({BuildEightPositionProblem(noisy, "gyro", StandPassport{}, kMoscow)});
    for (const char* name : {"Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"}) {
      const double d =
          c.gyros[0].parameters.at(name).value - predicted.gyros[0].parameters.at(name).value;
      sum_sq[name] += d * d;
    }
  }
  for (const auto& [name, ss] : sum_sq) {
    const double mc_sigma = std::sqrt(ss / trials);
    const double sigma = *predicted.gyros[0].parameters.at(name).sigma;
    // 4000 trials: the relative standard error of a sigma estimate is 1/sqrt(2*4000) = 1.1%.
    EXPECT_NEAR(mc_sigma / sigma, 1.0, 0.05) << name;
  }
}

TEST(Analytic, ResidualAndDofOfTheRedundantEquations) {
  const auto plan = EightPositionPlan();
  MeasurementSet set =
      SyntheticMeasurements(plan, test::Table2Gyro(), Table2Drifts(), StandPassport{}, kMoscow);
  const CalibrationResult clean =
      AnalyticCalibration({BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow)});
  EXPECT_EQ(clean.dof, 4);  // 16 equations, 8 + 2 x 2 unknowns
  EXPECT_LT(clean.residual_rms_deg_h, 1e-12);
  // A disturbance of +d on J(1A) and J(1C) (both x) cannot be explained: it shows as a residual.
  set.rows[0].J_mA(0) += 0.001;
  set.rows[2].J_mA(0) += 0.001;
  const CalibrationResult disturbed =
      AnalyticCalibration({BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow)});
  // The sum d(1A)+d(1C) is not removed by the difference; with w0 the mean, residual
  // magnitudes are Kx d / 2 at the four positions of start s1 (x and, through Kyx, y).
  EXPECT_GT(disturbed.residual_rms_deg_h, 0.01);
}

TEST(Structure, MissingOppositePositionIsUnanswerableAndNamed) {
  const auto plan = EightPositionPlan();
  MeasurementSet set =
      SyntheticMeasurements(plan, test::Table2Gyro(), Table2Drifts(), StandPassport{}, kMoscow);
  set.rows.erase(set.rows.begin() + 6);  // 2C
  try {
    BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
    EXPECT_NE(std::string(e.what()).find("2A"), std::string::npos) << e.what();
  }
}

TEST(Structure, PairsSplitAcrossStartsAreNotPairs) {
  auto plan = EightPositionPlan();
  plan[2].start = "s3";  // 1C in another start: 1A - 1C no longer removes w0
  const MeasurementSet set =
      SyntheticMeasurements(plan, test::Table2Gyro(), Table2Drifts(), StandPassport{}, kMoscow);
  EXPECT_THROW(BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow), Error);
}

// An observation is the visit of its rows (start, label, angles, base azimuth), dwelling their
// total duration; a measurements file records no settle time.
TEST(Structure, ObservationIsTheVisitOfItsRows) {
  MeasurementSet set = SyntheticMeasurements(EightPositionPlan(90.0), test::Table2Gyro(),
                                             Table2Drifts(), StandPassport{}, kMoscow);
  const EightPositionProblem bare =
      BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
  EXPECT_EQ(bare.observations[0].dwell_s, 0.0);  // no duration column
  for (MeasurementRow& r : set.rows) r.duration_s = 60.0;
  set.rows.push_back(set.rows[0]);  // 1A again in s1, for 30 s
  set.rows.back().duration_s = 30.0;
  const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
  ASSERT_EQ(p.observations.size(), 8u);
  const PositionObservation& o = p.observations[0];
  EXPECT_EQ(o.start_id, "s1");
  EXPECT_EQ(o.label, "1A");
  EXPECT_EQ(o.theta_deg, 0.0);
  EXPECT_EQ(o.phi_deg, 0.0);
  EXPECT_EQ(o.base_azimuth_deg, 90.0);
  EXPECT_EQ(o.rows, 2);
  EXPECT_EQ(o.dwell_s, 90.0);
  // Its rows: the first of the set and the one appended.
  ASSERT_EQ(p.set_rows_begin.size(), 9u);
  ASSERT_EQ(p.set_rows_begin[1] - p.set_rows_begin[0], 2);
  EXPECT_EQ(p.set_rows[0], 0);
  EXPECT_EQ(p.set_rows[1], static_cast<int>(set.rows.size()) - 1);
  EXPECT_EQ(p.set_rows_begin.back(), static_cast<int>(set.rows.size()));
  EXPECT_EQ(p.observations[1].dwell_s, 60.0);
}

TEST(Structure, CollinearDifferencesAreSingularAndNamed) {
  // Group 1 at phi 0/180 twice (labels differ) gives two parallel differences.
  std::vector<test::SyntheticPosition> plan = EightPositionPlan();
  plan[1] = {"1B", "s1", 0.0, 0.0};
  plan[3] = {"1D", "s1", 0.0, 180.0};
  const MeasurementSet set =
      SyntheticMeasurements(plan, test::Table2Gyro(), Table2Drifts(), StandPassport{}, kMoscow);
  const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
  try {
    SolveAnalytic(p);
    FAIL() << "expected singular";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
    EXPECT_NE(std::string(e.what()).find("1B"), std::string::npos) << e.what();
  }
}

// A file of many starts with one row each (no opposite pairs anywhere) is refused at once, and
// its message names the first ten unpaired positions and counts the rest instead of listing
// every row.
TEST(Structure, ManyUnpairedStartsAreNamedBoundedly) {
  std::vector<test::SyntheticPosition> plan;
  std::map<std::string, Eigen::Vector2d> w0;
  for (int run = 0; run < 250; ++run)
    for (test::SyntheticPosition p : EightPositionPlan()) {
      p.start = p.label + "_" + std::to_string(run);
      w0[p.start] = {-1.1, -0.9};
      plan.push_back(p);
    }
  const MeasurementSet set =
      SyntheticMeasurements(plan, test::Table2Gyro(), w0, StandPassport{}, kMoscow);
  ASSERT_EQ(set.rows.size(), 2000u);
  try {
    BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
    FAIL() << "expected seed.structure";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "seed.structure");
    const std::string what = e.what();
    std::size_t listed = 0;
    for (std::size_t at = what.find("unpaired: "); at != std::string::npos;
         at = what.find("unpaired: ", at + 1))
      ++listed;
    EXPECT_EQ(listed, 10u) << what;
    EXPECT_NE(what.find("... and 1990 more unpaired"), std::string::npos) << what;
  }
}

// Fifty runs of the seed's plan at fifty base azimuths, all in one start of each theta group: every
// position finds its opposite at its own azimuth inside the long start, and the answer is exact.
TEST(Analytic, FiftyAzimuthsInOneStartPairAndRecover) {
  std::vector<test::SyntheticPosition> plan;
  for (int k = 0; k < 50; ++k)
    for (const test::SyntheticPosition& p : EightPositionPlan(7.2 * k)) plan.push_back(p);
  const GyroParameters g = test::Table2Gyro();
  const MeasurementSet set =
      SyntheticMeasurements(plan, g, Table2Drifts(), StandPassport{}, kMoscow);
  const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
  ASSERT_EQ(p.observations.size(), 400u);
  EXPECT_EQ(p.pairs[0].size(), 100u);
  EXPECT_EQ(p.pairs[1].size(), 100u);
  for (int g_ = 0; g_ < 2; ++g_)
    for (const OppositePair& pr : p.pairs[g_])
      EXPECT_EQ(p.observations[pr.a].base_azimuth_deg, p.observations[pr.c].base_azimuth_deg);
  ExpectRecovers(SolveAnalytic(p), g, Table2Drifts(), p, 1e-10, "one long start");
}

// Repeated rows of one (start, position) are averaged; more runs are solved in least squares.
TEST(Analytic, RepeatedRowsAndSeveralRunsStillExact) {
  std::vector<test::SyntheticPosition> plan = EightPositionPlan();
  for (const auto& p : EightPositionPlan(0.0, "_run2")) plan.push_back(p);
  for (const auto& p : EightPositionPlan(90.0, "_az90")) plan.push_back(p);
  const GyroParameters g = test::Table2Gyro();
  std::map<std::string, Eigen::Vector2d> w0 = Table2Drifts();
  w0["s1_run2"] = {0.1, 0.2};
  w0["s2_run2"] = {-0.3, 0.4};
  w0["s1_az90"] = {0.5, -0.6};
  w0["s2_az90"] = {0.7, 0.8};
  MeasurementSet set = SyntheticMeasurements(plan, g, w0, StandPassport{}, kMoscow);
  set.rows.push_back(set.rows[0]);  // a repeated row
  const EightPositionProblem p = BuildEightPositionProblem(set, "gyro", StandPassport{}, kMoscow);
  EXPECT_EQ(p.pairs[0].size() + p.pairs[1].size(), 12u);
  ExpectRecovers(SolveAnalytic(p), g, w0, p, 1e-10, "runs");
  ExpectRecovers(SolveIterative(p, IterativeOptions{}), g, w0, p, 1e-9, "runs iterative");
}

}  // namespace
}  // namespace dtg

namespace dtg {
namespace {

// Sigma propagation is exact first order: compare with central finite differences of the
// point solution with respect to every input current (both methods). Twice: the seed's plan
// (four pairs, exactly determined) and three runs with noisy currents (twelve pairs: the pair
// residuals E are non-zero, and the iterative fixed point is not the analytic least squares).
TEST(SeedSigmas, MatchFiniteDifferencePropagation) {
  std::mt19937_64 rng(3);
  const GyroParameters g = test::RandomGyro(rng);
  std::vector<test::SyntheticPosition> runs = EightPositionPlan();
  for (const auto& p : EightPositionPlan(0.0, "_run2")) runs.push_back(p);
  for (const auto& p : EightPositionPlan(90.0, "_az90")) runs.push_back(p);
  std::map<std::string, Eigen::Vector2d> runs_w0 = Table2Drifts();
  for (const char* s : {"s1_run2", "s2_run2", "s1_az90", "s2_az90"}) runs_w0[s] = {0.2, -0.1};
  for (bool redundant : {false, true}) {
    const auto plan = redundant ? runs : EightPositionPlan();
    const StandPassport passport = test::RandomPassport(plan, 3.0, rng);
    MeasurementSet set =
        SyntheticMeasurements(plan, g, redundant ? runs_w0 : Table2Drifts(), passport, kMoscow);
    std::normal_distribution<double> n01;
    for (size_t i = 0; i < set.rows.size(); ++i) {
      set.rows[i].sigma_J_mA = Eigen::Vector2d(1e-4 * (1 + i % 3), 2e-4);
      if (redundant) set.rows[i].J_mA += 1e-3 * Eigen::Vector2d(n01(rng), n01(rng));
    }
    auto values = [&](const MeasurementSet& s, bool iterative) {
      std::vector<EightPositionProblem> p = {
          BuildEightPositionProblem(s, "gyro", passport, kMoscow)};
      const CalibrationResult c =
          iterative ? IterativeCalibration(p, IterativeOptions{}) : AnalyticCalibration(p);
      std::vector<double> v;
      for (int k = 0; k < 8; ++k)
        v.push_back(c.gyros[0].parameters.at(kGyroParameterTable[k].name).value);
      for (const auto& [start, w0] : c.gyros[0].drift_deg_h) {
        v.push_back(w0[0].value);
        v.push_back(w0[1].value);
      }
      return std::make_pair(v, c);
    };
    for (bool iterative : {false, true}) {
      const auto [v0, c0] = values(set, iterative);
      if (redundant && iterative) {  // the two methods differ here: the test sees the E term
        const auto analytic = values(set, false).first;
        EXPECT_GT(std::fabs(analytic[0] - v0[0]), 1e-9);
      }
      std::vector<double> var(v0.size(), 0.0);
      const double h = 1e-6;
      for (size_t i = 0; i < set.rows.size(); ++i)
        for (int ax = 0; ax < 2; ++ax) {
          MeasurementSet plus = set, minus = set;
          plus.rows[i].J_mA(ax) += h;
          minus.rows[i].J_mA(ax) -= h;
          const auto vp = values(plus, iterative).first, vm = values(minus, iterative).first;
          for (size_t k = 0; k < v0.size(); ++k) {
            const double d = (vp[k] - vm[k]) / (2 * h) * (*set.rows[i].sigma_J_mA)(ax);
            var[k] += d * d;
          }
        }
      std::vector<double> sig;
      for (int k = 0; k < 8; ++k)
        sig.push_back(*c0.gyros[0].parameters.at(kGyroParameterTable[k].name).sigma);
      for (const auto& [start, w0] : c0.gyros[0].drift_deg_h) {
        sig.push_back(*w0[0].sigma);
        sig.push_back(*w0[1].sigma);
      }
      for (size_t k = 0; k < v0.size(); ++k)
        EXPECT_NEAR(sig[k] / std::sqrt(var[k]), 1.0, 1e-5)
            << (iterative ? "iterative " : "analytic ") << (redundant ? "runs " : "seed ") << k;
    }
  }
}

}  // namespace
}  // namespace dtg
