// Unit tests of the joint fit's estimate as a linear map of the currents
// (dtg/estimators/joint_linear_map.h) against central differences of a weighted least-squares fit
// written here (Gauss-Newton on the template model of dtg/dtg_model.h, differentiated by Ceres
// Jets): perturb one current, refit, difference. On noise-free data the fit's derivative is
// exactly the first-order map. Also D G = I with G the model's Jacobian, rows in the order of
// dtg/estimators/fitted_outputs.h, and the cases without an answer.
#include "dtg/estimators/joint_linear_map.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <map>
#include <random>

#include "estimators/dense_model.h"
#include "estimators/joint/joint_scenarios.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const Site kSite = MakeSite(55.75, 150.0);

// The fit's unknowns in the documented order: per gyro (result order) its fitted parameters in
// table order, then each start's w0x, w0y (starts sorted, as the result's map holds them).
class DenseFit {
 public:
  DenseFit(const MeasurementSet& set, const CalibrationResult& result, const StandPassport& held)
      : set_(set), result_(result), held_(held) {
    int n = 0;
    for (const GyroCalibration& g : result.gyros) {
      for (const ParameterInfo& info : kGyroParameterTable)
        if (g.parameters.at(info.name).fitted) columns_.push_back({g.id, &info, "", n++});
      for (const auto& [start, w0] : g.drift_deg_h) {
        columns_.push_back({g.id, nullptr, start, n});
        n += 2;
      }
    }
    unknowns_ = n;
  }
  int unknowns() const { return unknowns_; }

  VectorXd Start() const {
    VectorXd x(unknowns_);
    for (const Column& c : columns_) {
      const GyroCalibration& g = Gyro(c.gyro);
      if (c.info) {
        x(c.at) = g.parameters.at(c.info->name).value;
      } else {
        x(c.at) = g.drift_deg_h.at(c.start)[0].value;
        x(c.at + 1) = g.drift_deg_h.at(c.start)[1].value;
      }
    }
    return x;
  }

  // Predicted currents and their Jacobian at x.
  void Model(const VectorXd& x, VectorXd* f, MatrixXd* G) const {
    const int m = 2 * static_cast<int>(set_.rows.size());
    f->resize(m);
    *G = MatrixXd::Zero(m, unknowns_);
    for (size_t i = 0; i < set_.rows.size(); ++i) {
      const MeasurementRow& row = set_.rows[i];
      GyroParameters p = Gyro(row.gyro).Values();
      Eigen::Vector2d w0 = Eigen::Vector2d::Zero();
      int w0_at = -1;
      for (const Column& c : columns_) {
        if (c.gyro != row.gyro) continue;
        if (c.info) p.Value(*c.info) = x(c.at);
        if (!c.info && c.start == row.start) {
          w0 = x.segment<2>(c.at);
          w0_at = c.at;
        }
      }
      const test::LinearisedRow lin =
          test::LineariseRow(row, p, w0, held_.AnglesRad(row.position), kSite.EarthRate_g_deg_h());
      f->segment<2>(2 * i) = lin.J_mA;
      for (const Column& c : columns_) {
        if (c.gyro != row.gyro) continue;
        if (c.info) G->block<2, 1>(2 * i, c.at) = lin.dJ.col(test::LocalColumnOf(*c.info));
      }
      G->block<2, 2>(2 * i, w0_at) = lin.dJ.middleCols<2>(test::kLocW0);
    }
  }

  // argmin (J - f(x))^T C^-1 (J - f(x)) by Gauss-Newton from the stated result.
  VectorXd Solve(const VectorXd& J, const MatrixXd& C) const {
    const MatrixXd W = C.inverse();
    VectorXd x = Start(), f;
    MatrixXd G;
    for (int it = 0; it < 20; ++it) {
      Model(x, &f, &G);
      const VectorXd step = (G.transpose() * W * G).ldlt().solve(G.transpose() * W * (J - f));
      x += step;
      if (step.cwiseAbs().maxCoeff() < 1e-15 * x.cwiseAbs().maxCoeff()) break;
    }
    return x;
  }

  VectorXd Currents() const {
    VectorXd J(2 * set_.rows.size());
    for (size_t i = 0; i < set_.rows.size(); ++i) J.segment<2>(2 * i) = set_.rows[i].J_mA;
    return J;
  }

