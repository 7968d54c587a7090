// Unit tests of the joint fit's start values (dtg/estimators/joint/rate_space_fit.h): on the
// noise-free examples of data/examples (written by an independent numpy model,
// scripts/make_examples.py) they are the truth of table2-truth.json, and the seed's analytic
// solution; on noisy data they are the unweighted rate-space least squares written out densely
// here from seed eq. 2.
#include "dtg/estimators/joint/rate_space_fit.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/rotations.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const std::string kExamples = std::string(DTG_SOURCE_DIR) + "/data/examples/";
const Site kMoscow = MakeSite(55.75, 0.0);

struct Truth {
  GyroParameters gyro;
  std::map<std::string, Eigen::Vector2d> w0_deg_h;
};

Truth ReadTruth() {
  std::ifstream in(kExamples + "table2-truth.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  Truth t;
  for (const ParameterInfo& info : kGyroParameterTable)
    t.gyro.Value(info) = j.at("gyro").at(info.name).get<double>();
  for (const auto& [start, w0] : j.at("w0_deg_h").items())
    t.w0_deg_h[start] = Eigen::Vector2d(w0.at(0).get<double>(), w0.at(1).get<double>());
  return t;
}

void ExpectParameters(const GyroParameters& got, const GyroParameters& want, double tol) {
  for (const ParameterInfo& info : kGyroParameterTable)
    EXPECT_NEAR(got.Value(info), want.Value(info), tol) << info.name;
}

void ExpectTruth(const RateSpaceFit& fit, const Truth& truth, double tol) {
  ExpectParameters(fit.parameters, truth.gyro, tol);
  ASSERT_EQ(fit.starts.size(), truth.w0_deg_h.size());
  for (size_t s = 0; s < fit.starts.size(); ++s) {
    const Eigen::Vector2d want = truth.w0_deg_h.at(fit.starts[s]);
    EXPECT_NEAR(fit.w0_deg_h[s](0), want(0), tol) << fit.starts[s];
    EXPECT_NEAR(fit.w0_deg_h[s](1), want(1), tol) << fit.starts[s];
  }
}

TEST(RateSpaceFitUnit, IdealStandGivesTheTable2Truth) {
  const MeasurementSet set = ReadMeasurementsCsv(kExamples + "table2-ideal.csv");
  const std::vector<RateSpaceFit> fits = FitRateSpace(set, StandPassport{}, kMoscow, false);
  ASSERT_EQ(fits.size(), 1u);
  const RateSpaceFit& f = fits[0];
  EXPECT_EQ(f.gyro, "gyro");
  EXPECT_EQ(f.starts, (std::vector<std::string>{"s1", "s2"}));
  EXPECT_EQ(f.unknowns, 8);
  EXPECT_EQ(f.rank, 8);
  EXPECT_TRUE(f.Determined());
  EXPECT_TRUE(f.ScaleInvertible());
  ExpectTruth(f, ReadTruth(), 1e-9);
  EXPECT_EQ(f.parameters.wh_deg_h_g2, 0.0);
}

// The base turned 10.75 deg (seed Table 3): with the passport the truth again; without it the
// rotation shows as a cross-coupling of about K sin(10.75 deg) ~ 14 deg/h/mA.
TEST(RateSpaceFitUnit, TurnedBaseNeedsItsPassport) {
  const MeasurementSet set = ReadMeasurementsCsv(kExamples + "table2-turned-base.csv");
  const StandPassport passport = ReadPassportJson(kExamples + "table3-passport.json");
  const Truth truth = ReadTruth();
  ExpectTruth(FitRateSpace(set, passport, kMoscow, false).at(0), truth, 1e-9);
  const RateSpaceFit blind = FitRateSpace(set, StandPassport{}, kMoscow, false).at(0);
  EXPECT_GT(std::fabs(blind.parameters.scale_deg_h_mA[kKxy] - truth.gyro.scale_deg_h_mA[kKxy]),
            5.0);
}

// On the seed's plan the analytic solution (seed eq. 7) is exact for noise-free data: the two
// agree with each other and with the truth.
TEST(RateSpaceFitUnit, EqualsTheSeedsAnalyticSolutionOnNoiseFreeData) {
  for (const auto& [csv, passport_file] : std::vector<std::pair<std::string, std::string>>{
           {"table2-ideal.csv", ""}, {"table2-turned-base.csv", "table3-passport.json"}}) {
    const MeasurementSet set = ReadMeasurementsCsv(kExamples + csv);
    const StandPassport passport =
        passport_file.empty() ? StandPassport{} : ReadPassportJson(kExamples + passport_file);
    const SeedSolution seed =
        SolveAnalytic(BuildEightPositionProblem(set, "gyro", passport, kMoscow));
    const RateSpaceFit fit = FitRateSpace(set, passport, kMoscow, false).at(0);
    EXPECT_NEAR((fit.parameters.K() - seed.K_deg_h_mA).cwiseAbs().maxCoeff(), 0.0, 1e-9) << csv;
    EXPECT_NEAR((fit.parameters.Wn() - seed.Wn_deg_h_g).cwiseAbs().maxCoeff(), 0.0, 1e-9) << csv;
    ASSERT_EQ(seed.w0_deg_h.size(), 2u);
    for (size_t s = 0; s < 2; ++s)
      EXPECT_NEAR((fit.w0_deg_h[s] - seed.w0_deg_h[s]).cwiseAbs().maxCoeff(), 0.0, 1e-9) << csv;
  }
}

// The unweighted least squares of seed eq. 2 in rate space, written out: per row two equations
//   Kx Jx + Kxy Jy + wgx nx - wkvx ny + wh nx nz + w0x = w_x
//   Kyx Jx + Ky Jy + wkvy nx + wgy ny + wh ny nz + w0y = w_y
// in the unknowns [Kx Kxy Kyx Ky | wgx wgy wkvx wkvy | wh | w0 per start].
struct DenseRateFit {
  GyroParameters p;
  std::map<std::string, Eigen::Vector2d> w0;
};
DenseRateFit DenseRateSpace(const MeasurementSet& set, const StandPassport& passport, bool fit_wh) {
  std::map<std::string, int> start_col;
  for (const MeasurementRow& r : set.rows) start_col.try_emplace(r.start, 0);
  const int base = fit_wh ? 9 : 8;
  int c = base;
  for (auto& [start, col] : start_col) {
    col = c;
    c += 2;
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * set.rows.size(), c);
  Eigen::VectorXd b(2 * set.rows.size());
  const Eigen::Vector3d w_g = kMoscow.EarthRate_g_deg_h();
  for (size_t i = 0; i < set.rows.size(); ++i) {
    const MeasurementRow& r = set.rows[i];
    const std::array<double, 3> e = passport.AnglesRad(r.position);
    const Eigen::Matrix3d At = CaseFromGeo(r.theta_deg * kDegToRad, r.phi_deg * kDegToRad,
                                           r.base_azimuth_deg * kDegToRad, e[0], e[1], e[2]);
    const Eigen::Vector3d w = At * w_g, n = At.col(2);
    const int x = 2 * static_cast<int>(i), y = x + 1;
    A(x, kKx) = r.J_mA(0);
    A(x, kKxy) = r.J_mA(1);
    A(y, kKyx) = r.J_mA(0);
    A(y, kKy) = r.J_mA(1);
    A(x, 4 + kWgx) = n(0);
    A(x, 4 + kWkvx) = -n(1);
    A(y, 4 + kWkvy) = n(0);
    A(y, 4 + kWgy) = n(1);
    if (fit_wh) {
      A(x, 8) = n(0) * n(2);
      A(y, 8) = n(1) * n(2);
    }
    A(x, start_col.at(r.start)) = 1.0;
    A(y, start_col.at(r.start) + 1) = 1.0;
    b(x) = w(0);
    b(y) = w(1);
  }
  const Eigen::VectorXd sol = A.colPivHouseholderQr().solve(b);
  DenseRateFit out;
  for (int k = 0; k < kScaleSize; ++k) out.p.scale_deg_h_mA[k] = sol(k);
  for (int k = 0; k < kGDriftSize; ++k) out.p.gdrift_deg_h_g[k] = sol(4 + k);
  out.p.wh_deg_h_g2 = fit_wh ? sol(8) : 0.0;
  for (const auto& [start, col] : start_col) out.w0[start] = sol.segment<2>(col);
  return out;
}

// The seed's plan, a third start at theta 45 deg (where nz n is not zero, so wh is seen), and a
// gyro with wh = 0.05 deg/h/g^2.
std::vector<test::SyntheticPosition> TiltedPlan() {
  std::vector<test::SyntheticPosition> plan = test::EightPositionPlan();
  for (int k = 0; k < 4; ++k) plan.push_back({"3" + std::string(1, 'A' + k), "s3", 45.0, 90.0 * k});
  return plan;
}

TEST(RateSpaceFitUnit, NoisyDataGiveTheDenseRateSpaceLeastSquares) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, 5e-4);
  for (bool fit_wh : {false, true}) {
    GyroParameters truth = test::Table2Gyro();
    truth.wh_deg_h_g2 = 0.05;
    const std::map<std::string, Eigen::Vector2d> w0 = {
        {"s1", {-1.1, -0.9}}, {"s2", {-1.0, -0.8}}, {"s3", {0.4, 0.2}}};
    MeasurementSet set =
        test::SyntheticMeasurements(TiltedPlan(), truth, w0, StandPassport{}, kMoscow);
    for (MeasurementRow& r : set.rows) r.J_mA += Eigen::Vector2d(noise(rng), noise(rng));
    const RateSpaceFit fit = FitRateSpace(set, StandPassport{}, kMoscow, fit_wh).at(0);
    const DenseRateFit dense = DenseRateSpace(set, StandPassport{}, fit_wh);
    EXPECT_EQ(fit.rank, fit_wh ? 9 : 8);
    ExpectParameters(fit.parameters, dense.p, 1e-8);
    for (size_t s = 0; s < fit.starts.size(); ++s)
      EXPECT_NEAR((fit.w0_deg_h[s] - dense.w0.at(fit.starts[s])).cwiseAbs().maxCoeff(), 0.0, 1e-8);
    // The noise is visible: not the truth.
    EXPECT_GT(std::fabs(fit.parameters.scale_deg_h_mA[kKx] - truth.scale_deg_h_mA[kKx]), 1e-6);
  }
}

