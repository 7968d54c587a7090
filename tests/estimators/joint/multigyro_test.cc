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

// One gyro's session on `plan` over the stand `truth`: random start drifts, current noise
// 3e-4 mA (the draws in this order, so that a seed gives the same set).
MeasurementSet NoisyGyroSession(const std::vector<test::SyntheticPosition>& plan,
                                const GyroParameters& gyro, const StandPassport& truth,
                                const Site& site, const std::string& id, std::mt19937_64& rng) {
  MeasurementSet one =
      test::SyntheticMeasurements(plan, gyro, test::RandomStartDrifts(plan, rng), truth, site, id);
  test::AddCurrentNoise(&one, 3e-4, rng);
  return one;
}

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
    test::Append(&set,
                 NoisyGyroSession(plan, gyros.back(), truth, site, "g" + std::to_string(g), rng));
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

// The two layouts of the joint problem (JointOptions::max_starts_per_gyro_block: one parameter
// block per gyro, its rows stacked per position, or one block per start) are the same least
// squares problem; so are 1 and 2 threads (the observability analysis splits its work in fixed
// chunks). Each configuration the layout code treats apart is covered: wh held or fitted, a
// robust loss (a residual block per row), the drift walk (one GLS block per start, several angle
// blocks). Agreement to 1e-7 sigma is solver precision, not a loose match: a wrong column, block
// or stacking moves values by sigmas and changes the sigmas themselves.
TEST(JointMultiGyro, OneBlockPerGyroIsTheSameFitAsOneBlockPerStart) {
  const Site site = MakeSite(55.75, 150.0);
  // The seed plan at four azimuths and a start at theta = 45 deg at each (3A..3D): the tilted
  // start determines wh, which the seed's positions leave nearly free (sigma ~1e5 deg/h/g^2,
  // where round-off alone moves the sigmas near it by a few 1e-7).
  auto plan = test::AzimuthPlan({0, 90, 180, 270});
  for (int a = 0; a < 4; ++a)
    for (int k = 0; k < 4; ++k)
      plan.push_back(
          {std::string("3") + "ABCD"[k], "t45a" + std::to_string(a), 45.0, 90.0 * k, 90.0 * a});
  std::mt19937_64 rng(77);
  const StandPassport truth =
      test::GaugedRandomPassport(plan, 10.0 * kArcsecToRad, 0.05 * kDegToRad, rng);
  MeasurementSet set;
  set.source = "synthetic";
  std::map<std::string, Eigen::Matrix2d> K;
  for (int g = 0; g < 12; ++g) {
    GyroParameters p = test::RandomGyro(rng);
    p.wh_deg_h_g2 = 0.02 * g;
    const std::string id = "g" + std::to_string(g);
    MeasurementSet one = NoisyGyroSession(plan, p, truth, site, id, rng);
    std::map<std::string, int> index_in_start;
    for (MeasurementRow& r : one.rows) {
      r.t_start_s = 30.0 + 100.0 * index_in_start[r.start]++;
      r.duration_s = 60.0;
    }
    test::Append(&set, one);
    K[id] = p.K();
  }
  const StandPassport priors = test::TiltPriorPassport(truth, 10.0 * kArcsecToRad);
  struct Config {
    const char* name;
    bool fit_wh;
    JointLoss loss;
    double walk;
  };
  for (const Config& c : {Config{"held wh", false, JointLoss::kNone, 0.0},
                          Config{"fitted wh", true, JointLoss::kNone, 0.0},
                          Config{"huber", false, JointLoss::kHuber, 0.0},
                          Config{"walk", true, JointLoss::kNone, 0.1}}) {
    JointOptions o;
    o.estimate_passport = true;
    o.fit_wh = c.fit_wh;
    o.loss = c.loss;
    o.drift_walk_deg_h_rth = c.walk;
    o.walk_K_deg_h_mA = K;
    JointOptions per_start = o;
    per_start.max_starts_per_gyro_block = 0;
    JointOptions two_threads = o;
    two_threads.num_threads = 2;
    const CalibrationResult a = JointCalibration(set, priors, site, per_start);
    for (const CalibrationResult& b : {JointCalibration(set, priors, site, o),
                                       JointCalibration(set, priors, site, two_threads)}) {
      EXPECT_EQ(a.rank, b.rank) << c.name;
      EXPECT_EQ(a.parameter_count, b.parameter_count) << c.name;
      EXPECT_EQ(a.dof, b.dof) << c.name;
      if (c.walk > 0) EXPECT_EQ(b.details.walk_covariance_starts.value_or(0), 12 * 12);
      if (a.chi2) EXPECT_NEAR(*a.chi2, *b.chi2, 1e-9 * *a.chi2) << c.name;
      ASSERT_EQ(a.gyros.size(), b.gyros.size());
      for (size_t g = 0; g < a.gyros.size(); ++g) {
        for (const ParameterEstimates::ConstEntry& entry : a.gyros[g].parameters.Entries()) {
          const std::string name = entry.info.name;
          const Estimate& e = entry.estimate;
          const Estimate& f = b.gyros[g].parameters.at(name);
          ASSERT_EQ(e.fitted, f.fitted) << c.name << " " << name;
          if (!e.fitted) continue;
          EXPECT_NEAR(e.value, f.value, 1e-7 * *e.sigma) << c.name << " g" << g << " " << name;
          EXPECT_NEAR(*e.sigma, *f.sigma, 1e-7 * *e.sigma) << c.name << " g" << g << " " << name;
        }
        for (const auto& [start, w0] : a.gyros[g].drift_deg_h)
          for (int k = 0; k < 2; ++k) {
            const Estimate& f = b.gyros[g].drift_deg_h.at(start)[k];
            EXPECT_NEAR(w0[k].value, f.value, 1e-7 * *w0[k].sigma) << c.name << " " << start;
            EXPECT_NEAR(*w0[k].sigma, *f.sigma, 1e-7 * *w0[k].sigma) << c.name << " " << start;
          }
      }
      for (const auto& [label, angles] : *a.passport_deg)
        for (int k = 0; k < 3; ++k) {
          const Estimate& f = b.passport_deg->at(label)[k];
          EXPECT_NEAR(angles[k].value, f.value, 1e-7 * *angles[k].sigma) << c.name << " " << label;
          EXPECT_NEAR(*angles[k].sigma, *f.sigma, 1e-7 * *angles[k].sigma) << c.name;
        }
      EXPECT_LT((a.passport_covariance_rad2 - b.passport_covariance_rad2).norm(),
                1e-7 * a.passport_covariance_rad2.norm())
          << c.name;
    }
  }
}

}  // namespace
}  // namespace dtg
