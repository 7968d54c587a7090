#include "dtg/current_model.h"

namespace dtg {

NominalRow NominalRowOf(const Mat3<double>& set_position_R_c_g, const Eigen::Vector3d& w_g_deg_h) {
  return {set_position_R_c_g * w_g_deg_h, set_position_R_c_g.col(2)};
}

Eigen::Vector2d PredictCurrentsWithJacobians_mA(const double* scale, const double* gdrift,
                                                double wh, const double* w0, const double* a,
                                                const NominalRow& row, CurrentJacobians* H,
                                                const Eigen::Vector2d& row_scale, bool angles) {
  const Mat3<double> E = OrientationError(a[kAlpha], a[kBeta], a[kGamma]);
  const Eigen::Vector3d w_c = E * row.Bw_deg_h, n = E * row.Be3;
  const Eigen::Matrix2d K = ModelMatrix(Block::kScale, scale);
  const Eigen::Matrix2d Wn = ModelMatrix(Block::kGDrift, gdrift);
  const Eigen::Vector2d b = w_c.head<2>() - Eigen::Vector2d(w0[kW0x], w0[kW0y]) - Wn * n.head<2>() -
                            wh * n(2) * n.head<2>();
  const double det = K.determinant();
  Eigen::Matrix2d K_inv;
  K_inv << K(1, 1), -K(0, 1), -K(1, 0), K(0, 0);
  K_inv /= det;
  const Eigen::Vector2d J = K_inv * b;
  if (!H) return J;
  const Eigen::Matrix2d S_K_inv = row_scale.asDiagonal() * K_inv;
  for (const ParameterInfo& p : kGyroParameterTable) {
    if (p.block == Block::kScale) {
      H->scale.col(p.index) = -S_K_inv.col(p.row) * J(p.col);
    } else if (p.block == Block::kGDrift) {
      const Eigen::Vector2d d = S_K_inv.col(p.row) * n(p.col);
      H->gdrift.col(p.index) = p.sign > 0 ? Eigen::Vector2d(-d) : d;
    }
  }
  H->wh = -S_K_inv * (n(2) * n.head<2>());
  H->w0 = -S_K_inv;
  if (angles) {
    const std::array<Mat3<double>, 3> dE =
        OrientationErrorDerivatives(a[kAlpha], a[kBeta], a[kGamma]);
    for (int k = 0; k < kAngleSize; ++k) {
      const Eigen::Vector3d dw = dE[k] * row.Bw_deg_h, dn = dE[k] * row.Be3;
      const Eigen::Vector2d db =
          dw.head<2>() - Wn * dn.head<2>() - wh * (dn(2) * n.head<2>() + n(2) * dn.head<2>());
      H->angles.col(k) = S_K_inv * db;
    }
  }
  return J;
}

Eigen::Vector2d LockRepeatabilityVariance_mA2(const GyroParameters& gyro,
                                              const Mat3<double>& set_position_R_c_g,
                                              const std::array<double, 3>& passport_rad,
                                              const Eigen::Vector3d& w_g_deg_h,
                                              double lock_sigma_rad) {
  if (!(lock_sigma_rad > 0.0)) return Eigen::Vector2d::Zero();
  const double w0[kStartDriftSize] = {0.0, 0.0};  // G does not depend on w0
  CurrentJacobians H;
  PredictCurrentsWithJacobians_mA(gyro.scale_deg_h_mA.data(), gyro.gdrift_deg_h_g.data(),
                                  gyro.wh_deg_h_g2, w0, passport_rad.data(),
                                  NominalRowOf(set_position_R_c_g, w_g_deg_h), &H);
  return lock_sigma_rad * lock_sigma_rad * (H.angles * H.angles.transpose()).diagonal();
}

}  // namespace dtg
