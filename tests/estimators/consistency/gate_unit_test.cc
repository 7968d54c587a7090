// Unit tests of the consistency gate (dtg/estimators/consistency/gate.h) on hand-made residual
// analyses, no fit involved: each branch's p-value against the distribution's closed form for a
// small number of degrees of freedom (chi2(2k): exp(-x/2) sum (x/2)^j/j!; F(2, nu): (1 + 2f/nu)^
// (-nu/2); Student t(2): 1 - t / sqrt(2 + t^2)) and against Boost.Math elsewhere, the alpha edges,
// accept_inconsistent, the culprit's three verdicts and the error thrown.
#include "dtg/estimators/consistency/gate.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "dtg/error.h"

namespace dtg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

RowResidual Row(const std::string& start, const std::string& position, int line,
                Eigen::Vector2d z) {
  RowResidual r;
  r.gyro = "gyro";
  r.start = start;
  r.position = position;
  r.line = line;
  r.residual_mA = 1e-4 * z;
  r.residual_sigma = z;
  return r;
}

// Four rows whose misfit shares (chi2 drops) are 1, 28, 3 and 0.5: 1B is the largest.
ResidualAnalysis SigmaAnalysis(double chi2, int dof, double noise_dof) {
  ResidualAnalysis a;
  a.has_sigmas = true;
  a.chi2 = chi2;
  a.dof = dof;
  a.noise_dof = noise_dof;
  const double drops[4] = {1.0, 28.0, 3.0, 0.5};
  const char* positions[4] = {"1A", "1B", "2A", "2B"};
  for (int k = 0; k < 4; ++k) {
    RowResidual r = Row(k < 2 ? "s1" : "s2", positions[k], 40 + k, Eigen::Vector2d(0.1 * k, 0.2));
    r.chi2_drop = drops[k];
    r.deleted_residual_mA = Eigen::Vector2d(0.0123 * (k + 1), -0.002);
    a.rows.push_back(r);
  }
  return a;
}

// A result with a fitted parameter, a held one, a fitted one without sigma, a start's drift and a
// passport angle: the estimates the gate's coverage factors reach.
Estimate Est(double value, std::optional<double> sigma, bool fitted = true) {
  Estimate e;
  e.value = value;
  e.sigma = sigma;
  e.fitted = fitted;
  return e;
}

CalibrationResult SomeResult() {
  CalibrationResult r;
  GyroCalibration g;
  g.parameters["Kx"] = Est(75.0, 0.1);
  g.parameters["wh"] = Est(0.0, std::nullopt, false);
  g.parameters["Ky"] = Est(74.0, std::nullopt);
  g.drift_deg_h["s1"] = {Est(-1.1, 0.01), Est(-0.9, 0.01)};
  r.gyros.push_back(g);
  r.passport_deg.emplace();
  (*r.passport_deg)["1A"] = {Est(0.0, 1e-3), Est(0.0, 1e-3), Est(0.0, 1e-3)};
  return r;
}

GateOptions Accepting(double alpha = 1e-3) {
  GateOptions o;
  o.alpha = alpha;
  o.accept_inconsistent = true;
  return o;
}

double Chi2Tail4(double x) { return std::exp(-x / 2) * (1 + x / 2); }

TEST(GateUnit, KnownSigmasUseTheChi2Tail) {
  const ResidualAnalysis a = SigmaAnalysis(5.0, 4, kInf);
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(a, "t.csv", GateOptions{}, &r);
  ASSERT_TRUE(r.p_value && r.chi2 && r.consistent);
  EXPECT_NEAR(*r.p_value, Chi2Tail4(5.0), 1e-12);  // 0.2873
  EXPECT_TRUE(*r.consistent);
  EXPECT_EQ(*r.chi2, 5.0);
  EXPECT_EQ(r.dof, 4);
  EXPECT_EQ(r.consistency_test, "chi2(4)");
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.rows[1].position, "1B");
  EXPECT_TRUE(r.culprit.empty());
  // An odd dof, against Boost.Math.
  CalibrationResult r7 = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(12.3, 7, kInf), "", GateOptions{}, &r7);
  EXPECT_NEAR(*r7.p_value, cdf(complement(boost::math::chi_squared(7), 12.3)), 1e-12);
}

