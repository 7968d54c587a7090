// dtg::Compensator against what it must invert and propagate: the forward model the simulators
// use (PredictCurrents_mA: the currents a steady gyro shows at a stand position), the rate's
// derivatives by central differences of the compensation itself, and the turn-on mean and its
// scatter computed here by hand.
#include "dtg/compensator.h"

#include <gtest/gtest.h>

#include <random>

#include "dtg/error.h"
#include "dtg/rotations.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

// A gyro with every parameter non-zero (wh too), three starts, and a random positive-definite
// covariance over every fitted parameter and w0.
CalibrationResult ResultWithCovariance(std::mt19937_64& rng) {
  CalibrationResult r;
  GyroCalibration g;
  g.id = "G1";
  GyroParameters p = RandomGyro(rng);
  p.wh_deg_h_g2 = 0.37;
  for (const ParameterInfo& info : kGyroParameterTable) g.parameters[info].value = p.Value(info);
  std::uniform_real_distribution<double> w0(-2.0, 2.0);
  for (const char* s : {"s1", "s2", "s3"}) {
    g.drift_deg_h[s][0].value = w0(rng);
    g.drift_deg_h[s][1].value = w0(rng);
  }
  for (const ParameterInfo& info : kGyroParameterTable) g.covariance_labels.push_back(info.name);
  for (const auto& [s, unused] : g.drift_deg_h)
    for (const ParameterInfo& info : kStartDriftTable)
      g.covariance_labels.push_back(std::string(info.name) + "[" + s + "]");
  const int n = static_cast<int>(g.covariance_labels.size());
  std::normal_distribution<double> normal;
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) A(i, k) = 0.01 * normal(rng);
  g.covariance = A * A.transpose() + 1e-4 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    const std::string& label = g.covariance_labels[static_cast<std::size_t>(i)];
    const double sigma = std::sqrt(g.covariance(i, i));
    if (label.find('[') == std::string::npos) {
      g.parameters[label].sigma = sigma;
    } else {
      const std::string start = label.substr(4, label.size() - 5);
      g.drift_deg_h[start][label[2] == 'x' ? 0 : 1].sigma = sigma;
    }
  }
  r.gyros.push_back(g);
  return r;
}

TEST(Compensator, InvertsTheForwardModelAtEveryPosition) {
  std::mt19937_64 rng(11);
  const CalibrationResult r = ResultWithCovariance(rng);
  const Compensator c(r, "r.json");
  const GyroParameters p = r.gyros[0].Values();
  const Site site = MakeSite(55.75, 150.0);
  std::uniform_real_distribution<double> angle(-0.5 * kDegToRad, 0.5 * kDegToRad);
  for (const double theta_deg : {0.0, 45.0, 90.0, -45.0, 135.0})
    for (const double phi_deg : {0.0, 45.0, 90.0, 180.0, 270.0}) {
      const std::array<double, 3> e = {angle(rng), angle(rng), angle(rng)};
      const Mat3<double> At = CaseFromGeo(theta_deg * kDegToRad, phi_deg * kDegToRad,
                                          30.0 * kDegToRad, e[0], e[1], e[2]);
      const CaseInputs<double> in = CaseInputsOf(At, site.EarthRate_g_deg_h());
      for (const std::string& start : c.starts()) {
        const std::array<Estimate, 2>& w0e = r.gyros[0].drift_deg_h.at(start);
        const double w0[2] = {w0e[0].value, w0e[1].value};
        const Eigen::Vector2d J = PredictCurrents_mA(
            p.scale_deg_h_mA.data(), p.gdrift_deg_h_g.data(), p.wh_deg_h_g2, w0, in);
        const Eigen::Vector3d n =
            SpecificForceAtPosition_g(theta_deg * kDegToRad, phi_deg * kDegToRad, e);
        EXPECT_LT((n - in.n_c_g).norm(), 1e-15);  // the base azimuth leaves n as it is
        const CompensatedRate w = c.Rate(J, n, c.StartDrift(start));
        for (int a = 0; a < 2; ++a)
          EXPECT_NEAR(w.w_deg_h(a), in.w_c_deg_h(a), 1e-12 * (1 + std::abs(in.w_c_deg_h(a))))
              << theta_deg << " " << phi_deg << " " << start;
      }
    }
}

TEST(Compensator, SpecificForceOfTheSeedsPlan) {
  // docs/physics.md section 8: (nx, ny, nz) of the ideal stand.
  const std::array<double, 3> ideal{};
  struct Case {
    double theta, phi, nx, ny, nz;
  };
  for (const Case& k : {Case{0, 0, 0, 0, 1}, Case{0, 270, 0, 0, 1}, Case{90, 0, 0, 1, 0},
                        Case{90, 90, 1, 0, 0}, Case{90, 180, 0, -1, 0}, Case{90, 270, -1, 0, 0}}) {
    const Eigen::Vector3d n =
        SpecificForceAtPosition_g(k.theta * kDegToRad, k.phi * kDegToRad, ideal);
    EXPECT_NEAR(n(0), k.nx, 1e-15);
    EXPECT_NEAR(n(1), k.ny, 1e-15);
    EXPECT_NEAR(n(2), k.nz, 1e-15);
  }
}

