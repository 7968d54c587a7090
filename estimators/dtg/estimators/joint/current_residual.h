// The joint fit's measurement term: one (start, position, base azimuth) row of one gyro, in
// current space (docs/physics.md section 5-7, seed eq. 2 and 5).
//
//   At  = E(alpha, beta, gamma) * A(theta, phi) * R3(psi)            (seed eq. 5)
//   J^  = K^-1 (At w_g - w0 - Wn n - wh nz n),  n = At (0, 0, 1)      (seed eq. 2 solved for J)
//   r   = (J^ - J_measured) / sigma_J                                 (dimensionless)
//
// Parameter blocks (layouts of src/dtg/dtg_model.h):
//   scale  [4] Kx, Kxy, Kyx, Ky          deg/h/mA   per gyro
//   gdrift [4] wgx, wgy, wkvx, wkvy      deg/h/g    per gyro
//   wh     [1] anisoelastic drift        deg/h/g^2  per gyro (held constant unless --fit-wh)
//   w0     [2] w0x, w0y                  deg/h      per (gyro, start)
//   angles [3] alpha, beta, gamma        rad        per stand position label (held unless
//                                                   --estimate-passport)
// The residual lives in current space because the currents are what is measured with a known
// noise: whitening by sigma_J makes the sum of squares a chi2 without a model of how K maps
// current noise to rate.
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

#include "dtg/current_model.h"
#include "dtg/dtg_model.h"
#include "dtg/rotations.h"

namespace dtg {

// The model as a template, differentiated by Ceres' autodiff: the reference that the analytic
// Jacobian below is tested against (tests/estimators/joint/residual_test.cc), and the slower
// alternative measured in benchmarks/joint_residual_benchmark.cc.
class WhitenedCurrentResidualAutoDiff {
 public:
  // set_position_R_c_g: A(theta, phi) R3(psi), the nominal geographic-to-case rotation of the
  // row; w_g_deg_h: Earth rate in ENU; J_mA: measured mean currents; inv_sigma_1_mA: 1/sigma_J.
  WhitenedCurrentResidualAutoDiff(const Eigen::Matrix3d& set_position_R_c_g,
                                  const Eigen::Vector3d& w_g_deg_h, const Eigen::Vector2d& J_mA,
                                  const Eigen::Vector2d& inv_sigma_1_mA)
      : set_position_R_c_g_(set_position_R_c_g),
        w_g_deg_h_(w_g_deg_h),
        J_mA_(J_mA),
        inv_sigma_1_mA_(inv_sigma_1_mA) {}

  template <typename T>
  bool operator()(const T* scale, const T* gdrift, const T* wh, const T* w0, const T* angles_rad,
                  T* residual) const {
    // E * (A R3(psi)): the nominal part is a constant, so only E is differentiated.
    const Mat3<T> At = OrientationError(angles_rad[kAlpha], angles_rad[kBeta], angles_rad[kGamma]) *
                       set_position_R_c_g_.cast<T>();
    const CaseInputs<T> in = CaseInputsOf<T>(At, w_g_deg_h_);
    const Eigen::Matrix<T, 2, 1> J = PredictCurrents_mA(scale, gdrift, wh[0], w0, in);
    residual[0] = (J(0) - T(J_mA_(0))) * T(inv_sigma_1_mA_(0));
    residual[1] = (J(1) - T(J_mA_(1))) * T(inv_sigma_1_mA_(1));
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Matrix3d& set_position_R_c_g,
                                     const Eigen::Vector3d& w_g_deg_h, const Eigen::Vector2d& J_mA,
                                     const Eigen::Vector2d& inv_sigma_1_mA) {
    return new ceres::AutoDiffCostFunction<WhitenedCurrentResidualAutoDiff, 2, kScaleSize,
                                           kGDriftSize, 1, kStartDriftSize, kAngleSize>(
        new WhitenedCurrentResidualAutoDiff(set_position_R_c_g, w_g_deg_h, J_mA, inv_sigma_1_mA));
  }

