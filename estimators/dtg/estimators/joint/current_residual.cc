#include "dtg/estimators/joint/current_residual.h"

namespace dtg {

bool WhitenedCurrentResidual::Evaluate(double const* const* p, double* residual,
                                       double** jac) const {
  CurrentJacobians H;
  const bool angles = jac && jac[4];
  const Eigen::Vector2d J = PredictCurrentsWithJacobians_mA(
      p[0], p[1], p[2][0], p[3], p[4], row_, jac ? &H : nullptr, inv_sigma_1_mA_, angles);
  residual[0] = (J(0) - J_mA_(0)) * inv_sigma_1_mA_(0);
  residual[1] = (J(1) - J_mA_(1)) * inv_sigma_1_mA_(1);
  if (!jac) return true;
  // Ceres wants row-major 2 x size blocks.
  auto put = [](double* block, const auto& m) {
    const int cols = static_cast<int>(m.cols());
    for (int c = 0; c < cols; ++c) {
      block[c] = m(0, c);
      block[cols + c] = m(1, c);
    }
  };
  if (jac[0]) put(jac[0], H.scale);
  if (jac[1]) put(jac[1], H.gdrift);
  if (jac[2]) put(jac[2], H.wh);
  if (jac[3]) put(jac[3], H.w0);
  if (jac[4]) put(jac[4], H.angles);
  return true;
}

}  // namespace dtg
