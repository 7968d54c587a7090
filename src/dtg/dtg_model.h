// The DTG error model of seed eq. 2 / eq. 6 (docs/physics.md section 7), written once as templates
// and used by every estimator, the simulator and the tests, so that they cannot disagree.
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
// The parameters' identities (names, units, blocks, their place and sign in K and Wn) are the
// table of dtg/parameters.h; K and Wn are assembled from it, so the sign of wkvx is written once.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>

#include "dtg/parameters.h"
#include "dtg/rotations.h"

namespace dtg {

// The 2x2 model matrix of a block (K from scale, Wn from gdrift): element (row, col) of each of
// the block's table entries is sign * value.
template <typename T>
Eigen::Matrix<T, 2, 2> ModelMatrix(Block block, const T* values) {
  Eigen::Matrix<T, 2, 2> m;
  for (const ParameterInfo& p : kGyroParameterTable)
    if (p.block == block) m(p.row, p.col) = p.sign > 0 ? values[p.index] : -values[p.index];
  return m;
}

// The parameters of one gyro that do not change between starts, stored by block (the layouts of
// dtg/parameters.h); a table entry reads and writes its value through Value().
struct GyroParameters {
  std::array<double, kScaleSize> scale_deg_h_mA{};   // layout ScaleIndex
  std::array<double, kGDriftSize> gdrift_deg_h_g{};  // layout GDriftIndex
  double wh_deg_h_g2 = 0.0;                          // anisoelastic

  double& Value(const ParameterInfo& p) { return ValueOf(*this, p); }
  double Value(const ParameterInfo& p) const { return ValueOf(*this, p); }

  Eigen::Matrix2d K() const { return ModelMatrix(Block::kScale, scale_deg_h_mA.data()); }
  Eigen::Matrix2d Wn() const { return ModelMatrix(Block::kGDrift, gdrift_deg_h_g.data()); }
  void SetK(const Eigen::Matrix2d& k) { SetFromMatrix(Block::kScale, k); }
  void SetWn(const Eigen::Matrix2d& w) { SetFromMatrix(Block::kGDrift, w); }

 private:
  template <typename Self>  // GyroParameters or const GyroParameters
  static auto ValueOf(Self& self, const ParameterInfo& p) -> decltype((self.wh_deg_h_g2)) {
    switch (p.block) {
      case Block::kScale:
        return self.scale_deg_h_mA[p.index];
      case Block::kGDrift:
        return self.gdrift_deg_h_g[p.index];
      default:
        return self.wh_deg_h_g2;
    }
  }
  void SetFromMatrix(Block block, const Eigen::Matrix2d& m) {
    for (const ParameterInfo& p : kGyroParameterTable)
      if (p.block == block) Value(p) = p.sign > 0 ? m(p.row, p.col) : -m(p.row, p.col);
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

// The g-dependent part Wn n + wh nz n, deg/h, for a given Wn.
template <typename T>
Eigen::Matrix<T, 2, 1> GDependentDrift(const Eigen::Matrix<T, 2, 2>& Wn, const T& wh,
                                       const Eigen::Matrix<T, 3, 1>& n) {
  Eigen::Matrix<T, 2, 1> d;
  d(0) = Wn(0, 0) * n(0) + Wn(0, 1) * n(1) + wh * n(0) * n(2);
  d(1) = Wn(1, 0) * n(0) + Wn(1, 1) * n(1) + wh * n(1) * n(2);
  return d;
}
// The same from the gdrift block.
template <typename T>
Eigen::Matrix<T, 2, 1> GDependentDrift(const T* gdrift, const T& wh,
                                       const Eigen::Matrix<T, 3, 1>& n) {
  return GDependentDrift(ModelMatrix(Block::kGDrift, gdrift), wh, n);
}

// Left side minus right side of seed eq. 2 for measured currents J, given the model matrices:
// the rate residual K J + w0 + Wn n + wh nz n - w_case, deg/h (x, y).
template <typename T, typename TJ>
Eigen::Matrix<T, 2, 1> RateResidual_deg_h(const Eigen::Matrix<T, 2, 2>& K,
                                          const Eigen::Matrix<T, 2, 2>& Wn, const T& wh,
                                          const Eigen::Matrix<T, 2, 1>& w0, const CaseInputs<T>& in,
                                          const Eigen::Matrix<TJ, 2, 1>& J_mA) {
  const Eigen::Matrix<T, 2, 1> g = GDependentDrift(Wn, wh, in.n_c_g);
  Eigen::Matrix<T, 2, 1> r;
  r(0) = w0(0) + g(0) + K(0, 0) * T(J_mA(0)) + K(0, 1) * T(J_mA(1)) - in.w_c_deg_h(0);
  r(1) = w0(1) + g(1) + K(1, 0) * T(J_mA(0)) + K(1, 1) * T(J_mA(1)) - in.w_c_deg_h(1);
  return r;
}
// The same from the parameter blocks (layouts of dtg/parameters.h).
template <typename T, typename TJ>
Eigen::Matrix<T, 2, 1> RateResidual_deg_h(const T* scale, const T* gdrift, const T& wh, const T* w0,
                                          const CaseInputs<T>& in,
                                          const Eigen::Matrix<TJ, 2, 1>& J_mA) {
  return RateResidual_deg_h(ModelMatrix(Block::kScale, scale), ModelMatrix(Block::kGDrift, gdrift),
                            wh, Eigen::Matrix<T, 2, 1>(w0[kW0x], w0[kW0y]), in, J_mA);
}

// The currents that null the rotor in steady state: J = K^-1 (w_case - w0 - Wn n - wh nz n), mA.
template <typename T>
Eigen::Matrix<T, 2, 1> PredictCurrents_mA(const T* scale, const T* gdrift, const T& wh, const T* w0,
                                          const CaseInputs<T>& in) {
  const Eigen::Matrix<T, 2, 1> g = GDependentDrift(gdrift, wh, in.n_c_g);
  const T bx = in.w_c_deg_h(0) - w0[kW0x] - g(0);
  const T by = in.w_c_deg_h(1) - w0[kW0y] - g(1);
  // Explicit 2x2 inverse: cheap, and differentiable by Jets without pivoting branches.
  const Eigen::Matrix<T, 2, 2> K = ModelMatrix(Block::kScale, scale);
  const T det = K(0, 0) * K(1, 1) - K(0, 1) * K(1, 0);
  Eigen::Matrix<T, 2, 1> J;
  J(0) = (K(1, 1) * bx - K(0, 1) * by) / det;
  J(1) = (-K(1, 0) * bx + K(0, 0) * by) / det;
  return J;
}

}  // namespace dtg
