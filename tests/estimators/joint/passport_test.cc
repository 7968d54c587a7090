// Passport recovery and the observability facts of docs/physics.md section 11, checked on simulated
// stands with the truth known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dtg/error.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

const Site kSite = MakeSite(55.75, 150.0);
constexpr double kNoise_mA = 2e-4;  // ~0.015 deg/h on a 75 deg/h/mA gyro

JointOptions EstimatePassport() {
  JointOptions o;
  o.estimate_passport = true;
  return o;
}

// 8 positions x 4 base azimuths, 10-arcsec tilt priors: full rank, and every angle within 4 sigma
// of the truth (also the gamma, whose gauge is mean gamma = 0 in truth and estimate).
TEST(JointPassport, FourAzimuthsWithTiltPriorsRecoversEveryAngle) {
  const auto plan = test::AzimuthPlan({0, 90, 180, 270});
  int worst_trial = -1;
  double worst_z = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    std::mt19937_64 rng(100 + trial);
    const StandPassport truth =
        test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.05 * kDegToRad, rng);
    const GyroParameters gyro = test::RandomGyro(rng);
    MeasurementSet set =
        test::SyntheticMeasurements(plan, gyro, test::RandomStartDrifts(plan, rng), truth, kSite);
    test::AddCurrentNoise(&set, kNoise_mA, rng);
    const CalibrationResult r = JointCalibration(
        set, test::TiltPriorPassport(truth, 10.0 * kArcsecToRad), kSite, EstimatePassport());
    EXPECT_EQ(r.rank, r.parameter_count);
    EXPECT_EQ(r.parameter_count, 8 + 2 * 8 + 24);
    for (const UnobservableDirection& d : r.unobservable)
      EXPECT_GE(d.relative_singular_value, 1e-8);
    ASSERT_TRUE(r.passport_deg.has_value());
    for (const auto& [label, est] : *r.passport_deg)
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(est[k].sigma.has_value());
        const double z =
            (est[k].value - truth.positions.at(label).angles_rad[k] * kRadToDeg) / *est[k].sigma;
        EXPECT_LT(std::abs(z), 4.0) << "trial " << trial << " " << label << " angle " << k;
        if (std::abs(z) > worst_z) {
          worst_z = std::abs(z);
          worst_trial = trial;
        }
      }
    // The gyro's scale factors come out too (within 4 sigma).
    const GyroCalibration& g = r.gyros[0];
    EXPECT_LT(std::abs(g.parameters.at("Kx").value - gyro.scale_deg_h_mA[kKx]),
              4 * *g.parameters.at("Kx").sigma);
  }
  RecordProperty("worst_abs_z",
                 std::to_string(worst_z) + " in trial " + std::to_string(worst_trial));
}

// Without priors the same plan lacks 4 directions besides the mean gamma: the common tilts
// (alpha, beta) of each theta group are absorbed by the w0 of the starts at first order
// (docs/physics.md section 11) and barely seen at the second (relative singular value ~2e-5). The
// fit holds them by inner constraints: the passport's angles are relative to each group's mean.
TEST(JointPassport, FourAzimuthsWithoutPriorsHoldsTheFourGroupTilts) {
  const auto plan = test::AzimuthPlan({0, 90, 180, 270});
  std::mt19937_64 rng(9);
  const StandPassport truth = test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.0, rng);
  const MeasurementSet set = test::SyntheticMeasurements(
      plan, test::Table2Gyro(), test::RandomStartDrifts(plan, rng), truth, kSite);
  const CalibrationResult r = JointCalibration(set, StandPassport{}, kSite, EstimatePassport());
  // The four weak directions (the alpha and beta common to each start's positions, which w0
  // absorbs) are held by inner constraints, with the mean gamma: nothing is left weak.
  EXPECT_TRUE(r.unobservable.empty());
  ASSERT_EQ(r.details.inner_constraints.size(), 5u);
  // Each held tilt: one component over the four labels of one start, weights 1/2 (unit norm).
  std::map<std::string, std::vector<std::string>> groups;  // by theta group (the label's digit)
  for (const auto& [label, e] : truth.positions) groups[label.substr(0, 1)].push_back(label);
  for (size_t i = 1; i < 5; ++i) {
    int nonzero = 0;
    for (const auto& [label, w] : r.details.inner_constraints[i].weights)
      for (int k = 0; k < 3; ++k)
        if (std::fabs(w[k]) > 1e-9) {
          EXPECT_NEAR(std::fabs(w[k]), 0.5, 1e-9) << label;
          EXPECT_NE(k, kGamma);
          ++nonzero;
        }
    EXPECT_EQ(nonzero, 4) << i;
  }
  // Noise-free rows: the estimate is the truth less its group means of alpha and beta (and its
  // mean gamma, 0 by construction), to second order in the 10-arcsec angles.
  for (const auto& [group, labels] : groups)
    for (int k : {kAlpha, kBeta}) {
      double mean = 0.0;
      for (const std::string& l : labels) mean += truth.positions.at(l).angles_rad[k] / 4;
      for (const std::string& l : labels)
        EXPECT_NEAR(r.passport_deg->at(l)[k].value * kDegToRad,
                    truth.positions.at(l).angles_rad[k] - mean, 0.01 * kArcsecToRad)
            << l << " " << k;
    }
}

