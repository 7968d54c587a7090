// Unit tests of the sparse Jacobian writer (dtg/estimators/joint/problem_jacobian.h) on a small
// problem of the joint fit's own residual kinds (per-row currents, a gyro's single block, angle
// priors, the mean-gamma gauge): the matrix against central differences of the residual blocks
// and against ceres::Problem::Evaluate's dense-per-block CRS, the cost against Ceres', rows and
// columns in the caller's orders, no explicit zeros, held blocks without columns, and the
// refusals (a loss function, a manifold).
#include "dtg/estimators/joint/problem_jacobian.h"

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <map>
#include <memory>

#include "dtg/estimators/joint/current_residual.h"
#include "dtg/estimators/joint/gyro_block_residual.h"
#include "dtg/units.h"

namespace dtg {
namespace {

const Eigen::Vector3d kWg(0, 8.4652, 12.4328);

Eigen::MatrixXd Dense(const ceres::CRSMatrix& J) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int i = 0; i < J.num_rows; ++i)
    for (int k = J.rows[i]; k < J.rows[i + 1]; ++k) D(i, J.cols[k]) += J.values[k];
  return D;
}

// Gyro A with separate blocks (scale, gdrift, wh held, one w0 per start) over four positions;
// gyro B in one block [scale | gdrift | w0 s0 | w0 s1] with wh held; both see the same four
// angle blocks, which carry tilt priors and the gauge.
struct SmallProblem {
  std::array<double, 4> scale = {75, 1.5, -1.4, 74};
  std::array<double, 4> gdrift = {2.05, 2.07, 0.28, 0.26};
  std::array<double, 1> wh = {0.0};
  std::array<std::array<double, 2>, 2> w0 = {{{-1.1, -0.88}, {-1.0, -0.87}}};
  std::array<double, 12> gyro_b = {74, -1.2, 1.3, 76, 1.9, 2.2, -0.3, 0.1, 0.5, 0.6, -0.4, 0.3};
  double held_wh_b = 0.02;
  std::array<std::array<double, 3>, 4> angles = {
      {{1e-4, -2e-4, 3e-3}, {2e-5, 1e-4, -1e-3}, {-1e-4, 5e-5, -2e-3}, {3e-5, 2e-5, 0.0}}};
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> ids;

  SmallProblem() {
    const double theta[4] = {0, 0, kPi / 2, kPi / 4}, phi[4] = {0, kPi, kPi / 2, 1.5 * kPi};
    for (int p = 0; p < 4; ++p) {
      const Eigen::Matrix3d A = SetPosition(theta[p], phi[p]) * R3(0.3 * p);
      const Eigen::Vector2d J(0.01 * p - 0.02, 0.1 - 0.03 * p);
      ids.push_back(problem.AddResidualBlock(WhitenedCurrentResidual::Create(A, kWg, J, {5e3, 4e3}),
                                             nullptr, scale.data(), gdrift.data(), wh.data(),
                                             w0[p / 2].data(), angles[p].data()));
    }
    problem.SetParameterBlockConstant(wh.data());
    std::vector<GyroTerm> terms;
    for (int p = 0; p < 4; ++p) {
      GyroTerm t;
      t.inner.reset(WhitenedCurrentResidual::Create(SetPosition(theta[p], phi[p]), kWg,
                                                    Eigen::Vector2d(0.02, -0.01 * p), {5e3, 5e3}));
      t.start = p % 2;
      t.angle_slots = {p};
      terms.push_back(std::move(t));
    }
    GyroBlockLayout layout;
    layout.size = 12;
    layout.w0_begin = 8;
    layout.held_wh = &held_wh_b;
    ids.push_back(problem.AddResidualBlock(
        new GyroBlockResidual(std::move(terms), layout, 4), nullptr,
        {gyro_b.data(), angles[0].data(), angles[1].data(), angles[2].data(), angles[3].data()}));
    for (int p = 0; p < 4; ++p)
      for (int k = 0; k < 2; ++k)
        ids.push_back(problem.AddResidualBlock(new AnglePriorResidual(k, 0.0, 1e-4), nullptr,
                                               angles[p].data()));
    ids.push_back(problem.AddResidualBlock(
        AngleGaugeResidual::Mean(4, kGamma, 1e-6), nullptr,
        {angles[0].data(), angles[1].data(), angles[2].data(), angles[3].data()}));
  }

