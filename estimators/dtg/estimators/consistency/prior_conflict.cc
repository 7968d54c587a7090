#include "dtg/estimators/consistency/prior_conflict.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "dtg/estimators/consistency/statistics.h"
#include "dtg/units.h"

namespace dtg {

PriorCheck CheckPriors(const CalibrationResult& result, const StandPassport& priors, double alpha) {
  PriorCheck out;
  if (!result.passport_deg || result.passport_covariance_rad2.size() == 0) return out;
  const std::vector<std::string>& labels = result.passport_labels;
  std::vector<int> index;  // into the covariance
  std::vector<PriorCheck::Angle> angles;
  for (size_t l = 0; l < labels.size(); ++l) {
    const auto e = priors.positions.find(labels[l]);
    if (e == priors.positions.end()) continue;
    for (int k = 0; k < 3; ++k) {
      if (!e->second.sigma_rad[k]) continue;
      PriorCheck::Angle a;
      a.label = labels[l];
      a.component = k;
      a.prior_rad = e->second.angles_rad[k];
      a.prior_sigma_rad = *e->second.sigma_rad[k];
      a.estimate_rad = result.passport_deg->at(labels[l])[k].value * kDegToRad;
      index.push_back(3 * static_cast<int>(l) + k);
      angles.push_back(a);
    }
  }
  const int m = static_cast<int>(index.size());
  if (m == 0) return out;
  Eigen::MatrixXd V(m, m);
  Eigen::VectorXd r(m);
  for (int i = 0; i < m; ++i) {
    r[i] = angles[i].estimate_rad - angles[i].prior_rad;
    for (int j = 0; j < m; ++j)
      V(i, j) = (i == j ? std::pow(angles[i].prior_sigma_rad, 2) : 0.0) -
                result.passport_covariance_rad2(index[i], index[j]);
  }
  V = 0.5 * (V + V.transpose());
  // Pseudo-inverse on the directions the data inform: where the data take less than 1e-4 of
  // the prior's variance away (V below 1e-4 of the largest prior variance), the posterior is the
  // prior alone and there is nothing to test (the tilts a plan sees only at second order).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(V);
  double largest_prior = 0.0;
  for (const PriorCheck::Angle& a : angles)
    largest_prior = std::max(largest_prior, a.prior_sigma_rad * a.prior_sigma_rad);
  const double floor = 1e-4 * largest_prior;
  for (int k = 0; k < m; ++k) {
    const double ev = es.eigenvalues()[k];
    if (ev <= floor) continue;
    const double proj = es.eigenvectors().col(k).dot(r);
    out.chi2 += proj * proj / ev;
    ++out.dof;
  }
  double worst_z2 = 0.0;
  double sum[2] = {0.0, 0.0};
  int count[2] = {0, 0};
  for (int i = 0; i < m; ++i) {
    PriorCheck::Angle& a = angles[i];
    const double v = V(i, i);
    a.z = v > floor ? r[i] / std::sqrt(v) : 0.0;
    worst_z2 = std::max(worst_z2, a.z * a.z);
    if (v > floor) {
      const double s2 = a.prior_sigma_rad * a.prior_sigma_rad;
      const double d = r[i] * s2 / v;
      const int group = a.component == 2 ? 1 : 0;
      sum[group] += d * d - (s2 * s2 / v - s2);  // d^2 less the data's own variance
      ++count[group];
    }
  }
  if (out.dof == 0) return out;
  const double p_joint = ChiSquaredUpperTail(out.chi2, out.dof);
  const double p_worst = std::min(1.0, m * ChiSquaredUpperTail(worst_z2, 1));
  out.p_value = std::min(1.0, 2.0 * std::min(p_joint, p_worst));
  out.conflict = out.p_value < alpha;
  std::sort(angles.begin(), angles.end(),
            [](const PriorCheck::Angle& a, const PriorCheck::Angle& b) {
              return std::fabs(a.z) > std::fabs(b.z);
            });
  angles.resize(std::min<size_t>(angles.size(), 5));
  out.worst = angles;
  if (count[0] && sum[0] > 0) out.fitting_level_sigma_rad = std::sqrt(sum[0] / count[0]);
  if (count[1] && sum[1] > 0) out.fitting_azimuth_sigma_rad = std::sqrt(sum[1] / count[1]);
  return out;
}

}  // namespace dtg
