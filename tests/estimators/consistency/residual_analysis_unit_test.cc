// Unit tests of the residual analysis (dtg/estimators/consistency/residual_analysis.h) against a
// dense generalised least-squares computation written here: the model's Jacobian at the stated
// estimate from Ceres Jets on the templates of dtg/dtg_model.h, the rows' covariance C (the
// sigmas, and the drift walk written from drift_walk.h's formula), the priors and the gauge as
// whitened rows, one pseudo-inverse of the whole stacked system (scaled SVD), the hat matrix and
// the residual covariance from it, and each row's outlier shift as a refit with two extra columns
// (a free offset on that row). The analysis eliminates the drifts, then each gyro, then the
// shared angles (the arrow); the dense system does none of that.
#include "dtg/estimators/consistency/residual_analysis.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "estimators/dense_model.h"
#include "estimators/joint/joint_scenarios.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const Site kSite = MakeSite(55.75, 150.0);

// What the analysis is given, and which rows a dense reference keeps (a robust loss drops some).
struct Scenario {
  MeasurementSet set;  // effective rows
  MeasurementSet raw;  // as read
  CalibrationResult result;
  StandPassport angles;
  bool estimated = false;
  StandPassport priors;
  double gauge_sigma_rad = 1e-7;
  double walk_deg_h_rth = 0.0;
  JointLoss loss = JointLoss::kNone;
  double loss_scale = 3.0;
  double common_noise_dof = 0.0;
  // Angles held at an uncertain passport: its covariance over held_labels.
  std::vector<std::string> held_labels;
  MatrixXd held_cov_rad2;

  ResidualAnalysisInput Input() const {
    ResidualAnalysisInput in;
    in.effective = &set;
    in.raw = &raw;
    in.result = &result;
    in.angles = angles;
    in.site = kSite;
    in.estimated_passport = estimated;
    in.priors = priors;
    in.gauge_sigma_rad = gauge_sigma_rad;
    in.drift_walk_deg_h_rth = walk_deg_h_rth;
    in.loss = loss;
    in.loss_scale = loss_scale;
    in.common_noise_dof = common_noise_dof;
    in.held_labels = held_labels;
    in.held_covariance_rad2 = held_cov_rad2;
    return in;
  }
};

struct LeastSquares {
  VectorXd x;
  MatrixXd cov;  // (A^T A)^+
  double chi2 = 0.0;
  int rank = 0;
};

