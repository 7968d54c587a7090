#include "dtg/estimators/consistency/noise_pooling.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dtg/estimators/consistency/statistics.h"
#include "dtg/estimators/seed/eight_position.h"

namespace dtg {

namespace {

// The unit a row's variance scales with: its duration, else its sample count, else 1.
std::vector<double> UnitsOf(const MeasurementSet& set, const std::vector<int>& rows) {
  bool duration = true, samples = true;
  for (int i : rows) {
    duration = duration && set.rows[i].duration_s && *set.rows[i].duration_s > 0.0;
    samples = samples && set.rows[i].samples && *set.rows[i].samples > 0;
  }
  std::vector<double> d;
  for (int i : rows)
    d.push_back(duration  ? *set.rows[i].duration_s
                : samples ? static_cast<double>(*set.rows[i].samples)
                          : 1.0);
  return d;
}

}  // namespace

NoisePooling PoolEstimatedNoise(MeasurementSet* set, double homogeneity_alpha) {
  NoisePooling out;
  bool all_pooled = true;
  double common = std::numeric_limits<double>::infinity();
  for (const auto& [gyro, rows] : RowsByGyro(*set)) {
    bool estimated = true;
    for (const int i : rows) {
      const MeasurementRow& r = set->rows[i];
      estimated = estimated && r.sigma_J_mA && r.sigma_dof;
    }
    if (!estimated || rows.empty()) continue;
    const std::vector<double> d = UnitsOf(*set, rows);
    std::vector<double> nus;  // the rows' own degrees of freedom (pooling overwrites them)
    for (int i : rows) nus.push_back(*set->rows[i].sigma_dof);
    for (int axis = 0; axis < 2; ++axis) {
      PooledNoise g;
      g.gyro = gyro;
      g.axis = axis;
      g.rows = static_cast<int>(rows.size());
      double sum_nu_v = 0.0, sum_nu_log_v = 0.0, sum_inv_nu = 0.0;
      bool positive = true;
      for (size_t k = 0; k < rows.size(); ++k) {
        const MeasurementRow& r = set->rows[rows[k]];
        const double nu = nus[k];
        const double v = (*r.sigma_J_mA)(axis) * (*r.sigma_J_mA)(axis)*d[k];
        positive = positive && v > 0.0;
        g.dof += nu;
        sum_nu_v += nu * v;
        sum_nu_log_v += nu * std::log(std::max(v, 1e-300));
        sum_inv_nu += 1.0 / nu;
      }
      const double sp2 = sum_nu_v / g.dof;
      const int k = g.rows;
      if (k >= 2 && positive) {
        const double c = 1.0 + (sum_inv_nu - 1.0 / g.dof) / (3.0 * (k - 1));
        const double T = (g.dof * std::log(sp2) - sum_nu_log_v) / c;
        g.bartlett_p = ChiSquaredUpperTail(T, k - 1);
      }
      // A row whose samples did not scatter (sigma 0: quantised) cannot enter Bartlett's test;
      // such a set is left as it is.
      g.pooled = k >= 2 && positive && g.bartlett_p >= homogeneity_alpha;
      g.level_mA = std::sqrt(sp2);
      if (g.pooled) {
        for (size_t j = 0; j < rows.size(); ++j) {
          MeasurementRow& r = set->rows[rows[j]];
          (*r.sigma_J_mA)(axis) = std::sqrt(sp2 / d[j]);
          r.sigma_dof = g.dof;
        }
        common = std::min(common, g.dof);
      } else {
        all_pooled = false;
      }
      out.groups.push_back(g);
    }
  }
  out.common_dof = (all_pooled && !out.groups.empty()) ? common : 0.0;
  return out;
}

}  // namespace dtg
