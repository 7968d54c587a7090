// Every derivative the joint fit uses, against central finite differences (docs/developing.md rule
// 6), and the block-arrow covariance/observability analysis against a dense SVD and
// ceres::Covariance.
#include <ceres/covariance.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "dtg/estimators/joint/current_residual.h"
#include "dtg/estimators/observability/observability.h"
#include "dtg/units.h"
#include "estimators/observability/observability_fixtures.h"

namespace dtg {
namespace {

// Central differences of a cost function's residuals with respect to each block, step h per
// unit of the parameter's size; the error of the difference is O(h^2).
void CheckAgainstCentralDifferences(const ceres::CostFunction& f,
                                    std::vector<std::vector<double>> x, double tol) {
  const int m = f.num_residuals();
  const auto& sizes = f.parameter_block_sizes();
  std::vector<const double*> ptr;
  for (auto& b : x) ptr.push_back(b.data());
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jptr;
  for (size_t b = 0; b < sizes.size(); ++b) {
    jac[b].assign(m * sizes[b], 0.0);
    jptr.push_back(jac[b].data());
  }
  std::vector<double> r(m), rp(m), rm(m);
  ASSERT_TRUE(f.Evaluate(ptr.data(), r.data(), jptr.data()));
  for (size_t b = 0; b < sizes.size(); ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      const double x0 = x[b][k];
      const double h = 1e-6 * std::max(1.0, std::abs(x0));
      x[b][k] = x0 + h;
      ptr[b] = x[b].data();
      f.Evaluate(ptr.data(), rp.data(), nullptr);
      x[b][k] = x0 - h;
      f.Evaluate(ptr.data(), rm.data(), nullptr);
      x[b][k] = x0;
      for (int i = 0; i < m; ++i) {
        const double fd = (rp[i] - rm[i]) / (2 * h);
        const double an = jac[b][i * sizes[b] + k];
        EXPECT_NEAR(an, fd, tol * std::max(1.0, std::abs(fd)))
            << "block " << b << " parameter " << k << " residual " << i;
      }
    }
  }
}

// Two cost functions of the same blocks agree in residual and every Jacobian entry to 1e-10.
void ExpectSameResidualAndJacobian(const ceres::CostFunction& a, const ceres::CostFunction& b,
                                   std::vector<std::vector<double>> x) {
  const auto& sizes = a.parameter_block_sizes();
  const int m = a.num_residuals();
  std::vector<const double*> ptr;
  for (auto& blk : x) ptr.push_back(blk.data());
  std::vector<std::vector<double>> ja(sizes.size()), jb(sizes.size());
  std::vector<double*> pa, pb;
  for (size_t k = 0; k < sizes.size(); ++k) {
    ja[k].assign(m * sizes[k], 0.0);
    jb[k].assign(m * sizes[k], 0.0);
    pa.push_back(ja[k].data());
    pb.push_back(jb[k].data());
  }
  std::vector<double> ra(m), rb(m);
  ASSERT_TRUE(a.Evaluate(ptr.data(), ra.data(), pa.data()));
  ASSERT_TRUE(b.Evaluate(ptr.data(), rb.data(), pb.data()));
  for (int i = 0; i < m; ++i) EXPECT_NEAR(ra[i], rb[i], 1e-10 * std::max(1.0, std::abs(rb[i])));
  for (size_t k = 0; k < sizes.size(); ++k)
    for (size_t i = 0; i < ja[k].size(); ++i)
      EXPECT_NEAR(ja[k][i], jb[k][i], 1e-10 * std::max(1.0, std::abs(jb[k][i])))
          << "block " << k << " entry " << i;
}

TEST(WhitenedCurrentResidual, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d w_g(0, 8.4652, 12.4328);
  for (int trial = 0; trial < 50; ++trial) {
    const double theta = (trial % 3) * 45.0 * kDegToRad, phi = (trial % 8) * 45.0 * kDegToRad;
    const Eigen::Matrix3d A = SetPosition(theta, phi) * R3(u(rng) * kPi);
    const Eigen::Vector2d J_mA(0.1 * u(rng), 0.1 * u(rng));
    std::unique_ptr<ceres::CostFunction> f(
        WhitenedCurrentResidual::Create(A, w_g, J_mA, Eigen::Vector2d(1e3, 2e3)));
    std::vector<std::vector<double>> x = {
        {75 + 5 * u(rng), 2 * u(rng), 2 * u(rng), 74 + 5 * u(rng)},
        {2 * u(rng), 2 * u(rng), 0.3 * u(rng), 0.3 * u(rng)},
        {0.1 * u(rng)},
        {u(rng), u(rng)},
        {0.05 * u(rng), 0.05 * u(rng), 0.2 * u(rng)}};
    CheckAgainstCentralDifferences(*f, x, 1e-6);
    // And against Ceres' autodiff of the templated model, to round-off.
    std::unique_ptr<ceres::CostFunction> ad(
        WhitenedCurrentResidualAutoDiff::Create(A, w_g, J_mA, Eigen::Vector2d(1e3, 2e3)));
    ExpectSameResidualAndJacobian(*f, *ad, x);
  }
}

TEST(PriorAndGauge, JacobiansMatchCentralDifferences) {
  const AnglePriorResidual prior(kBeta, 1e-4, 4.8e-5);
  CheckAgainstCentralDifferences(prior, {{1e-4, 3e-4, -2e-3}}, 1e-7);
  const std::unique_ptr<AngleGaugeResidual> gauge(AngleGaugeResidual::Mean(3, kGamma, 1e-3));
  CheckAgainstCentralDifferences(*gauge, {{0.1, 0.2, 0.3}, {0.0, 0.1, -0.2}, {0.3, 0.0, 0.05}},
                                 1e-7);
  // A general inner constraint (weights on every component, a value).
  const AngleGaugeResidual tilt({{0.3, -0.1, 0.0}, {-0.5, 0.2, 0.1}, {0.4, 0.0, -0.6}}, 2e-4, 1e-6);
  CheckAgainstCentralDifferences(tilt, {{0.1, 0.2, 0.3}, {0.0, 0.1, -0.2}, {0.3, 0.0, 0.05}}, 1e-7);
}

TEST(ArrowAnalysis, FullRankSigmasEqualDenseInverse) {
  std::mt19937_64 rng(3);
  ArrowPartition part;
  Eigen::MatrixXd D;
  const ceres::CRSMatrix J = RandomArrow(6, 5, 4, 9, 2, rng, &part, &D);
  const JacobianAnalysis a = AnalyzeArrowJacobian(J, part, ArrowAnalysisOptions{});
  EXPECT_EQ(a.rank, D.cols());
  EXPECT_TRUE(a.directions.empty());
  const Eigen::MatrixXd cov = (D.transpose() * D).inverse();
  for (int c = 0; c < D.cols(); ++c) {
    ASSERT_TRUE(a.sigma[c].has_value());
    EXPECT_NEAR(*a.sigma[c], std::sqrt(cov(c, c)), 1e-9 * std::sqrt(cov(c, c)));
  }
}

TEST(ArrowAnalysis, RankAndNullDirectionsMatchDenseSvd) {
  std::mt19937_64 rng(5);
  ArrowPartition part;
  Eigen::MatrixXd D;
  RandomArrow(4, 3, 5, 6, 0, rng, &part, &D);
  // Make two exact null directions: shared column 1 = 2 * shared column 0 - local column 0 of
  // group 2 (mixes local and shared), and group 1's column 2 = its column 0 (local only).
  D.col(part.shared_begin + 1) =
      2.0 * D.col(part.shared_begin) - D.col(part.local_columns[2].first);
  D.col(part.local_columns[1].first + 2) = D.col(part.local_columns[1].first);
  const JacobianAnalysis a = AnalyzeArrowJacobian(ToCrs(D), part, ArrowAnalysisOptions{});
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(D);
  svd.setThreshold(1e-10);
  EXPECT_EQ(a.rank, svd.rank());
  EXPECT_EQ(a.rank, D.cols() - 2);
  EXPECT_EQ(CheckNullDirectionsAnnihilate(a, D), 2);
  // Columns that take part in a null direction have no sigma; the others do.
  EXPECT_FALSE(a.sigma[part.shared_begin + 1].has_value());
  EXPECT_FALSE(a.sigma[part.local_columns[1].first + 2].has_value());
  EXPECT_TRUE(a.sigma[part.local_columns[0].first].has_value());
}

// Independent check of the sigmas on a problem made with real residual blocks: ceres::Covariance
// (DENSE_SVD) must give the same diagonal as the arrow analysis.
TEST(ArrowAnalysis, AgreesWithCeresCovariance) {
  ceres::Problem problem;
  std::array<double, 4> scale = {75, 1.5, -1.4, 74};
  std::array<double, 4> gdrift = {2.05, 2.07, 0.28, 0.26};
  std::array<double, 1> wh = {0.0};
  std::array<double, 2> w0[2] = {{-1.1, -0.88}, {-1.1, -0.87}};
  std::vector<std::array<double, 3>> ang(8, {1e-5, -2e-5, 3e-4});
  const Eigen::Vector3d w_g(0, 8.4652, 12.4328);
  std::vector<double*> blocks = {scale.data(), gdrift.data(), w0[0].data(), w0[1].data()};
  for (int az = 0; az < 4; ++az)
    for (int p = 0; p < 8; ++p) {
      const Eigen::Matrix3d A =
          SetPosition(p < 4 ? 0.0 : kPi / 2, (p % 4) * kPi / 2) * R3(az * kPi / 2);
      problem.AddResidualBlock(
          WhitenedCurrentResidual::Create(A, w_g, Eigen::Vector2d(0.01 * p, 0.1),
                                          Eigen::Vector2d(1e4, 1e4)),
          nullptr, scale.data(), gdrift.data(), wh.data(), w0[p < 4 ? 0 : 1].data(), ang[p].data());
    }
  problem.SetParameterBlockConstant(wh.data());
  for (auto& a : ang) {
    blocks.push_back(a.data());
    for (int k = 0; k < 3; ++k)
      problem.AddResidualBlock(new AnglePriorResidual(k, 0.0, 5e-5), nullptr, a.data());
  }
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  ceres::CRSMatrix J;
  problem.Evaluate(eo, nullptr, nullptr, nullptr, &J);
  ArrowPartition part;
  part.local_columns = {{0, 12}};
  part.shared_begin = 12;
  part.shared_end = 36;
  const JacobianAnalysis a = AnalyzeArrowJacobian(J, part, ArrowAnalysisOptions{});
  EXPECT_EQ(a.rank, 36);

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (double* b : blocks) pairs.push_back({b, b});
  ASSERT_TRUE(cov.Compute(pairs, &problem));
  int col = 0;
  for (double* b : blocks) {
    const int n = problem.ParameterBlockSize(b);
    std::vector<double> c(n * n);
    cov.GetCovarianceBlock(b, b, c.data());
    for (int i = 0; i < n; ++i, ++col) {
      ASSERT_TRUE(a.sigma[col].has_value());
      EXPECT_NEAR(*a.sigma[col], std::sqrt(c[i * n + i]), 1e-7 * std::sqrt(c[i * n + i])) << col;
    }
  }
}

}  // namespace
}  // namespace dtg
