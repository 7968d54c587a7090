#include "dtg/estimators/consistency/drift_walk.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "dtg/units.h"

namespace dtg {

Eigen::MatrixXd DriftWalkCovariance(const std::vector<double>& t_start_s,
                                    const std::vector<double>& duration_s, double walk_deg_h_rth) {
  const int n = static_cast<int>(t_start_s.size());
  const double q2 = walk_deg_h_rth * walk_deg_h_rth / kSecondsPerHour;  // deg^2/h^2 per s
  const double t0 = n ? *std::min_element(t_start_s.begin(), t_start_s.end()) : 0.0;
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double ai = t_start_s[i] - t0, aj = t_start_s[j] - t0;
      if (i == j)
        c(i, j) = q2 * (ai + duration_s[i] / 3.0);
      else
        c(i, j) = ai < aj ? q2 * (ai + duration_s[i] / 2.0) : q2 * (aj + duration_s[j] / 2.0);
    }
  return c;
}

Eigen::MatrixXd StartWalkCovariance_mA2(const MeasurementSet& set, const std::vector<int>& rows,
                                        const Eigen::Matrix2d& K, double walk_deg_h_rth) {
  const int n = static_cast<int>(rows.size());
  std::vector<double> t, d;
  for (int i : rows) {
    t.push_back(*set.rows[i].t_start_s);
    d.push_back(*set.rows[i].duration_s);
  }
  const Eigen::MatrixXd c = DriftWalkCovariance(t, d, walk_deg_h_rth);
  const Eigen::Matrix2d Kinv = K.inverse();
  const Eigen::Matrix2d S = Kinv * Kinv.transpose();
  Eigen::MatrixXd C(2 * n, 2 * n);
  for (int k = 0; k < n; ++k)
    for (int m = 0; m < n; ++m) C.block<2, 2>(2 * k, 2 * m) = c(k, m) * S;
  return C;
}

bool HasDwellTimes(const MeasurementSet& set) {
  for (const MeasurementRow& r : set.rows)
    if (!r.t_start_s || !r.duration_s) return false;
  return !set.rows.empty();
}

std::vector<Eigen::MatrixXd> SeedInputCovariance(const EightPositionProblem& p,
                                                 const MeasurementSet& set,
                                                 const Eigen::Matrix2d& K, double walk_deg_h_rth) {
  const Eigen::Matrix2d Kinv = K.inverse();
  const Eigen::Matrix2d S = Kinv * Kinv.transpose();
  std::vector<Eigen::MatrixXd> out;
  std::vector<std::vector<int>> of_start(p.starts.size());  // each start's observations, in order
  for (size_t i = 0; i < p.observations.size(); ++i)
    of_start[p.observations[i].start_index].push_back(static_cast<int>(i));
  for (size_t st = 0; st < p.starts.size(); ++st) {
    const std::vector<int>& obs = of_start[st];
    const int n = static_cast<int>(obs.size());
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    // Its rows, and which observation (local index) each averages into.
    std::vector<double> t, d;
    std::vector<int> local;
    for (int k = 0; k < n; ++k) {
      const PositionObservation& o = p.observations[obs[k]];
      if (o.sigma_J_mA) C.block<2, 2>(2 * k, 2 * k) = o.sigma_J_mA->cwiseAbs2().asDiagonal();
      for (int j = p.set_rows_begin[obs[k]]; j < p.set_rows_begin[obs[k] + 1]; ++j) {
        const int r = p.set_rows[j];
        t.push_back(*set.rows[r].t_start_s);
        d.push_back(*set.rows[r].duration_s);
        local.push_back(k);
      }
    }
    if (static_cast<int>(local.size()) > kMaxWalkBlockRows) {
      // As the gate and the joint fit: a longer start keeps the diagonal.
      out.push_back(std::move(C));
      continue;
    }
    const Eigen::MatrixXd c = DriftWalkCovariance(t, d, walk_deg_h_rth);
    for (size_t a = 0; a < local.size(); ++a)
      for (size_t b = 0; b < local.size(); ++b) {
        const double w =
            1.0 / (p.observations[obs[local[a]]].rows * p.observations[obs[local[b]]].rows);
        C.block<2, 2>(2 * local[a], 2 * local[b]) += w * c(a, b) * S;
      }
    out.push_back(std::move(C));
  }
  return out;
}

}  // namespace dtg