// The rate of `r` with value number `k` of the covariance's labels moved by `h`.
Eigen::Vector2d RateMoved(CalibrationResult r, int k, double h, const Eigen::Vector2d& J,
                          const Eigen::Vector3d& n, const std::string& start) {
  GyroCalibration& g = r.gyros[0];
  const std::string label = g.covariance_labels[static_cast<std::size_t>(k)];
  if (label.find('[') == std::string::npos)
    g.parameters[label].value += h;
  else
    g.drift_deg_h[label.substr(4, label.size() - 5)][label[2] == 'x' ? 0 : 1].value += h;
  const Compensator c(r, "r.json");
  return c.Rate(J, n, start.empty() ? c.MeanDrift() : c.StartDrift(start)).w_deg_h;
}

TEST(Compensator, CovarianceIsTheResultsPropagatedByCentralDifferences) {
  std::mt19937_64 rng(5);
  const CalibrationResult r = ResultWithCovariance(rng);
  const Compensator c(r, "r.json");
  EXPECT_EQ(c.covariance_source(), ParameterCovarianceSource::kFull);
  const Eigen::Vector2d J(0.11, -0.07);
  const Eigen::Vector3d n = SpecificForceAtPosition_g(0.7, 2.1, {0.01, -0.02, 0.005});
  const int m = static_cast<int>(r.gyros[0].covariance_labels.size());
  for (const std::string start : {"s2", ""}) {
    Eigen::MatrixXd G(2, m);
    for (int k = 0; k < m; ++k)
      G.col(k) = (RateMoved(r, k, 1e-3, J, n, start) - RateMoved(r, k, -1e-3, J, n, start)) / 2e-3;
    Eigen::Matrix2d expected = G * r.gyros[0].covariance * G.transpose();
    if (start.empty()) {
      // A new turn-on: the starts' scatter about their mean (n - 1), by hand.
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& [s, w] : r.gyros[0].drift_deg_h)
        mean += Eigen::Vector2d(w[0].value, w[1].value) / 3;
      Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
      for (const auto& [s, w] : r.gyros[0].drift_deg_h) {
        const Eigen::Vector2d d = Eigen::Vector2d(w[0].value, w[1].value) - mean;
        scatter += d * d.transpose() / 2;
      }
      expected += scatter;
      EXPECT_LT((c.W0_deg_h(c.MeanDrift()) - mean).norm(), 1e-15);
    }
    const CompensatedRate w = c.Rate(J, n, start.empty() ? c.MeanDrift() : c.StartDrift(start));
    ASSERT_TRUE(w.cov_deg2_h2);
    EXPECT_LT((*w.cov_deg2_h2 - expected).norm(), 1e-9 * expected.norm()) << start;
  }
}

TEST(Compensator, SigmasOnlyGiveTheDiagonalAndNoSigmasNoCovariance) {
  std::mt19937_64 rng(3);
  CalibrationResult r = ResultWithCovariance(rng);
  const Compensator full(r, "r.json");
  r.gyros[0].covariance.resize(0, 0);
  r.gyros[0].covariance_labels.clear();
  const Compensator diagonal(r, "r.json");
  EXPECT_EQ(diagonal.covariance_source(), ParameterCovarianceSource::kDiagonal);
  ASSERT_EQ(diagonal.covariance_labels(), full.covariance_labels());
  for (int i = 0; i < diagonal.covariance().rows(); ++i)
    EXPECT_DOUBLE_EQ(diagonal.covariance()(i, i), full.covariance()(i, i));
  r.gyros[0].parameters["Kx"].sigma.reset();
  const Compensator none(r, "r.json");
  EXPECT_EQ(none.covariance_source(), ParameterCovarianceSource::kNone);
  EXPECT_FALSE(none.Rate({0.1, 0.1}, {0, 0, 1}, none.StartDrift("s1")).cov_deg2_h2);
}

TEST(Compensator, AStartTheResultDoesNotHaveNamesTheTurnOnMean) {
  std::mt19937_64 rng(2);
  const Compensator c(ResultWithCovariance(rng), "r.json");
  try {
    c.StartDrift("s9");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "apply.start");
    EXPECT_NE(std::string(e.what()).find("s1, s2, s3"), std::string::npos) << e.what();
    ASSERT_EQ(e.facts().remedies.size(), 1u);
    EXPECT_EQ(e.facts().remedies[0].field, "w0");
    EXPECT_EQ(e.facts().remedies[0].value, "mean");
  }
}

TEST(Compensator, SeveralGyrosNeedOneNamed) {
  std::mt19937_64 rng(4);
  CalibrationResult r = ResultWithCovariance(rng);
  r.gyros.push_back(r.gyros[0]);
  r.gyros[1].id = "G2";
  EXPECT_EQ(Compensator(r, "r.json", "G2").gyro().id, "G2");
  try {
    Compensator(r, "r.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "calibration.gyro");
    EXPECT_NE(std::string(e.what()).find("G1, G2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dtg::test
