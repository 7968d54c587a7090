// The consistency gate and residual analysis (dtg/estimators/consistency/): checked against
// quantities derived independently of them: the joint fit's own chi2 (Ceres at its nonlinear
// optimum), the trace of the hat matrix (the parameter count), the offset injected into one row,
// distribution quantiles from tables, the walk covariance integrated numerically, and Bartlett's
// statistic written out for two groups.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/consistency/drift_walk.h"
#include "dtg/estimators/consistency/noise_pooling.h"
#include "dtg/estimators/consistency/statistics.h"
#include "dtg/units.h"
#include "estimators/joint/joint_scenarios.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const Site kSite = MakeSite(55.75, 150.0);
constexpr double kSigma_mA = 2e-4;

MeasurementSet NoisySeedSet(uint64_t seed, const std::vector<test::SyntheticPosition>& plan) {
  std::mt19937_64 drift_rng(5);
  MeasurementSet set = test::SyntheticMeasurements(
      plan, test::Table2Gyro(), test::RandomStartDrifts(plan, drift_rng), StandPassport{}, kSite);
  std::mt19937_64 rng(seed);
  test::AddCurrentNoise(&set, kSigma_mA, rng);
  set.source = "synthetic.csv";
  return set;
}

CalibrationOptions Options(Method m) {
  CalibrationOptions o;
  o.method = m;
  return o;
}

TEST(Statistics, TableValues) {
  EXPECT_NEAR(ChiSquaredUpperTail(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(ChiSquaredUpperTail(9.487729, 4), 0.05, 1e-6);
  EXPECT_NEAR(FisherUpperTail(2.447237, 4, 120), 0.05, 1e-5);  // F(4, 120) 95 % point
  EXPECT_NEAR(FisherUpperTail(9.487729 / 4, 4, INFINITY), 0.05, 1e-6);
  EXPECT_NEAR(CoverageFactor(0.95, INFINITY), 1.959964, 1e-6);
  EXPECT_NEAR(CoverageFactor(0.95, 10), 2.228139, 1e-6);
  EXPECT_NEAR(StudentTwoSidedP(2.228139, 10), 0.05, 1e-6);
}

// The generalised least-squares residual does not depend on the estimator: the analytic
// method's gate chi2 is the joint fit's own minimum, which Ceres found without the analysis.
TEST(ResidualAnalysis, AnalyticGateChi2IsTheJointMinimum) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const MeasurementSet set = NoisySeedSet(seed, test::EightPositionPlan());
    CalibrationOptions joint_only = Options(Method::kJoint);
    joint_only.analyse_residuals = false;
    const CalibrationResult joint = Calibrate(set, StandPassport{}, kSite, joint_only);
    const CalibrationResult analytic =
        Calibrate(set, StandPassport{}, kSite, Options(Method::kAnalytic));
    ASSERT_TRUE(joint.chi2 && analytic.chi2);
    EXPECT_NEAR(*analytic.chi2, *joint.chi2, 1e-6 * *joint.chi2 + 1e-9) << seed;
    EXPECT_EQ(analytic.dof, joint.dof);
    EXPECT_EQ(analytic.dof, 4);
    ASSERT_TRUE(analytic.p_value);
    EXPECT_NEAR(*analytic.p_value, ChiSquaredUpperTail(*joint.chi2, 4), 1e-6);
  }
}

// With independent rows the leverages are the diagonal of the hat matrix: they sum to the
// number of parameters (8 gyro + 2 x 2 drifts).
TEST(ResidualAnalysis, LeveragesSumToTheParameterCount) {
  const MeasurementSet set = NoisySeedSet(4, test::EightPositionPlan());
  for (Method m : {Method::kAnalytic, Method::kJoint}) {
    const CalibrationResult r = Calibrate(set, StandPassport{}, kSite, Options(m));
    double sum = 0.0;
    for (const RowResidual& row : r.rows) sum += row.leverage->sum();
    EXPECT_NEAR(sum, 12.0, 1e-6) << MethodName(m);
    ASSERT_EQ(r.rows.size(), set.rows.size());
  }
}

// One row off by 30 sigma: refused with fit.inconsistent, exit 3, naming that row; kept and
// flagged with accept_inconsistent.
TEST(Gate, OutlierIsRefusedAndNamed) {
  MeasurementSet set = NoisySeedSet(6, test::EightPositionPlan());
  set.rows[5].J_mA(0) += 30 * kSigma_mA;
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint}) {
    try {
      Calibrate(set, StandPassport{}, kSite, Options(m));
      FAIL() << MethodName(m) << " accepted an outlier";
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "fit.inconsistent");
      EXPECT_EQ(e.exit_code(), 3);
      EXPECT_EQ(e.reason(), Reason::kInconsistent);
      EXPECT_NE(std::string(e.what()).find("position " + set.rows[5].position), std::string::npos)
          << e.what();
    }
    CalibrationOptions accept = Options(m);
    accept.gate.accept_inconsistent = true;
    const CalibrationResult r = Calibrate(set, StandPassport{}, kSite, accept);
    ASSERT_TRUE(r.consistent);
    EXPECT_FALSE(*r.consistent);
    EXPECT_LT(*r.p_value, 1e-3);
  }
}