TEST(RateSpaceFitUnit, WhIsRecoveredWhereThePlanSeesIt) {
  GyroParameters truth = test::Table2Gyro();
  truth.wh_deg_h_g2 = 0.05;
  const Truth t{truth, {{"s1", {-1.1, -0.9}}, {"s2", {-1.0, -0.8}}, {"s3", {0.4, 0.2}}}};
  const MeasurementSet set =
      test::SyntheticMeasurements(TiltedPlan(), truth, t.w0_deg_h, StandPassport{}, kMoscow);
  const RateSpaceFit with = FitRateSpace(set, StandPassport{}, kMoscow, true).at(0);
  EXPECT_EQ(with.unknowns, 9);
  EXPECT_EQ(with.rank, 9);
  EXPECT_TRUE(with.Determined());
  ExpectTruth(with, t, 1e-9);
  // Held at 0, the wh term lands elsewhere: not the truth.
  const RateSpaceFit without = FitRateSpace(set, StandPassport{}, kMoscow, false).at(0);
  EXPECT_EQ(without.unknowns, 8);
  EXPECT_EQ(without.parameters.wh_deg_h_g2, 0.0);
  double worst = 0.0;
  for (const ParameterInfo& info : kGyroParameterTable)
    worst = std::max(worst, std::fabs(without.parameters.Value(info) - truth.Value(info)));
  EXPECT_GT(worst, 1e-3);
  // The seed's plan alone does not see wh (n has no part both along z and in the plane).
  const MeasurementSet seed = ReadMeasurementsCsv(kExamples + "table2-ideal.csv");
  const RateSpaceFit blind = FitRateSpace(seed, StandPassport{}, kMoscow, true).at(0);
  EXPECT_EQ(blind.unknowns, 9);
  EXPECT_EQ(blind.rank, 8);
  EXPECT_FALSE(blind.Determined());
}