// min |b - A x| by the SVD of A with unit columns; singular values below 1e-6 of the largest are
// dropped (eigenvalues of A^T A below 1e-12).
LeastSquares SolveDense(const MatrixXd& A, const VectorXd& b) {
  VectorXd d(A.cols());
  for (int j = 0; j < A.cols(); ++j) {
    const double n = A.col(j).norm();
    d(j) = n > 0 ? 1.0 / n : 1.0;
  }
  const Eigen::BDCSVD<MatrixXd> svd(A * d.asDiagonal(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VectorXd s = svd.singularValues();
  VectorXd inv = VectorXd::Zero(s.size());
  LeastSquares out;
  for (int k = 0; k < s.size(); ++k)
    if (s(k) > 1e-6 * s(0)) {
      inv(k) = 1.0 / s(k);
      ++out.rank;
    }
  const MatrixXd V = d.asDiagonal() * svd.matrixV();
  out.x = V * inv.asDiagonal() * svd.matrixU().transpose() * b;
  out.cov = V * inv.cwiseAbs2().asDiagonal() * V.transpose();
  out.chi2 = (b - A * out.x).squaredNorm();
  return out;
}

struct DenseRow {
  Eigen::Vector2d residual_mA = Eigen::Vector2d::Zero(), z = Eigen::Vector2d::Zero(),
                  leverage = Eigen::Vector2d::Zero(), deleted_mA = Eigen::Vector2d::Zero();
  Eigen::Matrix2d deleted_cov_mA2 = Eigen::Matrix2d::Zero();  // of the offset's estimate
  double drop = 0.0;
  // Both components of the offset are determined (the refit's rank grew by two): only then is
  // the deleted residual unique.
  bool identifiable = true;
  bool shifted = false;  // the refit was made (every row of a small problem, some of a large)
};
struct DenseAnalysis {
  double chi2 = 0.0;
  int dof = 0, rank = 0;
  std::vector<bool> kept;
  std::map<int, DenseRow> rows;  // by index in the set, kept rows
};

class DenseGls {
 public:
  explicit DenseGls(const Scenario& s) : s_(s) {
    const bool sigmas = s.set.rows.front().sigma_J_mA.has_value();
    int cols = 0;
    for (const GyroCalibration& g : s.result.gyros) {
      gyros_[g.id] = &g;
      for (const ParameterInfo& info : kGyroParameterTable)
        if (g.parameters.at(info.name).fitted) param_col_[{g.id, info.name}] = cols++;
      for (const auto& [start, w0] : g.drift_deg_h) {
        w0_col_[{g.id, start}] = cols;
        cols += 2;
      }
    }
    if (s.estimated)
      for (const auto& [label, a] : *s.result.passport_deg) {
        label_col_[label] = cols;
        cols += 3;
      }
    // Kept rows: the loss's weight rho'(s) of the whitened residual at the estimate, >= 1/2.
    for (size_t i = 0; i < s.set.rows.size(); ++i) {
      const MeasurementRow& row = s.set.rows[i];
      const Eigen::Vector2d z = (row.J_mA - Linearise(row).J_mA).cwiseQuotient(Sigma(row));
      const double q = z.squaredNorm(), a = s.loss_scale;
      double w = 1.0;
      if (s.loss == JointLoss::kHuber) w = q <= a * a ? 1.0 : a / std::sqrt(q);
      if (s.loss == JointLoss::kCauchy) w = 1.0 / (1.0 + q / (a * a));
      weight_.push_back(w);
      raw_z_.push_back(z);
      kept_.push_back(w >= 0.5);
      if (kept_.back()) rows_.push_back(static_cast<int>(i));
    }
    const int n = 2 * static_cast<int>(rows_.size());
    G_ = MatrixXd::Zero(n, cols);
    r_ = VectorXd(n);
    C_ = MatrixXd::Zero(n, n);
    for (int m = 0; m < static_cast<int>(rows_.size()); ++m) {
      const MeasurementRow& row = s.set.rows[rows_[m]];
      const test::LinearisedRow lin = Linearise(row);
      r_.segment<2>(2 * m) = row.J_mA - lin.J_mA;
      for (const ParameterInfo& info : kGyroParameterTable) {
        const auto c = param_col_.find({row.gyro, info.name});
        if (c != param_col_.end())
          G_.col(c->second).segment<2>(2 * m) = lin.dJ.col(test::LocalColumnOf(info));
      }
      G_.block<2, 2>(2 * m, w0_col_.at({row.gyro, row.start})) = lin.dJ.middleCols<2>(test::kLocW0);
      const auto l = label_col_.find(row.position);
      if (l != label_col_.end())
        G_.block<2, 3>(2 * m, l->second) = lin.dJ.middleCols<3>(test::kLocAngles);
      C_.block<2, 2>(2 * m, 2 * m) = Sigma(row).cwiseAbs2().asDiagonal();
    }
    if (s.walk_deg_h_rth > 0 && sigmas) AddWalk();
    if (s.held_cov_rad2.size()) AddHeldPassport();
    // Priors (angle - prior) / sigma and the mean-gamma gauge, linearised at the estimate.
    for (const auto& [label, first] : label_col_) {
      const auto e = s.priors.positions.find(label);
      if (e == s.priors.positions.end()) continue;
      for (int k = 0; k < 3; ++k) {
        if (!e->second.sigma_rad[k]) continue;
        const double sd = *e->second.sigma_rad[k];
        VectorXd row = VectorXd::Zero(cols);
        row(first + k) = 1.0 / sd;
        extra_rows_.push_back(row);
        extra_b_.push_back((s.priors.AnglesRad(label)[k] - s.angles.AnglesRad(label)[k]) / sd);
        if (k == kGamma) gamma_prior_ = true;
      }
    }
    if (s.estimated && !gamma_prior_) {
      const double nl = static_cast<double>(label_col_.size());
      VectorXd row = VectorXd::Zero(cols);
      double mean = 0.0;
      for (const auto& [label, first] : label_col_) {
        row(first + kGamma) = 1.0 / (nl * s.gauge_sigma_rad);
        mean += s.angles.AnglesRad(label)[kGamma] / nl;
      }
      extra_rows_.push_back(row);
      extra_b_.push_back(-mean / s.gauge_sigma_rad);
    }
  }

  DenseAnalysis Analyse() const {
    DenseAnalysis out;
    out.kept = kept_;
    const LeastSquares fit = Fit(G_);
    out.chi2 = fit.chi2;
    out.rank = fit.rank;
    out.dof = static_cast<int>(r_.size() + extra_b_.size()) - fit.rank;
    // The residual covariance of C^-1 e: C^-1 - C^-1 G Sigma G^T C^-1.
    const MatrixXd Cinv = C_.inverse();
    const MatrixXd V = Cinv - Cinv * G_ * fit.cov * G_.transpose() * Cinv;
    const VectorXd v = Cinv * (r_ - G_ * fit.x);
    for (int m = 0; m < static_cast<int>(rows_.size()); ++m) {
      DenseRow d;
      d.residual_mA = r_.segment<2>(2 * m);
      for (int a = 0; a < 2; ++a) {
        const int k = 2 * m + a;
        d.z(a) = v(k) / std::sqrt(V(k, k));
        d.leverage(a) = 1.0 - V(k, k) / Cinv(k, k);
      }
      // The row's free offset: two more columns, the fall of chi2 and the offset's estimate.
      // A large problem refits a fifth of its rows (each refit is a dense SVD).
      out.rows[rows_[m]] = d;
      if (rows_.size() > 40 && m % 5 != 0) continue;
      MatrixXd Gm(G_.rows(), G_.cols() + 2);
      Gm << G_, MatrixXd::Zero(G_.rows(), 2);
      Gm.block<2, 2>(2 * m, G_.cols()).setIdentity();
      const LeastSquares shifted = Fit(Gm);
      d.drop = fit.chi2 - shifted.chi2;
      d.deleted_mA = shifted.x.tail<2>();
      d.deleted_cov_mA2 = shifted.cov.bottomRightCorner<2, 2>();
      d.identifiable = shifted.rank == fit.rank + 2;
      d.shifted = true;
      out.rows[rows_[m]] = d;
    }
    return out;
  }

  double weight(int i) const { return weight_[i]; }

  // chi2 of the fit with row i's currents moved by -offset: where the offset is not unique, an
  // offset that minimises the refit gives its minimum, chi2 - drop.
  double Chi2WithOffset(int i, const Eigen::Vector2d& offset_mA) const {
    const int m = static_cast<int>(std::find(rows_.begin(), rows_.end(), i) - rows_.begin());
    VectorXd r = r_;
    r.segment<2>(2 * m) -= offset_mA;
    return Fit(G_, r).chi2;
  }
  // The row's residual over its sigma at the estimate, before any projection.
  Eigen::Vector2d raw_z(int i) const { return raw_z_[i]; }

 private:
  test::LinearisedRow Linearise(const MeasurementRow& row) const {
    const GyroCalibration& g = *gyros_.at(row.gyro);
    const auto& w0 = g.drift_deg_h.at(row.start);
    return test::LineariseRow(row, g.Values(), {w0[0].value, w0[1].value},
                              s_.angles.AnglesRad(row.position), kSite.EarthRate_g_deg_h());
  }
  Eigen::Vector2d Sigma(const MeasurementRow& row) const {
    return row.sigma_J_mA ? *row.sigma_J_mA : Eigen::Vector2d(1.0, 1.0);
  }

  // Between the kept rows of one (gyro, start): q^2 (a_i + T_i / 3) on the diagonal,
  // q^2 (a_i + T_i / 2) for row i before row j, a from the start's first dwell, in current space
  // times K^-1 K^-T.
  void AddWalk() {
    const double q2 = s_.walk_deg_h_rth * s_.walk_deg_h_rth / 3600.0;
    // Per start its origin; a start with a row lacking the times keeps independent rows.
    std::map<std::pair<std::string, std::string>, double> origin;
    std::set<std::pair<std::string, std::string>> untimed;
    for (int i : rows_) {
      const MeasurementRow& row = s_.set.rows[i];
      if (!row.t_start_s || !row.duration_s) {
        untimed.insert({row.gyro, row.start});
        continue;
      }
      auto [it, added] = origin.try_emplace({row.gyro, row.start}, *row.t_start_s);
      if (!added) it->second = std::min(it->second, *row.t_start_s);
    }
    for (size_t m = 0; m < rows_.size(); ++m)
      for (size_t k = 0; k < rows_.size(); ++k) {
        const MeasurementRow& a = s_.set.rows[rows_[m]];
        const MeasurementRow& b = s_.set.rows[rows_[k]];
        if (a.gyro != b.gyro || a.start != b.start || untimed.count({a.gyro, a.start})) continue;
        const double t0 = origin.at({a.gyro, a.start});
        const double ta = *a.t_start_s - t0, tb = *b.t_start_s - t0;
        double c = 0.0;
        if (m == k)
          c = q2 * (ta + *a.duration_s / 3.0);
        else
          c = ta < tb ? q2 * (ta + *a.duration_s / 2.0) : q2 * (tb + *b.duration_s / 2.0);
        const Eigen::Matrix2d Kinv = gyros_.at(a.gyro)->Values().K().inverse();
        C_.block<2, 2>(2 * m, 2 * k) += c * Kinv * Kinv.transpose();
      }
  }

  // The held angles' error a - a_true moves the rows by Ga (a - a_true): C += Ga C_a Ga^T, the
  // rows' covariance made dense across every start (no angle columns, no prior rows).
  void AddHeldPassport() {
    std::map<std::string, int> first;
    for (size_t k = 0; k < s_.held_labels.size(); ++k)
      first[s_.held_labels[k]] = 3 * static_cast<int>(k);
    MatrixXd Ga = MatrixXd::Zero(G_.rows(), s_.held_cov_rad2.cols());
    for (int m = 0; m < static_cast<int>(rows_.size()); ++m) {
      const MeasurementRow& row = s_.set.rows[rows_[m]];
      const auto f = first.find(row.position);
      if (f != first.end())
        Ga.block<2, 3>(2 * m, f->second) = Linearise(row).dJ.middleCols<3>(test::kLocAngles);
    }
    C_ += Ga * s_.held_cov_rad2 * Ga.transpose();
  }

  // The whitened stack [L^-1 G; priors; gauge] (extra columns of G beyond the model's get zero
  // constraint entries).
  LeastSquares Fit(const MatrixXd& G) const { return Fit(G, r_); }
  LeastSquares Fit(const MatrixXd& G, const VectorXd& r) const {
    const Eigen::LLT<MatrixXd> llt(C_);
    const MatrixXd Aw = llt.matrixL().solve(G);
    const VectorXd bw = llt.matrixL().solve(r);
    const int extra = static_cast<int>(extra_b_.size());
    MatrixXd A = MatrixXd::Zero(Aw.rows() + extra, G.cols());
    VectorXd b(Aw.rows() + extra);
    A.topRows(Aw.rows()) = Aw;
    b.head(Aw.rows()) = bw;
    for (int k = 0; k < extra; ++k) {
      A.row(Aw.rows() + k).head(extra_rows_[k].size()) = extra_rows_[k].transpose();
      b(Aw.rows() + k) = extra_b_[k];
    }
    return SolveDense(A, b);
  }

  const Scenario& s_;
  std::map<std::string, const GyroCalibration*> gyros_;
  std::map<std::pair<std::string, std::string>, int> param_col_, w0_col_;
  std::map<std::string, int> label_col_;
  std::vector<int> rows_;
  std::vector<bool> kept_;
  std::vector<double> weight_;
  std::vector<Eigen::Vector2d> raw_z_;
  MatrixXd G_, C_;
  VectorXd r_;
  std::vector<VectorXd> extra_rows_;
  std::vector<double> extra_b_;
  bool gamma_prior_ = false;
};

// The analysis equals the dense reference row by row. `s2` rescales the dense z and drop when the
// noise level is estimated (no sigmas).
void ExpectEqualsDense(const ResidualAnalysis& a, const DenseGls& dense, const DenseAnalysis& d,
                       double s2 = 1.0) {
  EXPECT_NEAR(a.chi2, d.chi2, 1e-8 * d.chi2);
  EXPECT_EQ(a.dof, d.dof);
  EXPECT_TRUE(a.diagnostics);
  ASSERT_EQ(a.rows.size(), d.kept.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    const RowResidual& r = a.rows[i];
    if (!d.kept[i]) {
      EXPECT_FALSE(r.leverage.has_value()) << i;
      EXPECT_FALSE(r.chi2_drop.has_value()) << i;
      continue;
    }
    const DenseRow& e = d.rows.at(static_cast<int>(i));
    ASSERT_TRUE(r.residual_sigma && r.leverage && r.chi2_drop && r.deleted_residual_mA) << i;
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(r.residual_mA(k), e.residual_mA(k), 1e-12) << i;
      EXPECT_NEAR((*r.leverage)(k), e.leverage(k), 1e-8) << "row " << i << " axis " << k;
      EXPECT_NEAR((*r.residual_sigma)(k), e.z(k) / std::sqrt(s2), 1e-6) << i;
      if (e.shifted && e.identifiable) {
        EXPECT_NEAR((*r.deleted_residual_mA)(k), e.deleted_mA(k),
                    1e-6 * e.deleted_mA.norm() + 1e-12)
            << i;
      }
    }
    if (e.shifted && !e.identifiable) {
      EXPECT_NEAR(dense.Chi2WithOffset(static_cast<int>(i), *r.deleted_residual_mA),
                  d.chi2 - e.drop, 1e-6 * d.chi2)
          << i;
    }
    if (e.shifted) {
      EXPECT_NEAR(*r.chi2_drop, e.drop / s2, 1e-6 * e.drop / s2 + 1e-9) << i;
    }
  }
}

double LeverageSum(const ResidualAnalysis& a) {
  double sum = 0.0;
  for (const RowResidual& r : a.rows)
    if (r.leverage) sum += r.leverage->sum();
  return sum;
}

// The seed's plan for one gyro (Table 2, its one-start drifts), each row with its own sigmas, and
// the result stated a little off the truth (the analysis linearises wherever the result is).
Scenario SeedPlan(uint64_t seed, bool fit_wh = false) {
  Scenario s;
  const GyroParameters truth = test::Table2Gyro();
  const std::map<std::string, Eigen::Vector2d> w0 = {{"s1", {-1.101, -0.881}},
                                                     {"s2", {-1.105, -0.867}}};
  s.set = test::SyntheticMeasurements(test::EightPositionPlan(), truth, w0, StandPassport{}, kSite);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (size_t i = 0; i < s.set.rows.size(); ++i) {
    MeasurementRow& r = s.set.rows[i];
    r.sigma_J_mA = Eigen::Vector2d(2e-4 * (1 + 0.1 * i), 1.5e-4 * (1 + 0.05 * i));
    r.J_mA += r.sigma_J_mA->cwiseProduct(Eigen::Vector2d(unit(rng), unit(rng)));
    r.line = 10 + static_cast<int>(i);
  }
  s.raw = s.set;
  GyroParameters stated = truth;
  stated.scale_deg_h_mA[kKx] += 0.02;
  stated.gdrift_deg_h_g[kWkvy] -= 0.01;
  std::map<std::string, Eigen::Vector2d> stated_w0 = w0;
  stated_w0["s2"](0) += 0.003;
  s.result.gyros.push_back(test::StatedGyro("gyro", stated, fit_wh, stated_w0));
  return s;
}

TEST(ResidualAnalysisUnit, SeedPlanEqualsTheDenseHatMatrix) {
  for (uint64_t seed : {1u, 2u}) {
    const Scenario s = SeedPlan(seed);
    const ResidualAnalysis a = AnalyseResiduals(s.Input());
    const DenseGls dense(s);
    const DenseAnalysis d = dense.Analyse();
    EXPECT_EQ(d.rank, 12);  // 8 gyro parameters, 2 x 2 drifts
    EXPECT_EQ(a.dof, 4);
    ExpectEqualsDense(a, dense, d);
    // The hat matrix's trace is its rank.
    EXPECT_NEAR(LeverageSum(a), 12.0, 1e-8);
    EXPECT_TRUE(a.has_sigmas);
    EXPECT_FALSE(a.walk_applied);
    EXPECT_EQ(a.noise_dof, std::numeric_limits<double>::infinity());  // sigmas known
    EXPECT_EQ(a.rows[3].line, 13);
    EXPECT_EQ(a.rows[3].position, "1D");
    EXPECT_EQ(a.rows[5].start, "s2");
  }
}

// An offset on one row: its deleted residual recovers the offset to the deleted residual's own
// standard deviation (that of the free offset in the refit).
TEST(ResidualAnalysisUnit, DeletedResidualRecoversAnOffset) {
  Scenario s = SeedPlan(3);
  const double offset_mA = 5e-3;
  s.set.rows[6].J_mA(1) += offset_mA;
  s.raw = s.set;
  const ResidualAnalysis a = AnalyseResiduals(s.Input());
  const DenseGls dense(s);
  const DenseAnalysis d = dense.Analyse();
  ExpectEqualsDense(a, dense, d);
  const double sd = std::sqrt(d.rows.at(6).deleted_cov_mA2(1, 1));
  EXPECT_LT(sd, 0.2 * offset_mA);
  EXPECT_NEAR((*a.rows[6].deleted_residual_mA)(1), offset_mA, 5 * sd);
}

// wh fitted where the plan cannot see it (n has no component both along z and in the plane at
// theta 0 and 90): a rank-deficient system, whose hat matrix is still unique.
TEST(ResidualAnalysisUnit, UnobservableWhLeavesTheRankAndTheHatMatrix) {
  const Scenario s = SeedPlan(4, /*fit_wh=*/true);
  const ResidualAnalysis a = AnalyseResiduals(s.Input());
  const DenseGls dense(s);
  const DenseAnalysis d = dense.Analyse();
  EXPECT_EQ(d.rank, 12);
  EXPECT_EQ(a.dof, 4);
  ExpectEqualsDense(a, dense, d);
  EXPECT_NEAR(LeverageSum(a), 12.0, 1e-8);
}

// Several gyros sharing estimated stand angles, rows interleaved: the arrow elimination (drifts,
// then gyros, then the angles with the priors and the gauge) against the dense stack.
Scenario SharedAngles(bool gamma_prior) {
  Scenario s;
  const std::vector<test::SyntheticPosition> plan = test::AzimuthPlan({0, 90, 180, 270});
  std::mt19937_64 rng(21);
  const StandPassport truth = test::GaugedRandomPassport(plan, 1e-4, 2e-3, rng);
  std::normal_distribution<double> noise(0.0, 2e-4);
  std::vector<MeasurementSet> sets;
  for (int g = 0; g < 3; ++g) {
    const std::string id = "g" + std::to_string(g);
    const GyroParameters p = test::RandomGyro(rng);
    const std::map<std::string, Eigen::Vector2d> w0 = test::RandomStartDrifts(plan, rng);
    sets.push_back(test::SyntheticMeasurements(plan, p, w0, truth, kSite, id));
    s.result.gyros.push_back(test::StatedGyro(id, p, false, w0));
  }
  for (size_t i = 0; i < sets[0].rows.size(); ++i)
    for (const MeasurementSet& one : sets) s.set.rows.push_back(one.rows[i]);
  for (MeasurementRow& r : s.set.rows) {
    r.sigma_J_mA = Eigen::Vector2d(2e-4, 2e-4);
    r.J_mA += Eigen::Vector2d(noise(rng), noise(rng));
  }
  s.raw = s.set;
  s.estimated = true;
  s.angles = truth;
  s.result.passport_deg.emplace();
  for (const auto& [label, e] : truth.positions)
    for (int k = 0; k < 3; ++k)
      (*s.result.passport_deg)[label][k].value = e.angles_rad[k] / kDegToRad;
  s.priors = test::TiltPriorPassport(truth, 2e-4);
  if (gamma_prior) s.priors.positions["2C"].sigma_rad[kGamma] = 1e-3;
  return s;
}

TEST(ResidualAnalysisUnit, ArrowEliminationEqualsTheDenseSystem) {
  for (bool gamma_prior : {false, true}) {
    const Scenario s = SharedAngles(gamma_prior);
    const ResidualAnalysis a = AnalyseResiduals(s.Input());
    const DenseGls dense(s);
    const DenseAnalysis d = dense.Analyse();
    // 3 x (8 + 8 starts x 2) gyro columns, 8 labels x 3 angles: all determined.
    EXPECT_EQ(d.rank, 96);
    // 192 currents, 16 tilt priors, and the gauge or the one gamma prior.
    EXPECT_EQ(d.dof, 192 + 17 - 96);
    ExpectEqualsDense(a, dense, d);
    // The whole hat matrix has trace 96; the 17 constraint rows take between 0 and 1 each.
    EXPECT_LT(LeverageSum(a), 96.0);
    EXPECT_GT(LeverageSum(a), 96.0 - 17.0);
    ASSERT_EQ(a.rows.size(), s.set.rows.size());
    EXPECT_EQ(a.rows[4].gyro, "g1");
  }
}

// Angles held at a passport with a covariance (its sigmas about 200 arcsec, correlated): the
// analysis (angle columns with the covariance as a prior) equals the dense GLS with
// C + Ga C_a Ga^T; the degrees of freedom stay those of the held fit, and chi2 falls.
MatrixXd RandomCovariance(int n, int rank, double sigma_rad, std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  MatrixXd B(n, rank);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < rank; ++j) B(i, j) = unit(rng) * sigma_rad / std::sqrt(double(rank));
  return B * B.transpose();
}