  // d x / d J by central differences of Solve.
  MatrixXd Differentiate(const MatrixXd& C, double h_mA) const {
    const VectorXd J = Currents();
    MatrixXd D(unknowns_, J.size());
    for (int k = 0; k < J.size(); ++k) {
      VectorXd Jp = J, Jm = J;
      Jp(k) += h_mA;
      Jm(k) -= h_mA;
      D.col(k) = (Solve(Jp, C) - Solve(Jm, C)) / (2 * h_mA);
    }
    return D;
  }

 private:
  struct Column {
    std::string gyro;
    const ParameterInfo* info;  // null: the w0 of `start`
    std::string start;
    int at;
  };
  const GyroCalibration& Gyro(const std::string& id) const {
    for (const GyroCalibration& g : result_.gyros)
      if (g.id == id) return g;
    throw std::runtime_error("no gyro " + id);
  }
  const MeasurementSet& set_;
  const CalibrationResult& result_;
  const StandPassport& held_;
  std::vector<Column> columns_;
  int unknowns_ = 0;
};

// Entry by entry, to `tol` of the largest entry of its row (rows mix units: K in deg/h/mA per mA,
// w0 in deg/h per mA).
void ExpectSameMap(const MatrixXd& got, const MatrixXd& want, double tol) {
  ASSERT_EQ(got.rows(), want.rows());
  ASSERT_EQ(got.cols(), want.cols());
  for (int i = 0; i < want.rows(); ++i) {
    const double scale = want.row(i).cwiseAbs().maxCoeff();
    for (int k = 0; k < want.cols(); ++k)
      EXPECT_NEAR(got(i, k), want(i, k), tol * scale) << "output " << i << " current " << k;
  }
}

MatrixXd DiagonalCovariance(const MeasurementSet& set) {
  VectorXd v(2 * set.rows.size());
  for (size_t i = 0; i < set.rows.size(); ++i)
    v.segment<2>(2 * i) = set.rows[i].sigma_J_mA->cwiseAbs2();
  return v.asDiagonal();
}

// Noise-free rows of `plan` for the given gyros, held angles, sigmas that differ per row.
struct Case {
  MeasurementSet set;
  CalibrationResult result;
  StandPassport held;
};
Case MakeCase(const std::vector<test::SyntheticPosition>& plan, int gyros, bool fit_wh,
              uint64_t seed) {
  Case c;
  std::mt19937_64 rng(seed);
  c.held = test::RandomPassport(plan, 0.05, rng);
  for (int g = 0; g < gyros; ++g) {
    const std::string id = "g" + std::to_string(g);
    GyroParameters p = test::RandomGyro(rng);
    p.wh_deg_h_g2 = 0.04;
    const std::map<std::string, Eigen::Vector2d> w0 = test::RandomStartDrifts(plan, rng);
    test::Append(&c.set, test::SyntheticMeasurements(plan, p, w0, c.held, kSite, id));
    c.result.gyros.push_back(test::StatedGyro(id, p, fit_wh, w0));
  }
  for (size_t i = 0; i < c.set.rows.size(); ++i)
    c.set.rows[i].sigma_J_mA = Eigen::Vector2d(2e-4 * (1 + 0.05 * i), 3e-4 / (1 + 0.03 * i));
  return c;
}

std::vector<test::SyntheticPosition> TiltedPlan() {
  std::vector<test::SyntheticPosition> plan = test::EightPositionPlan();
  for (int k = 0; k < 4; ++k)
    plan.push_back({"3" + std::string(1, static_cast<char>('A' + k)), "s3", 45.0, 90.0 * k});
  return plan;
}

TEST(JointLinearMapUnit, EqualsCentralDifferencesOfTheWeightedFit) {
  const Case c = MakeCase(test::EightPositionPlan(), 1, false, 1);
  const MatrixXd C = DiagonalCovariance(c.set);
  const std::optional<MatrixXd> D = JointLinearMap(c.set, c.result, c.held, kSite, C);
  ASSERT_TRUE(D);
  EXPECT_EQ(D->rows(), 8 + 2 * 2);
  EXPECT_EQ(D->cols(), 16);
  const DenseFit fit(c.set, c.result, c.held);
  ExpectSameMap(*D, fit.Differentiate(C, 1e-5), 1e-7);
}