  std::vector<double*> Variables() {
    std::vector<double*> v = {angles[2].data(), gyro_b.data(),    scale.data(),
                              gdrift.data(),    w0[0].data(),     w0[1].data(),
                              angles[0].data(), angles[1].data(), angles[3].data()};
    return v;
  }

  // The residuals of `blocks`, stacked, at the problem's current values.
  std::vector<double> Residuals(const std::vector<ceres::ResidualBlockId>& blocks) {
    std::vector<double> out;
    std::vector<double*> params;
    for (ceres::ResidualBlockId id : blocks) {
      const ceres::CostFunction* f = problem.GetCostFunctionForResidualBlock(id);
      problem.GetParameterBlocksForResidualBlock(id, &params);
      std::vector<const double*> p(params.begin(), params.end());
      std::vector<double> r(f->num_residuals());
      EXPECT_TRUE(f->Evaluate(p.data(), r.data(), nullptr));
      out.insert(out.end(), r.begin(), r.end());
    }
    return out;
  }

  // Columns of `variables` by central differences of the stacked residuals.
  Eigen::MatrixXd CentralDifferences(const std::vector<ceres::ResidualBlockId>& blocks,
                                     const std::vector<double*>& variables) {
    std::vector<std::pair<double*, int>> columns;
    for (double* b : variables)
      for (int k = 0; k < problem.ParameterBlockSize(b); ++k) columns.push_back({b, k});
    const int m = static_cast<int>(Residuals(blocks).size());
    Eigen::MatrixXd D(m, static_cast<int>(columns.size()));
    for (size_t c = 0; c < columns.size(); ++c) {
      double& x = columns[c].first[columns[c].second];
      const double x0 = x, h = 1e-6 * std::max(1.0, std::abs(x0));
      x = x0 + h;
      const std::vector<double> rp = Residuals(blocks);
      x = x0 - h;
      const std::vector<double> rm = Residuals(blocks);
      x = x0;
      for (int i = 0; i < m; ++i) D(i, c) = (rp[i] - rm[i]) / (2 * h);
    }
    return D;
  }
};

