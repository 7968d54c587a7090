// Passive elementary rotations and the stand geometry of seed eq. 5 (docs/physics.md section 5).
//
// Every matrix is a frame transformation, x_case = At * x_geo, with the geographic frame
// xi-eta-zeta = East-North-Up.
//   R1(a) = [[1,0,0],[0,c,s],[0,-s,c]]
//   R2(a) = [[c,0,-s],[0,1,0],[s,0,c]]
//   R3(a) = [[c,s,0],[-s,c,0],[0,0,1]]
//   A(theta, phi)            = R3(phi) * R1(theta)        set position of the platform
//   E(alpha, beta, gamma)    = R3(gamma) * R2(beta) * R1(alpha)   orientation error in it
//   At                       = E * A * R3(psi)             psi: base azimuth about the vertical
// Templated so that the estimators can differentiate through them (ceres::Jet).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

namespace dtg {

template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <typename T>
Mat3<T> R1(const T& a_rad) {
  using std::cos;
  using std::sin;
  const T c = cos(a_rad), s = sin(a_rad);
  Mat3<T> m;
  m << T(1), T(0), T(0), T(0), c, s, T(0), -s, c;
  return m;
}

template <typename T>
Mat3<T> R2(const T& a_rad) {
  using std::cos;
  using std::sin;
  const T c = cos(a_rad), s = sin(a_rad);
  Mat3<T> m;
  m << c, T(0), -s, T(0), T(1), T(0), s, T(0), c;
  return m;
}

template <typename T>
Mat3<T> R3(const T& a_rad) {
  using std::cos;
  using std::sin;
  const T c = cos(a_rad), s = sin(a_rad);
  Mat3<T> m;
  m << c, s, T(0), -s, c, T(0), T(0), T(0), T(1);
  return m;
}

// Set position of the platform, seed eq. 5 (A_ij).
template <typename T>
Mat3<T> SetPosition(const T& theta_rad, const T& phi_rad) {
  return R3(phi_rad) * R1(theta_rad);
}

// Orientation error of the platform in one position, seed eq. 5 (E_ij).
template <typename T>
Mat3<T> OrientationError(const T& alpha_rad, const T& beta_rad, const T& gamma_rad) {
  return R3(gamma_rad) * R2(beta_rad) * R1(alpha_rad);
}

// Full transformation geographic (ENU) -> case: At = E(alpha,beta,gamma) A(theta,phi) R3(psi).
template <typename T>
Mat3<T> CaseFromGeo(const T& theta_rad, const T& phi_rad, const T& psi_rad, const T& alpha_rad,
                    const T& beta_rad, const T& gamma_rad) {
  return OrientationError(alpha_rad, beta_rad, gamma_rad) * SetPosition(theta_rad, phi_rad) *
         R3(psi_rad);
}

// Partial derivatives of OrientationError with respect to alpha, beta, gamma (rad^-1), from the
// same sines and cosines: dE/dalpha = R3 R2 R1', dE/dbeta = R3 R2' R1, dE/dgamma = R3' R2 R1.
inline std::array<Mat3<double>, 3> OrientationErrorDerivatives(double alpha_rad, double beta_rad,
                                                               double gamma_rad) {
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad);
  const double cb = std::cos(beta_rad), sb = std::sin(beta_rad);
  const double cg = std::cos(gamma_rad), sg = std::sin(gamma_rad);
  Mat3<double> r1, r2, r3, d1, d2, d3;
  r1 << 1, 0, 0, 0, ca, sa, 0, -sa, ca;
  r2 << cb, 0, -sb, 0, 1, 0, sb, 0, cb;
  r3 << cg, sg, 0, -sg, cg, 0, 0, 0, 1;
  d1 << 0, 0, 0, 0, -sa, ca, 0, -ca, -sa;
  d2 << -sb, 0, -cb, 0, 0, 0, cb, 0, -sb;
  d3 << -sg, cg, 0, -cg, -sg, 0, 0, 0, 0;
  return {r3 * r2 * d1, r3 * d2 * r1, d3 * r2 * r1};
}

// Inverse of OrientationError: the (alpha, beta, gamma) with R3(g) R2(b) R1(a) = E.
// Row 3 of E is (sin b, -cos b sin a, cos b cos a); column 1 is (cos g cos b, -sin g cos b, .).
// Valid for |beta| < 90 deg.
inline Eigen::Vector3d OrientationAngles(const Mat3<double>& E) {
  const double beta = std::asin(std::clamp(E(2, 0), -1.0, 1.0));
  const double alpha = std::atan2(-E(2, 1), E(2, 2));
  const double gamma = std::atan2(-E(1, 0), E(0, 0));
  return {alpha, beta, gamma};
}

}  // namespace dtg