TEST(GateUnit, EstimatedSigmasUseTheFTail) {
  // chi2 / dof = 3.1 against F(2, 12).
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(6.2, 2, 12.0), "", Accepting(), &r);
  EXPECT_NEAR(*r.p_value, std::pow(1 + 2 * 3.1 / 12, -6.0), 1e-12);  // 0.0820
  EXPECT_EQ(r.consistency_test, "F(2, 12)");
  CalibrationResult r2 = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(25.0, 9, 37.5), "", Accepting(), &r2);
  EXPECT_NEAR(*r2.p_value, cdf(complement(boost::math::fisher_f(9, 37.5), 25.0 / 9)), 1e-12);
  EXPECT_EQ(r2.consistency_test, "F(9, 37.5)");
}

// Without sigma columns: the largest internally studentized residual t made external,
// t sqrt((dof - 1) / (dof - t^2)), two-sided t(dof - 1), times the number of components.
TEST(GateUnit, WithoutSigmasTheBonferroniStudentizedTest) {
  ResidualAnalysis a;
  a.has_sigmas = false;
  a.dof = 3;
  a.rows = {Row("s1", "1A", 0, {0.5, -1.2}), Row("s1", "1B", 0, {-1.6, 0.3})};
  RowResidual bare;  // no diagnostics: not a component
  bare.position = "2A";
  a.rows.push_back(bare);
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(a, "", GateOptions{}, &r);
  const double t = 1.6 * std::sqrt(2.0 / (3.0 - 1.6 * 1.6));
  const double p_one = 1 - t / std::sqrt(2 + t * t);
  EXPECT_NEAR(*r.p_value, 4 * p_one, 1e-12);  // 4 x 0.0762
  EXPECT_TRUE(*r.consistent);
  EXPECT_FALSE(r.chi2.has_value());
  EXPECT_NE(r.consistency_test.find("t(2) x 4 (Bonferroni)"), std::string::npos)
      << r.consistency_test;
  EXPECT_NE(r.consistency_test.find("3.41"), std::string::npos) << r.consistency_test;
  // A larger dof, against Boost.Math: dof 10, t = 2.9, one of 6 components.
  a.dof = 10;
  a.rows = {Row("s1", "1A", 0, {0.1, 2.9}), Row("s1", "1B", 0, {-0.3, 0.3}),
            Row("s2", "2A", 0, {1.0, -1.0})};
  CalibrationResult r10 = SomeResult();
  ApplyConsistencyGate(a, "", Accepting(), &r10);
  const double t10 = 2.9 * std::sqrt(9.0 / (10.0 - 2.9 * 2.9));
  EXPECT_NEAR(*r10.p_value, 6 * 2 * cdf(complement(boost::math::students_t(9), t10)), 1e-12);
  // The Bonferroni bound is capped at 1.
  a.rows = {Row("s1", "1A", 0, {0.01, 0.02}), Row("s1", "1B", 0, {0.01, 0.0})};
  CalibrationResult r1 = SomeResult();
  ApplyConsistencyGate(a, "", GateOptions{}, &r1);
  EXPECT_EQ(*r1.p_value, 1.0);
  // |t| >= sqrt(dof): the external t is infinite, p = 0.
  a.rows = {Row("s1", "1A", 0, {0.0, std::sqrt(10.0)})};
  CalibrationResult r0 = SomeResult();
  ApplyConsistencyGate(a, "", Accepting(), &r0);
  EXPECT_EQ(*r0.p_value, 0.0);
  EXPECT_FALSE(*r0.consistent);
}