// The seed's plan (one azimuth, one mounting): 36 unknowns from 16 equations. Asked to estimate
// the passport, the fit must refuse (exit 3) and, when allowed, list the lost directions.
TEST(JointPassport, SeedPlanIsReportedUnobservable) {
  const auto plan = test::EightPositionPlan();
  std::mt19937_64 rng(4);
  const StandPassport truth = test::RandomPassport(plan, 0.01, rng);
  const MeasurementSet set = test::SyntheticMeasurements(
      plan, test::Table2Gyro(), test::RandomStartDrifts(plan, rng), truth, kSite);
  try {
    JointCalibration(set, truth, kSite, EstimatePassport());
    FAIL() << "expected unanswerable";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
    EXPECT_NE(std::string(e.what()).find("alpha["), std::string::npos) << e.what();
  }
  JointOptions o = EstimatePassport();
  o.allow_unobservable = true;
  const CalibrationResult r = JointCalibration(set, truth, kSite, o);
  EXPECT_EQ(r.parameter_count, 8 + 4 + 24);
  // 16 equations; the mean-gamma gauge adds one: rank at most 17.
  EXPECT_LE(r.rank, 17);
  int nulls = 0;
  for (const UnobservableDirection& d : r.unobservable) nulls += d.relative_singular_value < 1e-8;
  EXPECT_EQ(nulls, r.parameter_count - r.rank);
}

// The null space of the seed's plan is reported in a readable basis: docs/physics.md section 11
// says a tilt common to all positions of one start is absorbed by that start's w0, so among the
// null directions there must be, for each start and each tilt angle, one that moves the four
// positions' angle and one w0 of that start, and nothing else significantly (a direction also
// names the parameters it moves by less than a tenth, which then have no sigma either: with K's
// cross terms the other tilt of the start comes along at ~1 %).
TEST(JointPassport, SeedPlanNullDirectionsNameTheCommonTiltOfEachStart) {
  const auto plan = test::EightPositionPlan();
  std::mt19937_64 rng(5);
  const MeasurementSet set = test::SyntheticMeasurements(
      plan, test::Table2Gyro(), test::RandomStartDrifts(plan, rng), StandPassport{}, kSite);
  JointOptions o = EstimatePassport();
  o.allow_unobservable = true;
  const CalibrationResult r = JointCalibration(set, StandPassport{}, kSite, o);
  for (const char* group : {"1", "2"})
    for (const char* angle : {"alpha", "beta"}) {
      const std::string start = std::string("s") + group;
      bool found = false;
      for (const UnobservableDirection& d : r.unobservable) {
        if (d.relative_singular_value >= 1e-8) continue;
        double largest = 0.0;
        for (double w : d.weights) largest = std::max(largest, std::abs(w));
        std::vector<std::string> significant;
        for (size_t k = 0; k < d.parameters.size(); ++k)
          if (std::abs(d.weights[k]) >= 0.1 * largest) significant.push_back(d.parameters[k]);
        if (significant.size() != 5) continue;
        int angles = 0, w0 = 0;
        for (const std::string& p : significant) {
          for (const char* letter : {"A", "B", "C", "D"})
            angles += p == std::string(angle) + "[" + group + letter + "]";
          w0 += p == "w0x[" + start + "]" || p == "w0y[" + start + "]";
        }
        found = found || (angles == 4 && w0 == 1);
      }
      EXPECT_TRUE(found) << "no null direction of " << angle << " over group " << group
                         << " with a w0 of " << start;
    }
}

