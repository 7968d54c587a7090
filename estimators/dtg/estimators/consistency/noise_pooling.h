// Pooling of estimated noise levels (docs/physics.md, "Honest uncertainty"). A row's sigma_J
// estimated from its own samples (16 batch means: 15 degrees of freedom) used as if known makes
// the weights and sigmas wrong by E[sigma^2 / s^2] = nu / (nu - 2) = 1.15 for nu = 15. The torquer
// current noise of one gyro is one process at every position of a session, so its level is
// estimated once from all rows: per gyro and axis, the per-unit-time variance s_i^2 d_i
// (d_i = duration_s, else samples, else 1) is pooled with weights nu_i,
//   s_p^2 = sum nu_i s_i^2 d_i / sum nu_i,   sigma_i = s_p / sqrt(d_i),   nu = sum nu_i,
// when Bartlett's test (Snedecor & Cochran, "Statistical Methods", sec. 17.3) does not reject
// that the rows share one level at `homogeneity_alpha`; otherwise the rows keep their own
// sigma and degrees of freedom, and the gate and the coverage factors use them per row.
#pragma once

#include <string>
#include <vector>

#include "dtg/measurements.h"

namespace dtg {

struct PooledNoise {
  std::string gyro;
  int axis = 0;             // 0: x, 1: y
  int rows = 0;             // rows that entered
  double dof = 0.0;         // sum of their degrees of freedom
  double bartlett_p = 1.0;  // p-value of Bartlett's homogeneity test
  bool pooled = false;      // true: every row of this gyro and axis carries s_p
  double level_mA = 0.0;    // s_p for a row of unit duration (or one sample)
};

struct NoisePooling {
  std::vector<PooledNoise> groups;  // only gyros whose rows all carry sigma_dof
  // The degrees of freedom of the shared level when every group was pooled (the F-test of the
  // gate uses it); 0 when some group was not (then per row) or nothing was estimated.
  double common_dof = 0.0;
  bool AnyEstimated() const { return !groups.empty(); }
};

// Replaces the sigmas of `set` (in place) where pooling applies and says what it did.
NoisePooling PoolEstimatedNoise(MeasurementSet* set, double homogeneity_alpha = 1e-3);

}  // namespace dtg