// Clean data pass at alpha = 1e-3 over many seeds, and the p-values are uniform enough: about a
// tenth of them below 0.1.
TEST(Gate, CleanDataPassWithUniformPValues) {
  int below_tenth = 0;
  const int n = 200;
  for (int seed = 100; seed < 100 + n; ++seed) {
    const CalibrationResult r = Calibrate(NoisySeedSet(seed, test::EightPositionPlan()),
                                          StandPassport{}, kSite, Options(Method::kAnalytic));
    if (*r.p_value < 0.1) ++below_tenth;
  }
  // Binomial(200, 0.1): mean 20, sd 4.2.
  EXPECT_GT(below_tenth, 6);
  EXPECT_LT(below_tenth, 36);
}

// Angles held at a passport known to about 400 arcsec (correlated, as one four-azimuth session
// leaves a free passport): the stand's true angles are a draw from the passport's covariance.
// With the covariance in the gate's residual covariance, clean sessions are refused at the
// alpha rate (1e-3: none of 60 expected) with p-values spread over (0, 1); with the same
// passport stripped of its covariance the gate sees the stand's error as a misfit.
TEST(Gate, HeldPassportCovarianceKeepsCleanTransfersConsistent) {
  const std::vector<test::SyntheticPosition> plan = test::EightPositionPlan();
  std::mt19937_64 rng(31);
  std::normal_distribution<double> unit(0.0, 1.0);
  int refused_with = 0, refused_without = 0, below_tenth = 0;
  const int n = 60;
  for (int seed = 0; seed < n; ++seed) {
    StandPassport held;
    for (const test::SyntheticPosition& p : plan) held.positions[p.label];
    for (const auto& [label, e] : held.positions) held.covariance_labels.push_back(label);
    const int m = 3 * static_cast<int>(held.covariance_labels.size());
    Eigen::MatrixXd B(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) B(i, j) = unit(rng) * 2e-3 / std::sqrt(double(m));
    held.covariance_rad2 = B * B.transpose();
    const Eigen::VectorXd error = B * Eigen::VectorXd::NullaryExpr(m, [&] { return unit(rng); });
    StandPassport truth = held;
    for (int l = 0; l < m / 3; ++l) {
      PassportEntry& e = held.positions[held.covariance_labels[l]];
      for (int k = 0; k < 3; ++k) {
        e.sigma_rad[k] = std::sqrt(held.covariance_rad2(3 * l + k, 3 * l + k));
        truth.positions[held.covariance_labels[l]].angles_rad[k] = error(3 * l + k);
      }
    }
    std::mt19937_64 drift_rng(seed);
    MeasurementSet set = test::SyntheticMeasurements(
        plan, test::Table2Gyro(), test::RandomStartDrifts(plan, drift_rng), truth, kSite);
    test::AddCurrentNoise(&set, kSigma_mA, rng);
    CalibrationOptions o = Options(Method::kAnalytic);
    o.gate.accept_inconsistent = true;
    const CalibrationResult with = Calibrate(set, held, kSite, o);
    refused_with += !*with.consistent;
    below_tenth += *with.p_value < 0.1;
    StandPassport stripped = held;
    stripped.covariance_labels.clear();
    stripped.covariance_rad2.resize(0, 0);
    for (auto& [label, e] : stripped.positions) e.sigma_rad = {};
    refused_without += !*Calibrate(set, stripped, kSite, o).consistent;
  }
  EXPECT_LE(refused_with, 1);
  // Binomial(60, 0.1): mean 6, sd 2.3.
  EXPECT_GE(below_tenth, 1);
  EXPECT_LE(below_tenth, 14);
  EXPECT_GE(refused_without, 6);  // 12 of 60 measured
}

// Where the plan has redundancy (four base azimuths, joint), the culprit is named and its
// deleted residual recovers the injected offset.
TEST(Gate, RedundantPlanLocalisesTheCulprit) {
  std::vector<test::SyntheticPosition> plan = test::AzimuthPlan({0, 90, 180, 270});
  MeasurementSet set = NoisySeedSet(8, plan);
  const double offset_mA = 40 * kSigma_mA;
  set.rows[9].J_mA(1) += offset_mA;
  set.rows[9].line = 42;
  CalibrationOptions o = Options(Method::kJoint);
  o.gate.accept_inconsistent = true;
  const CalibrationResult r = Calibrate(set, StandPassport{}, kSite, o);
  EXPECT_FALSE(*r.consistent);
  EXPECT_NE(r.culprit.find("most likely culprit: line 42"), std::string::npos) << r.culprit;
  // The deleted residual's own sigma is sigma / sqrt(1 - h) (a few sigma_J at most here).
  EXPECT_NEAR((*r.rows[9].deleted_residual_mA)(1), offset_mA, 5 * kSigma_mA);
}