TEST(ResidualAnalysisUnit, HeldPassportCovarianceEqualsTheDenseGls) {
  std::mt19937_64 rng(8);
  for (int rank : {24, 10}) {  // full, and singular (exact along 14 directions)
    Scenario s = SeedPlan(9);
    // An offset on one row that the rows' own sigmas call inconsistent.
    s.set.rows[2].J_mA(0) += 3e-3;
    s.raw = s.set;
    const ResidualAnalysis exact = AnalyseResiduals(s.Input());
    s.held_labels = {"1A", "1B", "1C", "1D", "2A", "2B", "2C", "2D"};
    s.held_cov_rad2 = RandomCovariance(24, rank, 1e-3, rng);
    const ResidualAnalysis a = AnalyseResiduals(s.Input());
    const DenseGls dense(s);
    const DenseAnalysis d = dense.Analyse();
    EXPECT_TRUE(a.stand_applied);
    EXPECT_FALSE(exact.stand_applied);
    EXPECT_EQ(a.dof, 4);
    EXPECT_EQ(d.dof, 4);
    EXPECT_NEAR(a.chi2, d.chi2, 1e-7 * d.chi2) << rank;
    EXPECT_LT(a.chi2, 0.9 * exact.chi2) << rank;
    for (size_t i = 0; i < a.rows.size(); ++i) {
      const DenseRow& e = d.rows.at(static_cast<int>(i));
      for (int k = 0; k < 2; ++k) EXPECT_NEAR((*a.rows[i].residual_sigma)(k), e.z(k), 1e-5) << i;
      EXPECT_NEAR(*a.rows[i].chi2_drop, e.drop, 1e-5 * e.drop + 1e-8) << i;
    }
  }
}

