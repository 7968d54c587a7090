#include "dtg/lock_sensitivity.h"

#include <Eigen/LU>

namespace dtg {

Eigen::Matrix<double, 2, 3> CurrentSensitivityToAngles_mA_rad(
    const GyroParameters& gyro, double theta_rad, double phi_rad, double psi_rad,
    const std::array<double, 3>& passport_rad, const Eigen::Vector3d& w_g_deg_h) {
  const std::array<Mat3<double>, 3> dE = OrientationErrorDerivatives(
      passport_rad[kAlpha], passport_rad[kBeta], passport_rad[kGamma]);
  const Mat3<double> B = SetPosition(theta_rad, phi_rad) * R3(psi_rad);
  const Mat3<double> At =
      OrientationError(passport_rad[kAlpha], passport_rad[kBeta], passport_rad[kGamma]) * B;
  const Eigen::Vector3d n = At.col(2);
  const Eigen::Matrix2d Wn = gyro.Wn(), K_inv = gyro.K().inverse();
  const double wh = gyro.wh_deg_h_g2;
  Eigen::Matrix<double, 2, 3> G;
  for (int k = 0; k < 3; ++k) {
    const Mat3<double> dAt = dE[k] * B;
    const Eigen::Vector3d dw = dAt * w_g_deg_h, dn = dAt.col(2);
    const Eigen::Vector2d drate =
        dw.head<2>() - Wn * dn.head<2>() - wh * (dn(2) * n.head<2>() + n(2) * dn.head<2>());
    G.col(k) = K_inv * drate;
  }
  return G;
}

Eigen::Vector2d LockRepeatabilityVariance_mA2(const GyroParameters& gyro, double theta_rad,
                                              double phi_rad, double psi_rad,
                                              const std::array<double, 3>& passport_rad,
                                              const Eigen::Vector3d& w_g_deg_h,
                                              double lock_sigma_rad) {
  if (!(lock_sigma_rad > 0.0)) return Eigen::Vector2d::Zero();
  const Eigen::Matrix<double, 2, 3> G = CurrentSensitivityToAngles_mA_rad(
      gyro, theta_rad, phi_rad, psi_rad, passport_rad, w_g_deg_h);
  return lock_sigma_rad * lock_sigma_rad * (G * G.transpose()).diagonal();
}

}  // namespace dtg