// A parameter the data do not determine has no sigma, and a null direction names it: the
// seed's plan with 10-arcsec tilt priors leaves the gammas' directions, which drag K, Wn and w0
// along by a few per cent (the plan report's "unobservable" parameters, issue 25). Conversely a
// parameter named in a null direction has no sigma.
TEST(JointPassport, EveryParameterWithoutSigmaIsNamedInANullDirection) {
  const auto plan = test::EightPositionPlan();
  std::mt19937_64 rng(6);
  const StandPassport truth = test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.0, rng);
  MeasurementSet set = test::SyntheticMeasurements(
      plan, test::Table2Gyro(), test::RandomStartDrifts(plan, rng), truth, kSite);
  test::AddCurrentNoise(&set, kNoise_mA, rng);
  JointOptions o = EstimatePassport();
  o.allow_unobservable = true;
  const CalibrationResult r =
      JointCalibration(set, test::TiltPriorPassport(truth, 10.0 * kArcsecToRad), kSite, o);
  std::set<std::string> named;
  for (const UnobservableDirection& d : r.unobservable)
    if (d.relative_singular_value < o.null_threshold)
      named.insert(d.parameters.begin(), d.parameters.end());
  ASSERT_FALSE(named.empty());
  std::set<std::string> without_sigma;
  const GyroCalibration& g = r.gyros[0];
  for (const ParameterEstimates::ConstEntry& e : g.parameters.Entries())
    if (e.estimate.fitted && !e.estimate.sigma) without_sigma.insert(e.info.name);
  for (const auto& [start, w0] : g.drift_deg_h)
    for (const ParameterInfo& info : kStartDriftTable)
      if (!w0[info.index].sigma) without_sigma.insert(std::string(info.name) + "[" + start + "]");
  ASSERT_TRUE(r.passport_deg.has_value());
  for (const auto& [label, a] : *r.passport_deg)
    for (const ParameterInfo& info : kAngleTable)
      if (!a[info.index].sigma) without_sigma.insert(std::string(info.name) + "[" + label + "]");
  EXPECT_EQ(named, without_sigma);
  // Among them Kx, whose weight is below a tenth of every direction's largest.
  EXPECT_TRUE(named.count("Kx"));
}

// wh needs tilted positions: on the seed's plan nx*nz = ny*nz = 0 everywhere, so --fit-wh is
// exactly unobservable there; adding theta = 45 deg positions makes it observable and recovered.
TEST(JointPassport, WhNeedsTiltedPositions) {
  std::mt19937_64 rng(21);
  GyroParameters gyro = test::Table2Gyro();
  gyro.wh_deg_h_g2 = 0.5;
  JointOptions o;
  o.fit_wh = true;
  auto plan = test::EightPositionPlan();
  MeasurementSet seed = test::SyntheticMeasurements(plan, gyro, test::RandomStartDrifts(plan, rng),
                                                    StandPassport{}, kSite);
  try {
    JointCalibration(seed, StandPassport{}, kSite, o);
    FAIL() << "expected unanswerable";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wh"), std::string::npos) << e.what();
  }
  for (int k = 0; k < 4; ++k)
    plan.push_back({"3" + std::string(1, "ABCD"[k]), "s3", 45.0, 90.0 * k});
  MeasurementSet tilted = test::SyntheticMeasurements(
      plan, gyro, test::RandomStartDrifts(plan, rng), StandPassport{}, kSite);
  const CalibrationResult r = JointCalibration(tilted, StandPassport{}, kSite, o);
  EXPECT_NEAR(r.gyros[0].parameters.at("wh").value, 0.5, 1e-9);
  EXPECT_TRUE(r.gyros[0].parameters.at("wh").fitted);
}

}  // namespace
}  // namespace dtg
