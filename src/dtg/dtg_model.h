// The DTG error model of seed eq. 2 / eq. 6 (docs/physics.md section 7), written once as templates and
// used by every estimator, the simulator and the tests, so that they cannot disagree.
//
//   w0x + wgx*nx - wkvx*ny + wh*nx*nz + Kx *Jx + Kxy*Jy = w_x
//   w0y + wkvy*nx + wgy*ny + wh*ny*nz + Kyx*Jx + Ky *Jy = w_y
//
// i.e. K J + w0 + Wn n + wh nz n = w_case(x, y), with
//   K  = [[Kx, Kxy], [Kyx, Ky]]      deg/h/mA   command-rate scale factors and cross-couplings
//   Wn = [[wgx, -wkvx], [wkvy, wgy]] deg/h/g    mass-unbalance (wg) and quadrature (wkv) drifts
//   w0 = (w0x, w0y)                  deg/h      drift of one turn-on ("start")
//   wh                               deg/h/g^2  anisoelastic drift
//   w_case = At (0, w_r, w_b)        deg/h      Earth rate seen by the case
//   n      = At (0, 0, 1)            g          specific force at rest (points up) in the case
//   J = (Jx, Jy)                     mA         torquer currents
//
// Parameter blocks are grouped by physical meaning (docs/developing.md rule 5); their layouts are below so
// that Ceres blocks, result I/O and the simulator use the same index names.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>

#include "dtg/rotations.h"

namespace dtg {

// Scale block, deg/h/mA.
enum ScaleIndex { kKx = 0, kKxy = 1, kKyx = 2, kKy = 3, kScaleSize = 4 };
// g-dependent drift block, deg/h/g.
enum GDriftIndex { kWgx = 0, kWgy = 1, kWkvx = 2, kWkvy = 3, kGDriftSize = 4 };
// Turn-on drift block, deg/h.
enum StartDriftIndex { kW0x = 0, kW0y = 1, kStartDriftSize = 2 };
// Orientation-error block of one stand position, rad.
enum AngleIndex { kAlpha = 0, kBeta = 1, kGamma = 2, kAngleSize = 3 };

// The parameters of one gyro that do not change between starts.
struct GyroParameters {
  std::array<double, kScaleSize> scale_deg_h_mA{};   // Kx, Kxy, Kyx, Ky
  std::array<double, kGDriftSize> gdrift_deg_h_g{};  // wgx, wgy, wkvx, wkvy
  double wh_deg_h_g2 = 0.0;                          // anisoelastic

  Eigen::Matrix2d K() const {
    Eigen::Matrix2d k;
    k << scale_deg_h_mA[kKx], scale_deg_h_mA[kKxy], scale_deg_h_mA[kKyx], scale_deg_h_mA[kKy];
    return k;
  }
  Eigen::Matrix2d Wn() const {
    Eigen::Matrix2d w;
    w << gdrift_deg_h_g[kWgx], -gdrift_deg_h_g[kWkvx], gdrift_deg_h_g[kWkvy], gdrift_deg_h_g[kWgy];
    return w;
  }
  void SetK(const Eigen::Matrix2d& k) {
    scale_deg_h_mA = {k(0, 0), k(0, 1), k(1, 0), k(1, 1)};
  }
  void SetWn(const Eigen::Matrix2d& w) {
    gdrift_deg_h_g = {w(0, 0), w(1, 1), -w(0, 1), w(1, 0)};
  }
};

// What one stand position presents to the gyro: Earth rate and specific force in the case.
template <typename T>
struct CaseInputs {
  Eigen::Matrix<T, 3, 1> w_c_deg_h;  // Earth rate in the case frame
  Eigen::Matrix<T, 3, 1> n_c_g;      // specific force in the case frame, units of g
};

// w_case = At w_g, n = At (0,0,1) (docs/physics.md section 5).
template <typename T>
CaseInputs<T> CaseInputsOf(const Mat3<T>& At, const Eigen::Vector3d& w_g_deg_h) {
  CaseInputs<T> in;
  in.w_c_deg_h = At * w_g_deg_h.cast<T>();
  in.n_c_g = At.col(2);
  return in;
}

// The g-dependent part Wn n + wh nz n, deg/h.
template <typename T>
Eigen::Matrix<T, 2, 1> GDependentDrift(const T* gdrift, const T& wh, const Eigen::Matrix<T, 3, 1>& n) {
  Eigen::Matrix<T, 2, 1> d;
  d(0) = gdrift[kWgx] * n(0) - gdrift[kWkvx] * n(1) + wh * n(0) * n(2);
  d(1) = gdrift[kWkvy] * n(0) + gdrift[kWgy] * n(1) + wh * n(1) * n(2);
  return d;
}

// Left side minus right side of seed eq. 2 for measured currents J: the rate residual, deg/h.
template <typename T, typename TJ>
Eigen::Matrix<T, 2, 1> RateResidual_deg_h(const T* scale, const T* gdrift, const T& wh,
                                          const T* w0, const CaseInputs<T>& in,
                                          const Eigen::Matrix<TJ, 2, 1>& J_mA) {
  const Eigen::Matrix<T, 2, 1> g = GDependentDrift(gdrift, wh, in.n_c_g);
  Eigen::Matrix<T, 2, 1> r;
  r(0) = w0[kW0x] + g(0) + scale[kKx] * T(J_mA(0)) + scale[kKxy] * T(J_mA(1)) - in.w_c_deg_h(0);
  r(1) = w0[kW0y] + g(1) + scale[kKyx] * T(J_mA(0)) + scale[kKy] * T(J_mA(1)) - in.w_c_deg_h(1);
  return r;
}

// The currents that null the rotor in steady state: J = K^-1 (w_case - w0 - Wn n - wh nz n), mA.
template <typename T>
Eigen::Matrix<T, 2, 1> PredictCurrents_mA(const T* scale, const T* gdrift, const T& wh, const T* w0,
                                          const CaseInputs<T>& in) {
  const Eigen::Matrix<T, 2, 1> g = GDependentDrift(gdrift, wh, in.n_c_g);
  const T bx = in.w_c_deg_h(0) - w0[kW0x] - g(0);
  const T by = in.w_c_deg_h(1) - w0[kW0y] - g(1);
  // Explicit 2x2 inverse: cheap, and differentiable by Jets without pivoting branches.
  const T det = scale[kKx] * scale[kKy] - scale[kKxy] * scale[kKyx];
  Eigen::Matrix<T, 2, 1> J;
  J(0) = (scale[kKy] * bx - scale[kKxy] * by) / det;
  J(1) = (-scale[kKyx] * bx + scale[kKx] * by) / det;
  return J;
}

}  // namespace dtg