// wh fitted where the plan sees it; two gyros (their maps do not mix); a dense covariance per
// start (the drift walk's shape) instead of the diagonal.
TEST(JointLinearMapUnit, WhTwoGyrosAndCorrelatedRows) {
  const Case c = MakeCase(TiltedPlan(), 2, true, 2);
  const int n = 2 * static_cast<int>(c.set.rows.size());
  MatrixXd C = DiagonalCovariance(c.set);
  // A random walk's covariance q min(t_i, t_j) between the rows of a start, per axis (t the row's
  // place in the set), on top of the rows' own variances.
  const double q_mA2 = 2e-9;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const MeasurementRow& a = c.set.rows[i / 2];
      const MeasurementRow& b = c.set.rows[k / 2];
      if (a.gyro == b.gyro && a.start == b.start && i % 2 == k % 2)
        C(i, k) += q_mA2 * (1 + std::min(i / 2, k / 2));
    }
  C = 0.5 * (C + C.transpose());
  const std::optional<MatrixXd> D = JointLinearMap(c.set, c.result, c.held, kSite, C);
  ASSERT_TRUE(D);
  EXPECT_EQ(D->rows(), 2 * (9 + 2 * 3));
  const DenseFit fit(c.set, c.result, c.held);
  const MatrixXd fd = fit.Differentiate(C, 1e-5);
  ExpectSameMap(*D, fd, 1e-7);
  // Gyro 0's outputs do not depend on gyro 1's currents.
  EXPECT_LT(D->topRightCorner(15, n / 2).cwiseAbs().maxCoeff(),
            1e-12 * D->topLeftCorner(15, n / 2).cwiseAbs().maxCoeff());
  // The weights matter: with the diagonal alone the map is another.
  const std::optional<MatrixXd> Dd =
      JointLinearMap(c.set, c.result, c.held, kSite, DiagonalCovariance(c.set));
  EXPECT_GT((*Dd - *D).cwiseAbs().maxCoeff(), 1e-3 * D->cwiseAbs().maxCoeff());
}

// The map reproduces a parameter shift: currents moved by G dx move the estimate by dx.
TEST(JointLinearMapUnit, InvertsTheModelJacobian) {
  const Case c = MakeCase(TiltedPlan(), 1, true, 4);
  const std::optional<MatrixXd> D =
      JointLinearMap(c.set, c.result, c.held, kSite, DiagonalCovariance(c.set));
  ASSERT_TRUE(D);
  const DenseFit fit(c.set, c.result, c.held);
  VectorXd f;
  MatrixXd G;
  fit.Model(fit.Start(), &f, &G);
  const MatrixXd I = *D * G;
  EXPECT_LT((I - MatrixXd::Identity(I.rows(), I.cols())).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(JointLinearMapUnit, NoAnswerWithoutAMatchingLayoutOrObservability) {
  const Case c = MakeCase(test::EightPositionPlan(), 1, false, 5);
  const MatrixXd C = DiagonalCovariance(c.set);
  // Covariance of the wrong size.
  EXPECT_FALSE(JointLinearMap(c.set, c.result, c.held, kSite, C.topLeftCorner(14, 14)));
  // A row whose gyro, or whose start, the result lacks.
  MeasurementSet stranger = c.set;
  stranger.rows[3].gyro = "other";
  EXPECT_FALSE(JointLinearMap(stranger, c.result, c.held, kSite, C));
  MeasurementSet new_start = c.set;
  new_start.rows[3].start = "s9";
  EXPECT_FALSE(JointLinearMap(new_start, c.result, c.held, kSite, C));
  // Nothing fitted.
  EXPECT_FALSE(JointLinearMap(c.set, CalibrationResult{}, c.held, kSite, C));
  // Spin axis vertical only, ideal stand: n = e3 exactly, so Wn has no say (zero columns).
  Case up = MakeCase(test::EightPositionPlan(), 1, false, 6);
  up.set.rows.resize(4);
  up.result.gyros[0].drift_deg_h.erase("s2");
  EXPECT_FALSE(
      JointLinearMap(up.set, up.result, StandPassport{}, kSite, DiagonalCovariance(up.set)));
}

}  // namespace
}  // namespace dtg
