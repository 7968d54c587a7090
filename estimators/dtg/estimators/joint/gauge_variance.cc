#include "dtg/estimators/joint/gauge_variance.h"

#include <algorithm>
#include <cmath>

namespace dtg {

GaugeVariance AddGaugeVariance(const std::vector<InnerConstraint>& constraints,
                               const std::vector<std::string>& labels,
                               const std::vector<std::array<double, 3>>& angles_rad,
                               std::optional<double> given_sigma_rad, HeldDirectionSize size,
                               Eigen::MatrixXd* covariance_rad2) {
  GaugeVariance out;
  const int n = static_cast<int>(labels.size());
  Eigen::MatrixXd& C = *covariance_rad2;
  if (constraints.empty() || n == 0 || C.rows() != 3 * n) return out;
  out.given = given_sigma_rad.has_value();
  out.size = size;
  if (!out.given && n >= 2) {
    // The spread about the mean of each component: what the positions' true errors scatter by,
    // plus the estimates' own noise (kept: the passport errs on the safe side when the stand's
    // errors are small beside its sigmas, where the spread less the noise would say 0).
    for (int k = 0; k < 3; ++k) {
      double mean = 0.0;
      for (int p = 0; p < n; ++p) mean += angles_rad[p][k] / n;
      double spread = 0.0;
      for (int p = 0; p < n; ++p) spread += std::pow(angles_rad[p][k] - mean, 2) / (n - 1);
      out.scatter_rad[k] = std::sqrt(spread);
    }
  }
  for (const InnerConstraint& c : constraints) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(3 * n);
    for (int p = 0; p < n; ++p) {
      const auto w = c.weights.find(labels[p]);
      if (w == c.weights.end()) continue;
      for (int k = 0; k < 3; ++k) d[3 * p + k] = w->second[k];
    }
    const double largest = d.cwiseAbs().maxCoeff();
    if (largest == 0.0) {
      out.sigma_rad.push_back(0.0);
      continue;
    }
    d /= largest;  // the angles it moves most move by 1
    const double d2 = d.squaredNorm();
    double var_c = 0.0;
    if (out.given) {
      var_c = *given_sigma_rad * *given_sigma_rad;
    } else {
      double weighted = 0.0;  // sum_pk d_pk^2 s_k^2
      for (int p = 0; p < n; ++p)
        for (int k = 0; k < 3; ++k)
          weighted += d[3 * p + k] * d[3 * p + k] * std::pow(out.scatter_rad[k], 2);
      // independent: sum u^2 s^2 / |d|^2 with u = d / |d|; common: the d^2-weighted mean of s^2.
      var_c = size == HeldDirectionSize::kCommon ? weighted / d2 : weighted / (d2 * d2);
    }
    out.sigma_rad.push_back(std::sqrt(var_c));
    // The fit left (almost) nothing along d (the constraint's width): the direction's variance
    // is what the lab or the scatter says, not added to a variance the data gave.
    C += var_c * d * d.transpose();
  }
  return out;
}

}  // namespace dtg