// The drift's random walk makes each start's rows one correlated vector.
TEST(ResidualAnalysisUnit, WalkCovarianceEqualsTheDenseGls) {
  Scenario s = SeedPlan(5);
  for (size_t i = 0; i < s.set.rows.size(); ++i) {
    s.set.rows[i].t_start_s = 1000.0 + 300.0 * (i % 4) + 7.0 * i;
    s.set.rows[i].duration_s = 240.0;
  }
  s.raw = s.set;
  s.walk_deg_h_rth = 0.05;
  const ResidualAnalysis a = AnalyseResiduals(s.Input());
  EXPECT_TRUE(a.walk_applied);
  const DenseGls dense(s);
  ExpectEqualsDense(a, dense, dense.Analyse());
  // Not the independent-rows answer.
  Scenario plain = s;
  plain.walk_deg_h_rth = 0.0;
  EXPECT_GT(std::fabs(AnalyseResiduals(plain.Input()).chi2 - a.chi2), 1e-3 * a.chi2);
  // A row without its times: its start keeps independent rows (noted), the other start its walk.
  Scenario untimed = s;
  untimed.set.rows[2].t_start_s.reset();
  const ResidualAnalysis u = AnalyseResiduals(untimed.Input());
  EXPECT_TRUE(u.walk_applied);
  EXPECT_NE(u.note.find("t_start_s and duration_s"), std::string::npos) << u.note;
  const DenseGls dense_untimed(untimed);
  ExpectEqualsDense(u, dense_untimed, dense_untimed.Analyse());
}

