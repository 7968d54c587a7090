#include "dtg/plan_optimize/drift.h"

#include <cmath>

#include "dtg/units.h"

namespace dtg::plan_opt {

DriftScore DriftOf(const Evaluation& e, const Eigen::Matrix2d& K, double q_deg_h_per_rth,
                   const Eigen::VectorXd& factor) {
  const int ng = static_cast<int>(e.gain.rows());
  const int V = static_cast<int>(e.t_mid_s.size());
  const Eigen::Matrix2d Kinv = K.inverse();
  DriftScore d;
  d.linear_bias = Eigen::MatrixXd::Zero(ng, 2);
  std::vector<Eigen::MatrixXd> g(static_cast<std::size_t>(V));  // gain_v K^-1, gyro x 2
  for (int v = 0; v < V; ++v) {
    g[static_cast<std::size_t>(v)] = e.gain.block(0, 2 * v, ng, 2) * Kinv;
    d.linear_bias -=
        g[static_cast<std::size_t>(v)] * (e.t_mid_s[static_cast<std::size_t>(v)] / kSecondsPerHour);
  }
  const double q2 = q_deg_h_per_rth * q_deg_h_per_rth;  // (deg/h)^2 per hour
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(ng, ng);
  for (int i = 0; i < V; ++i)
    for (int j = 0; j < V; ++j) {
      const std::size_t ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      if (e.start_of[ui] != e.start_of[uj]) continue;
      const std::size_t first = i <= j ? ui : uj;
      const double a_h = (e.t_mid_s[first] - e.dwell_s[first] / 2.0) / kSecondsPerHour;
      const double T_h = e.dwell_s[first] / kSecondsPerHour;
      const double c = q2 * (a_h + T_h * (i == j ? 1.0 / 3.0 : 0.5));
      cov += c * g[ui] * g[uj].transpose();
    }
  d.walk_sigma = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int p = 0; p < ng; ++p) {
    if (!(factor(p) > 0)) continue;
    d.linear = std::max(d.linear, factor(p) * d.linear_bias.row(p).norm());
    d.walk = std::max(d.walk, factor(p) * d.walk_sigma(p));
  }
  return d;
}

}  // namespace dtg::plan_opt
