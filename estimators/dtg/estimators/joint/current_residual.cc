#include "dtg/estimators/joint/current_residual.h"

#include <array>

namespace dtg {

bool WhitenedCurrentResidual::Evaluate(double const* const* p, double* residual,
                                       double** jac) const {
  const double* scale = p[0];
  const double* gdrift = p[1];
  const double wh = p[2][0];
  const double* w0 = p[3];
  const double* a = p[4];
  const Mat3<double> E = OrientationError(a[kAlpha], a[kBeta], a[kGamma]);
  const Eigen::Vector3d w_c = E * Bw_, n = E * Be3_;
  Eigen::Matrix2d K;
  K << scale[kKx], scale[kKxy], scale[kKyx], scale[kKy];
  Eigen::Matrix2d Wn;
  Wn << gdrift[kWgx], -gdrift[kWkvx], gdrift[kWkvy], gdrift[kWgy];
  const Eigen::Vector2d b =
      w_c.head<2>() - Eigen::Vector2d(w0[kW0x], w0[kW0y]) - Wn * n.head<2>() - wh * n(2) * n.head<2>();
  const double det = K.determinant();
  Eigen::Matrix2d K_inv;
  K_inv << K(1, 1), -K(0, 1), -K(1, 0), K(0, 0);
  K_inv /= det;
  const Eigen::Vector2d J = K_inv * b;
  residual[0] = (J(0) - J_mA_(0)) * inv_sigma_1_mA_(0);
  residual[1] = (J(1) - J_mA_(1)) * inv_sigma_1_mA_(1);
  if (!jac) return true;
  // Each column d(J^)/dp is whitened row by row; Ceres wants row-major 2 x size blocks.
  const Eigen::Matrix2d W_K_inv = inv_sigma_1_mA_.asDiagonal() * K_inv;
  auto put = [](double* block, int size, int col, const Eigen::Vector2d& v) {
    block[col] = v(0);
    block[size + col] = v(1);
  };
  if (jac[0]) {  // Kx, Kxy, Kyx, Ky: dK = e_i e_j^T
    put(jac[0], 4, kKx, -W_K_inv.col(0) * J(0));
    put(jac[0], 4, kKxy, -W_K_inv.col(0) * J(1));
    put(jac[0], 4, kKyx, -W_K_inv.col(1) * J(0));
    put(jac[0], 4, kKy, -W_K_inv.col(1) * J(1));
  }
  if (jac[1]) {  // Wn n = (wgx nx - wkvx ny, wkvy nx + wgy ny)
    put(jac[1], 4, kWgx, -W_K_inv.col(0) * n(0));
    put(jac[1], 4, kWgy, -W_K_inv.col(1) * n(1));
    put(jac[1], 4, kWkvx, W_K_inv.col(0) * n(1));
    put(jac[1], 4, kWkvy, -W_K_inv.col(1) * n(0));
  }
  if (jac[2]) put(jac[2], 1, 0, -W_K_inv * (n(2) * n.head<2>()));
  if (jac[3]) {
    put(jac[3], 2, kW0x, -W_K_inv.col(0));
    put(jac[3], 2, kW0y, -W_K_inv.col(1));
  }
  if (jac[4]) {
    const std::array<Mat3<double>, 3> dE =
        OrientationErrorDerivatives(a[kAlpha], a[kBeta], a[kGamma]);
    for (int k = 0; k < kAngleSize; ++k) {
      const Eigen::Vector3d dw = dE[k] * Bw_, dn = dE[k] * Be3_;
      const Eigen::Vector2d db =
          dw.head<2>() - Wn * dn.head<2>() - wh * (dn(2) * n.head<2>() + n(2) * dn.head<2>());
      put(jac[4], 3, k, W_K_inv * db);
    }
  }
  return true;
}

}  // namespace dtg
