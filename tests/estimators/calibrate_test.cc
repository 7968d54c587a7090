// The single estimator entry: every method through Calibrate recovers the seed's Table 2 gyro
// from its exact currents, and failures come back by Reason, not by id.
#include <gtest/gtest.h>

#include <random>

#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const Site kMoscow = MakeSite(55.75, 150.0);
const std::map<std::string, Eigen::Vector2d> kDrifts = {{"s1", {-1.101, -0.881}},
                                                        {"s2", {-1.105, -0.867}}};

TEST(Calibrate, MethodNames) {
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint})
    EXPECT_EQ(MethodFromName(MethodName(m)), m);
  EXPECT_STREQ(MethodName(Method::kJoint), "joint");
  EXPECT_FALSE(MethodFromName("kalman"));
}

TEST(Calibrate, EveryMethodRecoversTable2) {
  const GyroParameters truth = test::Table2Gyro();
  const MeasurementSet set = test::SyntheticMeasurements(test::EightPositionPlan(), truth, kDrifts,
                                                         StandPassport{}, kMoscow);
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint}) {
    CalibrationOptions o;
    o.method = m;
    const CalibrationResult r = Calibrate(set, StandPassport{}, kMoscow, o);
    EXPECT_EQ(r.method, m);
    ASSERT_EQ(r.gyros.size(), 1u);
    for (const ParameterInfo& p : kGyroParameterTable)
      EXPECT_NEAR(r.gyros[0].parameters.at(p.name).value, truth.Value(p), 1e-9)
          << MethodName(m) << " " << p.name;
    for (const auto& [start, w0] : kDrifts)
      for (int c = 0; c < 2; ++c)
        EXPECT_NEAR(r.gyros[0].drift_deg_h.at(start)[c].value, w0(c), 1e-9) << start;
  }
}

// Two documents equal up to the last bits of their numbers (U95 is read back as a coverage
// factor U95 / sigma, and written again as its product with sigma).
void ExpectSameDocument(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b,
                        const std::string& path) {
  ASSERT_EQ(a.type(), b.type()) << path;
  if (a.is_number_float() || a.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_NEAR(x, y, 4e-16 * std::abs(x)) << path;
  } else if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    auto ib = b.begin();
    for (auto ia = a.begin(); ia != a.end(); ++ia, ++ib) {
      ASSERT_EQ(ia.key(), ib.key()) << path;  // the same keys in the same order
      ExpectSameDocument(ia.value(), ib.value(), path + "/" + ia.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i)
      ExpectSameDocument(a[i], b[i], path + "/" + std::to_string(i));
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

// What every method writes is what the reader gives back: noisy rows with sigmas fill the
// sigmas, coverage, budget lines, covariance, row diagnostics and noise notes.
TEST(Calibrate, EveryMethodsResultReadsBackAsWritten) {
  MeasurementSet set = test::SyntheticMeasurements(test::EightPositionPlan(), test::Table2Gyro(),
                                                   kDrifts, StandPassport{}, kMoscow);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (MeasurementRow& row : set.rows) {
    row.J_mA += Eigen::Vector2d(noise(rng), noise(rng));
    row.sigma_J_mA = Eigen::Vector2d(0.002, 0.002);
  }
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint}) {
    CalibrationOptions o;
    o.method = m;
    const CalibrationResult r = Calibrate(set, StandPassport{}, kMoscow, o);
    ASSERT_TRUE(r.gyros[0].parameters.at("Kx").budget.noise) << MethodName(m);
    ASSERT_TRUE(r.noise.budget) << MethodName(m);
    const nlohmann::ordered_json written = ToJson(r);
    const CalibrationResult back = CalibrationFromJson(written, MethodName(m));
    ExpectSameDocument(written, ToJson(back), MethodName(m));
    EXPECT_EQ(back.method, m);
    EXPECT_EQ(back.rows.size(), set.rows.size());
    EXPECT_EQ(back.gyros[0].covariance, r.gyros[0].covariance);
  }
}

TEST(Calibrate, IterativeDivergenceComesBackAsReasonWithItsSpectralRadius) {
  std::mt19937_64 rng(7);
  const auto plan = test::EightPositionPlan();
  for (int trial = 0; trial < 400; ++trial) {
    const GyroParameters g = test::RandomGyro(rng);
    const StandPassport passport = test::RandomPassport(plan, 25.0, rng);
    const MeasurementSet set = test::SyntheticMeasurements(plan, g, kDrifts, passport, kMoscow);
    const double rho =
        IterationSpectralRadius(BuildEightPositionProblem(set, "gyro", passport, kMoscow));
    if (rho < 1.5) continue;
    CalibrationOptions o;
    o.method = Method::kIterative;
    try {
      Calibrate(set, passport, kMoscow, o);
      FAIL() << "rho " << rho << " should diverge";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
      EXPECT_EQ(e.reason(), Reason::kDiverged);
      EXPECT_NEAR(e.iteration_state().spectral_radius, rho, 1e-12 * rho);
      EXPECT_GT(e.iteration_state().iterations, 0);
    }
    return;
  }
  FAIL() << "no divergent case found";
}

TEST(Calibrate, UnobservablePassportComesBackAsReason) {
  // The seed plan cannot determine the passport without priors (docs/physics.md section 12).
  const MeasurementSet set = test::SyntheticMeasurements(
      test::EightPositionPlan(), test::Table2Gyro(), kDrifts, StandPassport{}, kMoscow);
  CalibrationOptions o;
  o.method = Method::kJoint;
  o.joint.estimate_passport = true;
  try {
    Calibrate(set, StandPassport{}, kMoscow, o);
    FAIL() << "expected unobservable";
  } catch (const Error& e) {
    EXPECT_EQ(e.reason(), Reason::kUnobservable);
    EXPECT_EQ(e.exit_code(), 3);
  }
}

// A joint fit that runs out of iterations is not an answer, with or without allow_unobservable
// (which admits unobservable directions in a converged fit only).
TEST(Calibrate, FitOutOfIterationsIsNeverAnAnswer) {
  std::mt19937_64 rng(4);
  MeasurementSet set = test::SyntheticMeasurements(test::EightPositionPlan(), test::Table2Gyro(),
                                                   kDrifts, StandPassport{}, kMoscow);
  std::normal_distribution<double> noise(0.0, 2e-4);
  for (MeasurementRow& r : set.rows) {
    r.J_mA += Eigen::Vector2d(noise(rng), noise(rng));
    r.J_mA(0) += r.position == "1B" ? 0.05 : 0.0;  // a gross error: the rate-space start is off
  }
  for (bool allow : {false, true}) {
    CalibrationOptions o;
    o.method = Method::kJoint;
    o.joint.max_iterations = 1;
    o.joint.allow_unobservable = allow;
    o.gate.accept_inconsistent = true;
    try {
      Calibrate(set, StandPassport{}, kMoscow, o);
      FAIL() << "expected no convergence";
    } catch (const Error& e) {
      EXPECT_EQ(e.reason(), Reason::kDiverged);
      EXPECT_EQ(e.id(), "joint.no-convergence");
      EXPECT_EQ(e.exit_code(), 3);
    }
  }
}

}  // namespace
}  // namespace dtg