TEST(GateUnit, NoTestWithoutRedundancy) {
  for (int dof : {0, -2}) {
    ResidualAnalysis a = SigmaAnalysis(1e6, dof, kInf);
    CalibrationResult r = SomeResult();
    ApplyConsistencyGate(a, "", GateOptions{}, &r);  // a huge chi2, yet nothing to test
    EXPECT_EQ(r.consistency_test, "none (no redundancy: the data cannot test themselves)");
    EXPECT_FALSE(r.p_value.has_value());
    EXPECT_FALSE(r.consistent.has_value());
    EXPECT_FALSE(r.chi2.has_value());
  }
  // No sigmas: dof 1 is too little for the studentized test; so is an analysis without
  // per-row diagnostics.
  ResidualAnalysis a;
  a.dof = 1;
  a.rows = {Row("s1", "1A", 0, {50.0, 0.0})};
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(a, "", GateOptions{}, &r);
  EXPECT_EQ(r.consistency_test, "none (no sigmas and too little redundancy)");
  EXPECT_FALSE(r.p_value.has_value());
  a.dof = 5;
  a.diagnostics = false;
  CalibrationResult r2 = SomeResult();
  ApplyConsistencyGate(a, "", GateOptions{}, &r2);
  EXPECT_EQ(r2.consistency_test, "none (no sigmas and too little redundancy)");
  EXPECT_FALSE(r2.consistent.has_value());
}

// consistent = p >= alpha: alpha just above p refuses, just below accepts.
TEST(GateUnit, AlphaEdges) {
  const double p = Chi2Tail4(18.0);  // 10 exp(-9) = 1.23e-3
  GateOptions o;
  o.alpha = p * (1 + 1e-9);
  CalibrationResult refused = SomeResult();
  EXPECT_THROW(ApplyConsistencyGate(SigmaAnalysis(18.0, 4, kInf), "", o, &refused), Error);
  o.alpha = p * (1 - 1e-9);
  CalibrationResult kept = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(18.0, 4, kInf), "", o, &kept);
  EXPECT_TRUE(*kept.consistent);
  EXPECT_TRUE(kept.culprit.empty());
  // The default 1e-3 accepts it; alpha 0.5 refuses a p of 0.29.
  CalibrationResult by_default = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(18.0, 4, kInf), "", GateOptions{}, &by_default);
  EXPECT_TRUE(*by_default.consistent);
  CalibrationResult half = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(5.0, 4, kInf), "", Accepting(0.5), &half);
  EXPECT_FALSE(*half.consistent);
}

TEST(GateUnit, ValidateRejectsAlphaOutsideTheOpenUnitInterval) {
  for (double alpha : {0.0, 1.0, -0.1, 1.5, std::nan(""), kInf}) {
    GateOptions o;
    o.alpha = alpha;
    try {
      o.Validate();
      FAIL() << "alpha " << alpha << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "request.consistency_alpha");
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
      EXPECT_EQ(e.facts().field, "consistency_alpha");
      EXPECT_EQ(e.facts().allowed, "(0, 1)");
    }
  }
  for (double alpha : {1e-300, 1e-3, 0.5, std::nextafter(1.0, 0.0)}) {
    GateOptions o;
    o.alpha = alpha;
    EXPECT_NO_THROW(o.Validate()) << alpha;
  }
}

TEST(GateUnit, RefusalNamesTheRowsAndTheRemedy) {
  // chi2 30 for 4: p = 16 exp(-15) = 4.89e-6; 1B (drop 28) first, then 2A (3), 1A (1); 2B (0.5) not
  // listed.
  const ResidualAnalysis a = SigmaAnalysis(30.0, 4, kInf);
  CalibrationResult r = SomeResult();
  try {
    ApplyConsistencyGate(a, "table.csv", GateOptions{}, &r);
    FAIL() << "accepted p = " << Chi2Tail4(30.0);
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "fit.inconsistent");
    EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
    EXPECT_EQ(e.exit_code(), 3);
    EXPECT_EQ(e.reason(), Reason::kInconsistent);
    ASSERT_EQ(e.facts().remedies.size(), 1u);
    EXPECT_EQ(e.facts().remedies[0].field, "accept_inconsistent");
    EXPECT_EQ(e.facts().remedies[0].value, "true");
    const std::string w = e.what();
    EXPECT_EQ(w.rfind("table.csv: ", 0), 0u) << w;
    EXPECT_NE(w.find("chi2 30 for 4 degrees of freedom"), std::string::npos) << w;
    EXPECT_NE(w.find("p = 4.89e-06 below consistency_alpha 0.001"), std::string::npos) << w;
    const size_t b1 = w.find("line 41: start s1, position 1B");
    const size_t a2 = w.find("line 42: start s2, position 2A");
    const size_t a1 = w.find("line 40: start s1, position 1A");
    ASSERT_NE(b1, std::string::npos) << w;
    ASSERT_NE(a2, std::string::npos) << w;
    ASSERT_NE(a1, std::string::npos) << w;
    EXPECT_LT(b1, a2);
    EXPECT_LT(a2, a1);
    EXPECT_EQ(w.find("position 2B"), std::string::npos) << w;
    EXPECT_NE(w.find("accept_inconsistent=true"), std::string::npos) << w;
    // The field tokens survive for the front ends to spell.
    EXPECT_NE(e.message_template().find(RequestField("consistency_alpha")), std::string::npos);
  }
  // The result was filled before the throw.
  ASSERT_TRUE(r.consistent);
  EXPECT_FALSE(*r.consistent);
}