 private:
  Eigen::Matrix3d set_position_R_c_g_;
  Eigen::Vector3d w_g_deg_h_;
  Eigen::Vector2d J_mA_;
  Eigen::Vector2d inv_sigma_1_mA_;
};

// The same residual with its Jacobian in closed form (dtg/current_model.h), what the joint fit
// uses (about 4 times cheaper than the size-14 Jets; benchmarks/joint_residual_benchmark.cc):
// J^ and dJ^/d(blocks) from PredictCurrentsWithJacobians_mA, each row scaled by 1/sigma_J.
class WhitenedCurrentResidual
    : public ceres::SizedCostFunction<2, kScaleSize, kGDriftSize, 1, kStartDriftSize, kAngleSize> {
 public:
  WhitenedCurrentResidual(const Eigen::Matrix3d& set_position_R_c_g,
                          const Eigen::Vector3d& w_g_deg_h, const Eigen::Vector2d& J_mA,
                          const Eigen::Vector2d& inv_sigma_1_mA)
      : row_(NominalRowOf(set_position_R_c_g, w_g_deg_h)),
        J_mA_(J_mA),
        inv_sigma_1_mA_(inv_sigma_1_mA) {}

  static ceres::CostFunction* Create(const Eigen::Matrix3d& set_position_R_c_g,
                                     const Eigen::Vector3d& w_g_deg_h, const Eigen::Vector2d& J_mA,
                                     const Eigen::Vector2d& inv_sigma_1_mA) {
    return new WhitenedCurrentResidual(set_position_R_c_g, w_g_deg_h, J_mA, inv_sigma_1_mA);
  }

  bool Evaluate(double const* const* p, double* residual, double** jac) const override;

 private:
  NominalRow row_;
  Eigen::Vector2d J_mA_;
  Eigen::Vector2d inv_sigma_1_mA_;
};

// Prior on one angle of the passport: r = (angle - prior) / sigma (docs/formats.md: passport sigmas
// are priors when the angles are estimated). Linear, so its Jacobian is exact by construction.
class AnglePriorResidual : public ceres::SizedCostFunction<1, kAngleSize> {
 public:
  AnglePriorResidual(int index, double prior_rad, double sigma_rad)
      : index_(index), prior_rad_(prior_rad), inv_sigma_1_rad_(1.0 / sigma_rad) {}
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    r[0] = (p[0][index_] - prior_rad_) * inv_sigma_1_rad_;
    if (jac && jac[0]) {
      for (int k = 0; k < kAngleSize; ++k) jac[0][k] = k == index_ ? inv_sigma_1_rad_ : 0.0;
    }
    return true;
  }

 private:
  int index_;
  double prior_rad_, inv_sigma_1_rad_;
};

// An inner constraint on the estimated angles (the gauge of a free network): a linear
// combination of them held at a value, r = (sum_i w_i . angles_i - value) / sigma_gauge. The
// stand's common rotation about case z, the mean gamma, is one the data cannot see at all
// (docs/physics.md section 11: rotating every E by R3(g) is the same as rotating K, Wn and every
// w0); tilts common to the positions of a start are others that a plan may see only at second
// order, the start's turn-on drift absorbing them at first.
// Ceres 2.1 has no equality constraints; a soft constraint on an (almost) unobservable direction
// changes nothing else at the optimum (the data cost is flat along it), and leaves that direction
// a variance sigma_gauge^2, negligible and well conditioned, instead of a singular Hessian.
class AngleGaugeResidual : public ceres::CostFunction {
 public:
  // weights: per position block (alpha, beta, gamma); r = (sum w . angles - value) / sigma.
  AngleGaugeResidual(std::vector<std::array<double, kAngleSize>> weights, double value_rad,
                     double sigma_rad)
      : weights_(std::move(weights)), value_rad_(value_rad), inv_sigma_(1.0 / sigma_rad) {
    set_num_residuals(1);
    for (size_t i = 0; i < weights_.size(); ++i)
      mutable_parameter_block_sizes()->push_back(kAngleSize);
  }
  // The mean of one component (alpha 0, beta 1, gamma 2) over `positions` blocks.
  static AngleGaugeResidual* Mean(int positions, int component, double sigma_rad) {
    std::vector<std::array<double, kAngleSize>> w(positions, {0.0, 0.0, 0.0});
    for (auto& a : w) a[component] = 1.0 / positions;
    return new AngleGaugeResidual(std::move(w), 0.0, sigma_rad);
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    r[0] = -value_rad_ * inv_sigma_;
    for (size_t i = 0; i < weights_.size(); ++i)
      for (int k = 0; k < kAngleSize; ++k) r[0] += p[i][k] * weights_[i][k] * inv_sigma_;
    if (jac)
      for (size_t i = 0; i < weights_.size(); ++i)
        if (jac[i])
          for (int k = 0; k < kAngleSize; ++k) jac[i][k] = weights_[i][k] * inv_sigma_;
    return true;
  }

 private:
  std::vector<std::array<double, kAngleSize>> weights_;
  double value_rad_, inv_sigma_;
};

}  // namespace dtg