// One fit per gyro in order of first appearance, each with its starts in order of first
// appearance, from interleaved rows.
TEST(RateSpaceFitUnit, GyrosAndStartsInOrderOfFirstAppearance) {
  std::mt19937_64 rng(4);
  const GyroParameters pb = test::RandomGyro(rng), pa = test::RandomGyro(rng);
  std::vector<test::SyntheticPosition> plan = test::EightPositionPlan();
  for (test::SyntheticPosition& p : plan) p.start = p.start == "s1" ? "z1" : "a2";
  const Truth tb{pb, {{"z1", {0.5, -0.3}}, {"a2", {-0.2, 0.7}}}};
  const Truth ta{pa, {{"z1", {1.5, 1.3}}, {"a2", {-1.2, 0.1}}}};
  const MeasurementSet b = test::SyntheticMeasurements(plan, pb, tb.w0_deg_h, {}, kMoscow, "b");
  const MeasurementSet a = test::SyntheticMeasurements(plan, pa, ta.w0_deg_h, {}, kMoscow, "a");
  MeasurementSet both;
  for (size_t i = 0; i < plan.size(); ++i) {
    both.rows.push_back(b.rows[i]);
    both.rows.push_back(a.rows[i]);
  }
  const std::vector<RateSpaceFit> fits = FitRateSpace(both, StandPassport{}, kMoscow, false);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].gyro, "b");
  EXPECT_EQ(fits[1].gyro, "a");
  EXPECT_EQ(fits[0].starts, (std::vector<std::string>{"z1", "a2"}));
  ExpectTruth(fits[0], tb, 1e-9);
  ExpectTruth(fits[1], ta, 1e-9);
}

// |det K| > 1e-12 (|Kx| + |Ky|)^2.
TEST(RateSpaceFitUnit, ScaleInvertible) {
  auto with_k = [](double kx, double kxy, double kyx, double ky) {
    RateSpaceFit f;
    f.parameters.SetK((Eigen::Matrix2d() << kx, kxy, kyx, ky).finished());
    return f.ScaleInvertible();
  };
  EXPECT_TRUE(with_k(74.932, 1.502, -1.436, 74.437));
  EXPECT_FALSE(with_k(2.0, 4.0, 1.0, 2.0));          // det 0
  EXPECT_FALSE(with_k(1.0, 1.0, 1.0, 1.0 + 1e-13));  // det 1e-13 < 4e-12
  EXPECT_TRUE(with_k(1.0, 1.0, 1.0, 1.0 + 1e-10));   // det 1e-10 > 4e-12
  EXPECT_FALSE(with_k(std::nan(""), 0.0, 0.0, 1.0));
  EXPECT_FALSE(with_k(0.0, 0.0, 0.0, 0.0));
}

}  // namespace
}  // namespace dtg
