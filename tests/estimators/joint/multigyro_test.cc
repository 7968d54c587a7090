// 100 gyros sharing one stand, passport estimated: the fit must solve, recover the truth, and
// agree with the single-gyro solutions where it must: at the joint optimum each gyro's
// parameters are the optimum for that gyro alone with the passport held at the joint estimate
// (the cost separates once the shared angles are fixed), so a single-gyro fit with that passport
// must reproduce them to solver precision, on noisy data.
#include <gtest/gtest.h>

#include "dtg/estimators/joint/joint_estimator.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

TEST(JointMultiGyro, HundredGyrosShareOnePassport) {
  const Site site = MakeSite(55.75, 150.0);
  const auto plan = test::AzimuthPlan({0, 90, 180, 270});
  std::mt19937_64 rng(2026);
  const StandPassport truth =
      test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.05 * kDegToRad, rng);
  MeasurementSet set;
  set.source = "synthetic";
  std::vector<GyroParameters> gyros;
  for (int g = 0; g < 100; ++g) {
    gyros.push_back(test::RandomGyro(rng));
    MeasurementSet one =
        test::SyntheticMeasurements(plan, gyros.back(), test::RandomStartDrifts(plan, rng), truth,
                                    site, "g" + std::to_string(g));
    test::AddCurrentNoise(&one, 3e-4, rng);
    test::Append(&set, one);
  }
  JointOptions o;
  o.estimate_passport = true;
  const StandPassport priors = test::TiltPriorPassport(truth, 10.0 * kArcsecToRad);
  const CalibrationResult joint = JointCalibration(set, priors, site, o);
  ASSERT_EQ(joint.gyros.size(), 100u);
  EXPECT_EQ(joint.parameter_count, 100 * 24 + 24);
  EXPECT_EQ(joint.rank, joint.parameter_count);
  ASSERT_TRUE(joint.passport_deg.has_value());
  // With 100 gyros the gammas are determined far better than by one gyro: within 4 sigma.
  for (const auto& [label, a] : *joint.passport_deg)
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(std::abs(a[k].value - truth.positions.at(label).angles_rad[k] * kRadToDeg),
                4 * *a[k].sigma)
          << label << " " << k;

  // The passport the joint fit found, held: every gyro alone must give the same numbers.
  StandPassport found;
  for (const auto& [label, a] : *joint.passport_deg)
    found.positions[label].angles_rad = {a[0].value * kDegToRad, a[1].value * kDegToRad,
                                         a[2].value * kDegToRad};
  for (int g = 0; g < 100; g += 9) {
    MeasurementSet one;
    one.source = "one gyro";
    for (const MeasurementRow& r : set.rows)
      if (r.gyro == "g" + std::to_string(g)) one.rows.push_back(r);
    const CalibrationResult single = JointCalibration(one, found, site, JointOptions{});
    for (const char* n : {"Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"}) {
      const double a = joint.gyros[g].parameters.at(n).value;
      const double b = single.gyros[0].parameters.at(n).value;
      EXPECT_NEAR(a, b, 1e-6 * *single.gyros[0].parameters.at(n).sigma) << "g" << g << " " << n;
    }
    // And each gyro is within 4 sigma of its truth.
    EXPECT_LT(std::abs(joint.gyros[g].parameters.at("Kx").value - gyros[g].scale_deg_h_mA[kKx]),
              4 * *joint.gyros[g].parameters.at("Kx").sigma);
  }
}

}  // namespace
}  // namespace dtg