// Without sigma columns: unit weights, chi2 the plain sum of squares (mA^2), and the diagnostics
// in the noise level estimated from it, s^2 = chi2 / dof.
TEST(ResidualAnalysisUnit, WithoutSigmasTheNoiseLevelIsEstimated) {
  Scenario s = SeedPlan(6);
  for (MeasurementRow& r : s.set.rows) r.sigma_J_mA.reset();
  s.raw = s.set;
  const ResidualAnalysis a = AnalyseResiduals(s.Input());
  const DenseGls dense(s);
  const DenseAnalysis d = dense.Analyse();
  EXPECT_FALSE(a.has_sigmas);
  EXPECT_LT(a.chi2, 1e-5);  // mA^2: residuals of a few 1e-4 mA
  ExpectEqualsDense(a, dense, d, d.chi2 / d.dof);
}

// A robust loss: the row it weighs below one half is left out of the projection, its weight is
// rho'(s) of its whitened residual (Huber a / sqrt(s), Cauchy 1 / (1 + s / a^2)).
TEST(ResidualAnalysisUnit, RowsTheLossRejectsAreLeftOut) {
  for (JointLoss loss : {JointLoss::kHuber, JointLoss::kCauchy}) {
    Scenario s = SeedPlan(7);
    s.set.rows[2].J_mA(0) += 0.03;  // 125 sigma
    s.raw = s.set;
    s.loss = loss;
    const ResidualAnalysis a = AnalyseResiduals(s.Input());
    const DenseGls dense(s);
    const DenseAnalysis d = dense.Analyse();
    EXPECT_FALSE(d.kept[2]);
    EXPECT_EQ(a.dof, 2);  // 14 currents, 12 columns
    ExpectEqualsDense(a, dense, d);
    for (size_t i = 0; i < a.rows.size(); ++i) {
      ASSERT_TRUE(a.rows[i].weight) << i;
      EXPECT_NEAR(*a.rows[i].weight, dense.weight(static_cast<int>(i)), 1e-12) << i;
    }
    EXPECT_NEAR((*a.rows[2].residual_sigma)(0), dense.raw_z(2)(0), 1e-9);
    EXPECT_NEAR(a.rows[2].residual_mA(0), dense.raw_z(2)(0) * 2e-4 * 1.2, 1e-12);
    const double z0 = dense.raw_z(2)(0);
    EXPECT_GT(z0, 90.0);
  }
}