TEST(ProblemJacobianUnit, MatchesCentralDifferencesAndCeres) {
  SmallProblem s;
  std::vector<ceres::ResidualBlockId> order(s.ids.rbegin(), s.ids.rend());
  const std::vector<double*> vars = s.Variables();
  double cost = 0.0;
  ceres::CRSMatrix J;
  ASSERT_TRUE(EvaluateSparseJacobian(s.problem, order, vars, &cost, &J));
  // 4 x 2 + 4 x 2 + 8 + 1 rows; 3 + 12 + 4 + 4 + 2 + 2 + 3 x 3 columns (wh not listed).
  EXPECT_EQ(J.num_rows, 25);
  EXPECT_EQ(J.num_cols, 36);
  ASSERT_EQ(J.rows.size(), 26u);
  EXPECT_EQ(J.cols.size(), J.values.size());
  const Eigen::MatrixXd got = Dense(J);
  const Eigen::MatrixXd fd = s.CentralDifferences(order, vars);
  for (int i = 0; i < got.rows(); ++i)
    for (int c = 0; c < got.cols(); ++c)
      EXPECT_NEAR(got(i, c), fd(i, c), 1e-6 * std::max(1.0, std::abs(fd(i, c))))
          << "row " << i << " column " << c;
  // Ceres' own evaluation of the same rows and columns.
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = order;
  eo.parameter_blocks = vars;
  double ceres_cost = 0.0;
  ceres::CRSMatrix Jc;
  ASSERT_TRUE(s.problem.Evaluate(eo, &ceres_cost, nullptr, nullptr, &Jc));
  const Eigen::MatrixXd want = Dense(Jc);
  ASSERT_EQ(want.rows(), got.rows());
  ASSERT_EQ(want.cols(), got.cols());
  EXPECT_EQ((got - want).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(cost, ceres_cost, 1e-12 * ceres_cost);
  double sum_sq = 0.0;
  for (double r : s.Residuals(order)) sum_sq += r * r;
  EXPECT_NEAR(cost, 0.5 * sum_sq, 1e-12 * cost);
  // Only the non-zeros are stored: as many as the dense matrix has, none of them zero. Ceres
  // stores the gyro block's zeros (the other start's w0 in every row).
  EXPECT_TRUE(std::none_of(J.values.begin(), J.values.end(), [](double v) { return v == 0.0; }));
  EXPECT_EQ(static_cast<Eigen::Index>(J.values.size()), (want.array() != 0.0).count());
  EXPECT_LT(J.values.size(), Jc.values.size());
}

// A block listed but constant keeps its columns, empty (Ceres' convention); a block not listed
// has none; the rows follow the residual blocks' order.
TEST(ProblemJacobianUnit, HeldBlocksAndOrders) {
  SmallProblem s;
  s.problem.SetParameterBlockConstant(s.angles[2].data());
  const std::vector<double*> vars = s.Variables();  // angles[2] first: columns 0..2
  double cost = 0.0;
  ceres::CRSMatrix J;
  ASSERT_TRUE(EvaluateSparseJacobian(s.problem, s.ids, vars, &cost, &J));
  const Eigen::MatrixXd got = Dense(J);
  EXPECT_EQ(got.cols(), 36);
  EXPECT_EQ(got.leftCols(3).cwiseAbs().maxCoeff(), 0.0);
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = s.ids;
  eo.parameter_blocks = vars;
  double ceres_cost = 0.0;
  ceres::CRSMatrix Jc;
  ASSERT_TRUE(s.problem.Evaluate(eo, &ceres_cost, nullptr, nullptr, &Jc));
  EXPECT_EQ((got - Dense(Jc)).cwiseAbs().maxCoeff(), 0.0);
  // Fewer blocks listed: fewer columns, the same entries where they remain.
  const std::vector<double*> some = {s.scale.data(), s.angles[0].data()};
  ceres::CRSMatrix Js;
  ASSERT_TRUE(EvaluateSparseJacobian(s.problem, s.ids, some, &cost, &Js));
  EXPECT_EQ(Js.num_cols, 7);
  const Eigen::MatrixXd sub = Dense(Js);
  EXPECT_EQ((sub.leftCols(4) - got.middleCols(15, 4)).cwiseAbs().maxCoeff(), 0.0);   // scale
  EXPECT_EQ((sub.rightCols(3) - got.middleCols(27, 3)).cwiseAbs().maxCoeff(), 0.0);  // angles[0]
  // The first residual block alone, then the last alone: their rows of the full matrix.
  ceres::CRSMatrix J1;
  ASSERT_TRUE(EvaluateSparseJacobian(s.problem, {s.ids.back(), s.ids.front()}, vars, &cost, &J1));
  const Eigen::MatrixXd d1 = Dense(J1);
  EXPECT_EQ((d1.row(0) - got.row(got.rows() - 1)).cwiseAbs().maxCoeff(), 0.0);  // the gauge
  EXPECT_EQ((d1.bottomRows(2) - got.topRows(2)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ProblemJacobianUnit, RefusesLossFunctionsAndManifolds) {
  {
    SmallProblem s;
    std::array<double, 3> extra = {0, 0, 0};
    const ceres::ResidualBlockId robust = s.problem.AddResidualBlock(
        new AnglePriorResidual(0, 1.0, 1e-3), new ceres::HuberLoss(1.0), extra.data());
    double cost = -1.0;
    ceres::CRSMatrix J;
    std::vector<ceres::ResidualBlockId> with = s.ids;
    with.push_back(robust);
    EXPECT_FALSE(EvaluateSparseJacobian(s.problem, with, s.Variables(), &cost, &J));
    EXPECT_EQ(cost, -1.0);  // nothing computed
    // Not among the blocks evaluated: no objection.
    EXPECT_TRUE(EvaluateSparseJacobian(s.problem, s.ids, s.Variables(), &cost, &J));
  }
  {
    SmallProblem s;
    s.problem.SetManifold(s.angles[1].data(), new ceres::SubsetManifold(3, {2}));
    double cost = -1.0;
    ceres::CRSMatrix J;
    EXPECT_FALSE(EvaluateSparseJacobian(s.problem, s.ids, s.Variables(), &cost, &J));
    EXPECT_EQ(cost, -1.0);
    // A manifold on a block not listed is not looked at.
    std::vector<double*> without = {s.scale.data(), s.gyro_b.data()};
    EXPECT_TRUE(EvaluateSparseJacobian(s.problem, s.ids, without, &cost, &J));
  }
}

}  // namespace
}  // namespace dtg