TEST(GateUnit, AcceptInconsistentKeepsTheResultFlagged) {
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(30.0, 4, kInf), "table.csv", Accepting(), &r);
  EXPECT_NEAR(*r.p_value, Chi2Tail4(30.0), 1e-15);
  EXPECT_FALSE(*r.consistent);
  // Without 1B (drop 28) the rest is chi2 2 for 2 dof, p = exp(-1): 1B is the culprit.
  EXPECT_EQ(r.culprit,
            "most likely culprit: line 41: start s1, position 1B, deleted residual +0.0246 mA (x), "
            "-0.002 mA (y); without it the rest is consistent");
}

TEST(GateUnit, CulpritVerdicts) {
  // A second row within 5 % of the largest drop (0.95 x 28 = 26.6): no single culprit.
  ResidualAnalysis tie = SigmaAnalysis(30.0, 4, kInf);
  tie.rows[2].chi2_drop = 26.61;
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(tie, "", Accepting(), &r);
  EXPECT_EQ(r.culprit.rfind("no single culprit can be named: an offset in s1 1B or in s2 2A ", 0),
            0u)
      << r.culprit;
  tie.rows[2].chi2_drop = 26.59;
  CalibrationResult r2 = SomeResult();
  ApplyConsistencyGate(tie, "", Accepting(), &r2);
  EXPECT_EQ(r2.culprit.rfind("most likely culprit: line 41", 0), 0u) << r2.culprit;
  // chi2 60: without 1B still 32 for 2 dof, p = exp(-16) = 1.1e-7 < alpha: not one row.
  CalibrationResult r3 = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(60.0, 4, kInf), "", Accepting(), &r3);
  EXPECT_NE(r3.culprit.find("the misfit is not one row: with s1 1B set free, chi2 is still 32 for "
                            "2 degrees of freedom (p = 1.1e-07)"),
            std::string::npos)
      << r3.culprit;
  // The same rest at alpha 1e-8 is consistent: 1B is named.
  CalibrationResult r4 = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(60.0, 4, kInf), "", Accepting(1e-8), &r4);
  EXPECT_EQ(r4.culprit.rfind("most likely culprit: line 41", 0), 0u) << r4.culprit;
  // No outlier-shift statistic on the top row: nothing to name.
  ResidualAnalysis bare = SigmaAnalysis(30.0, 4, kInf);
  for (RowResidual& row : bare.rows) row.chi2_drop.reset();
  CalibrationResult r5 = SomeResult();
  ApplyConsistencyGate(bare, "", Accepting(), &r5);
  EXPECT_FALSE(*r5.consistent);
  EXPECT_TRUE(r5.culprit.empty()) << r5.culprit;
}