// The noise level's degrees of freedom: Welch-Satterthwaite over the residual's components,
// (sum c)^2 / sum (c f)^2 / nu with c = 1 - h and f = sigma_raw^2 / sigma_eff^2, or the common
// one when given.
TEST(ResidualAnalysisUnit, NoiseDegreesOfFreedom) {
  Scenario s = SeedPlan(8);
  for (size_t i = 0; i < s.set.rows.size(); ++i) {
    s.raw.rows[i].sigma_dof = 9.0 + i;
    s.set.rows[i].sigma_J_mA = s.raw.rows[i].sigma_J_mA->cwiseProduct(Eigen::Vector2d(1.2, 1.1));
  }
  const ResidualAnalysis a = AnalyseResiduals(s.Input());
  const DenseGls dense(s);
  const DenseAnalysis d = dense.Analyse();
  ExpectEqualsDense(a, dense, d);
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < s.set.rows.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const double c = 1.0 - d.rows.at(static_cast<int>(i)).leverage(k);
      const double f = std::pow((*s.raw.rows[i].sigma_J_mA)(k) / (*s.set.rows[i].sigma_J_mA)(k), 2);
      num += c;
      den += std::pow(c * f, 2) / *s.raw.rows[i].sigma_dof;
    }
  EXPECT_NEAR(a.noise_dof, num * num / den, 1e-8 * a.noise_dof);
  EXPECT_GT(a.noise_dof, 9.0);  // pooled: more than the least row's, and finite
  s.common_noise_dof = 7.5;
  EXPECT_EQ(AnalyseResiduals(s.Input()).noise_dof, 7.5);
}

}  // namespace
}  // namespace dtg
