// The model of one measurement row in current space with its Jacobians in closed form, written
// once: what the joint fit's residual, the stand's lock-repeatability term (in the simulator and
// in the estimators) and every other user of dJ/d(parameters) call. The template
// PredictCurrents_mA of dtg_model.h is the same model for any scalar type: its central differences
// (tests/core/current_model_test.cc) and its Ceres autodiff (tests/estimators/joint/
// residual_test.cc) are the test oracles of this one.
//
//   At = E(alpha, beta, gamma) B,  B = A(theta, phi) R3(psi)      (docs/physics.md section 5)
//   b  = w_c - w0 - Wn n - wh nz n,  w_c = At w_g,  n = At e3
//   J^ = K^-1 b                                                   (seed eq. 2 solved for J)
// and, with d(K^-1) = -K^-1 dK K^-1:
//   dJ^/dK(row, col) = -K^-1 e_row J^_col          dJ^/dw0 = -K^-1
//   dJ^/dWn(row, col) = -K^-1 e_row n_col          dJ^/dwh = -K^-1 nz n
//   dJ^/dangle_k = K^-1 (dw - Wn dn - wh (dnz n + nz dn)),  dw = dE_k B w_g,  dn = dE_k B e3
// where (row, col) and the sign of each parameter in K and Wn come from the parameter table.
// GTSAM's evaluateError(x, H) shape: the Jacobians are filled only when asked for.
#pragma once

#include <Eigen/Core>
#include <array>

#include "dtg/dtg_model.h"
#include "dtg/rotations.h"

namespace dtg {

// What a row's nominal set position B presents before the orientation error E.
struct NominalRow {
  Eigen::Vector3d Bw_deg_h;  // B w_g: the Earth rate in the nominal case frame
  Eigen::Vector3d Be3;       // B e3: "up" in the nominal case frame (specific force, g)
};
NominalRow NominalRowOf(const Mat3<double>& set_position_R_c_g, const Eigen::Vector3d& w_g_deg_h);

// dJ^/d(block) of one row, mA per unit of each parameter (angles: per rad), each row of every
// block multiplied by PredictCurrentsWithJacobians_mA's row_scale.
struct CurrentJacobians {
  Eigen::Matrix<double, 2, kScaleSize> scale;
  Eigen::Matrix<double, 2, kGDriftSize> gdrift;
  Eigen::Vector2d wh;
  Eigen::Matrix<double, 2, kStartDriftSize> w0;
  Eigen::Matrix<double, 2, kAngleSize> angles;
};

// J^ of one row, mA. With H, also its Jacobians; `row_scale` multiplies row i of each of them
// (1/sigma_J gives the whitened Jacobian directly, ones the plain one); `angles` false leaves
// H->angles untouched (the one block that needs the rotation derivatives).
Eigen::Vector2d PredictCurrentsWithJacobians_mA(const double* scale, const double* gdrift,
                                                double wh, const double* w0,
                                                const double* angles_rad, const NominalRow& row,
                                                CurrentJacobians* H = nullptr,
                                                const Eigen::Vector2d& row_scale = {1.0, 1.0},
                                                bool angles = true);

// The variance, mA^2, that the stand's locking repeatability adds to the mean currents of one
// visit: each lock adds random extra angles of 1-sigma s_lock, so var = diag(G G^T) s_lock^2
// with G = dJ^/d(alpha, beta, gamma) at the position's angles (GUM type B). Zero for s_lock <= 0.
Eigen::Vector2d LockRepeatabilityVariance_mA2(const GyroParameters& gyro,
                                              const Mat3<double>& set_position_R_c_g,
                                              const std::array<double, 3>& passport_rad,
                                              const Eigen::Vector3d& w_g_deg_h,
                                              double lock_sigma_rad);

}  // namespace dtg