// A misfit of no single row asks the explanation hook (the geometry diagnosis) for a cause and
// appends it; a single culprit or a consistent rest does not ask. A tie of the top rows does not
// hide a rest that is still inconsistent: no single row explains it either way.
TEST(GateUnit, SystematicMisfitAsksForACause) {
  int asked = 0;
  const auto explain = [&] {
    ++asked;
    return std::string("diagnosis: likely cause: the base was not turned");
  };
  // chi2 60: without 1B still 32 for 2 dof (p = 1.1e-7); 2A ties with 1B (27 >= 0.95 x 28).
  ResidualAnalysis a = SigmaAnalysis(60.0, 4, kInf);
  a.rows[2].chi2_drop = 27.0;
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(a, "", Accepting(), &r, explain);
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(r.culprit.rfind("the misfit is not one row: with s1 1B set free", 0), 0u) << r.culprit;
  EXPECT_NE(r.culprit.find("\n  diagnosis: likely cause: the base was not turned"),
            std::string::npos)
      << r.culprit;
  // The refusal carries it too.
  try {
    CalibrationResult refused = SomeResult();
    ApplyConsistencyGate(a, "m.csv", GateOptions{}, &refused, explain);
    FAIL() << "expected fit.inconsistent";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("likely cause: the base was not turned"),
              std::string::npos)
        << e.what();
  }
  // chi2 30: the rest is chi2 2 for 2 dof, consistent: 1B is the culprit, no cause asked for.
  asked = 0;
  CalibrationResult one = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(30.0, 4, kInf), "", Accepting(), &one, explain);
  EXPECT_EQ(asked, 0);
  EXPECT_EQ(one.culprit.rfind("most likely culprit: line 41", 0), 0u) << one.culprit;
  // An empty explanation leaves the verdict as it was.
  CalibrationResult none = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(60.0, 4, kInf), "", Accepting(), &none,
                       [] { return std::string(); });
  EXPECT_EQ(none.culprit.find('\n'), std::string::npos) << none.culprit;
}

// Every fitted estimate with a sigma gets the noise level's dof and t_0.975(dof): table values
// 1.959964 (normal), 2.228139 (t 10), 3.182446 (t 3), 12.706205 (t 1).
TEST(GateUnit, CoverageFactorsFromTheNoiseDegreesOfFreedom) {
  struct Case {
    ResidualAnalysis a;
    std::optional<double> dof;
    double k95;
  };
  ResidualAnalysis no_sigmas;
  no_sigmas.dof = 3;
  no_sigmas.rows = {Row("s1", "1A", 0, {0.1, 0.1})};
  ResidualAnalysis no_redundancy;
  no_redundancy.dof = 0;
  const Case cases[] = {{SigmaAnalysis(2.0, 4, kInf), std::nullopt, 1.959964},
                        {SigmaAnalysis(2.0, 4, 10.0), 10.0, 2.228139},
                        {no_sigmas, 3.0, 3.182446},
                        {no_redundancy, 1.0, 12.706205}};
  for (const Case& c : cases) {
    CalibrationResult r = SomeResult();
    ApplyConsistencyGate(c.a, "", GateOptions{}, &r);
    const GyroCalibration& g = r.gyros[0];
    const Estimate& kx = g.parameters.at("Kx");
    ASSERT_TRUE(kx.k95);
    EXPECT_NEAR(*kx.k95, c.k95, 1e-6);
    EXPECT_EQ(kx.dof, c.dof);
    EXPECT_NEAR(*g.drift_deg_h.at("s1")[1].k95, c.k95, 1e-6);
    EXPECT_NEAR(*(*r.passport_deg)["1A"][2].k95, c.k95, 1e-6);
    // Held, or fitted without a sigma: untouched.
    EXPECT_FALSE(g.parameters.at("wh").k95.has_value());
    EXPECT_FALSE(g.parameters.at("Ky").k95.has_value());
    EXPECT_FALSE(g.parameters.at("Ky").dof.has_value());
  }
}

TEST(GateUnit, TheAnalysisNoteIsKept) {
  ResidualAnalysis a = SigmaAnalysis(2.0, 4, kInf);
  a.note = "a start with more than 400 rows: its walk covariance not applied";
  CalibrationResult r = SomeResult();
  ApplyConsistencyGate(a, "", GateOptions{}, &r);
  EXPECT_EQ(r.noise.analysis, a.note);
  CalibrationResult without = SomeResult();
  ApplyConsistencyGate(SigmaAnalysis(2.0, 4, kInf), "", GateOptions{}, &without);
  EXPECT_TRUE(without.noise.analysis.empty());
}

}  // namespace
}  // namespace dtg