// Without sigma columns: the largest studentized residual, Bonferroni over the components.
TEST(Gate, WithoutSigmasTheStudentizedTestFindsTheOutlier) {
  std::vector<test::SyntheticPosition> plan = test::AzimuthPlan({0, 90, 180, 270});
  MeasurementSet set = NoisySeedSet(9, plan);
  for (MeasurementRow& r : set.rows) r.sigma_J_mA.reset();
  const CalibrationResult clean = Calibrate(set, StandPassport{}, kSite, Options(Method::kJoint));
  EXPECT_TRUE(*clean.consistent) << clean.consistency_test;
  set.rows[3].J_mA(0) += 50 * kSigma_mA;
  try {
    Calibrate(set, StandPassport{}, kSite, Options(Method::kJoint));
    FAIL() << "outlier accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "fit.inconsistent");
    EXPECT_NE(std::string(e.what()).find("studentized"), std::string::npos) << e.what();
  }
}

// A robust loss reports the row it down-weighted.
TEST(Gate, RobustLossReportsTheDownWeightedRow) {
  std::vector<test::SyntheticPosition> plan = test::AzimuthPlan({0, 90, 180, 270});
  MeasurementSet set = NoisySeedSet(10, plan);
  set.rows[7].J_mA(0) += 60 * kSigma_mA;
  CalibrationOptions o = Options(Method::kJoint);
  o.joint.loss = JointLoss::kCauchy;
  const CalibrationResult r = Calibrate(set, StandPassport{}, kSite, o);
  ASSERT_TRUE(r.rows[7].weight);
  EXPECT_LT(*r.rows[7].weight, 0.1);
  for (size_t i = 0; i < r.rows.size(); ++i)
    if (i != 7) EXPECT_GT(*r.rows[i].weight, 0.5) << i;
  EXPECT_TRUE(*r.consistent);  // the rest is consistent once the outlier is set aside
}

// The walk covariance of two dwells against a numerical double integral of min(s, t).
TEST(DriftWalk, CovarianceIsTheAveragedMinimum) {
  const std::vector<double> a = {10.0, 100.0}, T = {60.0, 30.0};
  const double q = 0.05;  // deg/h per root hour
  const Eigen::MatrixXd c = DriftWalkCovariance(a, T, q);
  const double q2 = q * q / 3600.0;
  auto integral = [&](int i, int j) {
    const int n = 400;
    double sum = 0.0;
    for (int u = 0; u < n; ++u)
      for (int v = 0; v < n; ++v) {
        const double s = a[i] - a[0] + (u + 0.5) * T[i] / n;
        const double t = a[j] - a[0] + (v + 0.5) * T[j] / n;
        sum += std::min(s, t);
      }
    return q2 * sum / (double(n) * n);
  };
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(c(i, j), integral(i, j), 1e-4 * c(i, j)) << i << j;
}

// Bartlett's statistic for two rows written out: T = [N ln sp2 - sum nu ln s2] / c.
TEST(NoisePooling, BartlettTwoGroupsByHand) {
  MeasurementSet set;
  for (int i = 0; i < 2; ++i) {
    MeasurementRow r;
    r.start = "s";
    r.position = i ? "B" : "A";
    r.sigma_J_mA = Eigen::Vector2d(i ? 2e-4 : 1e-4, 1e-4);
    r.sigma_dof = 15;
    set.rows.push_back(r);
  }
  MeasurementSet pooled = set;
  const NoisePooling p = PoolEstimatedNoise(&pooled, 1e-3);
  ASSERT_EQ(p.groups.size(), 2u);
  const double s1 = 1e-8, s2 = 4e-8, sp2 = (s1 + s2) / 2;
  const double c = 1.0 + (2.0 / 15 - 1.0 / 30) / 3.0;
  const double T = (30 * std::log(sp2) - 15 * std::log(s1) - 15 * std::log(s2)) / c;
  EXPECT_NEAR(p.groups[0].bartlett_p, ChiSquaredUpperTail(T, 1), 1e-12);
  EXPECT_NEAR(p.groups[1].bartlett_p, 1.0, 1e-12);  // equal y sigmas
  EXPECT_TRUE(p.groups[1].pooled);
  EXPECT_EQ(*pooled.rows[0].sigma_dof, 30.0);
  // A factor 10 between rows of 15 dof each is not one noise level: left per row.
  set.rows[1].sigma_J_mA = Eigen::Vector2d(1e-3, 1e-4);
  const NoisePooling q = PoolEstimatedNoise(&set, 1e-3);
  EXPECT_FALSE(q.groups[0].pooled);
  EXPECT_EQ(q.common_dof, 0.0);
}

}  // namespace
}  // namespace dtg
