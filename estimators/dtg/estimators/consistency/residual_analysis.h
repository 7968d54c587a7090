// Residual analysis of any method's result (docs/physics.md, "Consistency gate"), independent of
// how the estimate was made. With G the current-space model Jacobian at the estimate and C the
// rows' covariance (sigma_eff^2 on the diagonal; the drift's random walk within a start as
// correlation between the rows of that start), the method's residual r projects onto the
// generalised least-squares residual
//   e = (I - G (G^T C^-1 G)^+ G^T C^-1) r,
// which, for any estimate whose fitted values lie in the span of G (analytic, iterative, joint),
// equals the projection of the noise itself: chi2 = e^T C^-1 e ~ chi2(n - rank) to first order.
// Per row: the standardized residual, the leverage, and the outlier-shift statistic (the fall of
// chi2 when the row gets a free offset, with the deleted residual as the offset).
//
// The starts' drifts w0 are eliminated block by block (Schur complement), then each gyro's own
// parameters, so the cost is linear in the rows, starts and gyros: the only dense matrix is the
// estimated stand angles' (shared by every gyro), capped at kMaxGlobalColumns columns, beyond
// which only chi2 and dof are given.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/estimators/consistency/drift_walk.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg {

struct ResidualAnalysisInput {
  // The rows as the fit weighted them (sigma_eff: pooled, with the lock term), and as read
  // (sigma of the samples alone, its degrees of freedom).
  const MeasurementSet* effective = nullptr;
  const MeasurementSet* raw = nullptr;
  const CalibrationResult* result = nullptr;
  StandPassport angles;  // the angles the result used
  Site site;
  // Estimated passport: the given passport's sigmas are priors; without a gamma prior the mean
  // gamma is the gauge (as in the joint fit).
  bool estimated_passport = false;
  StandPassport priors;
  double gauge_sigma_rad = 1e-7;
  // The fit's inner constraints (FitDetails::inner_constraints); not given: the mean gamma, when
  // no gamma has a prior.
  std::optional<std::vector<InnerConstraint>> gauges;
  // Angles held at a passport with an uncertainty: its covariance over held_labels (alpha, beta,
  // gamma of each, rad^2; StandPassport::CovarianceOf). The angles then enter as columns with
  // that covariance as their prior, centred where they were held, which is the same as adding
  // G_a C_a G_a^T to the rows' covariance: the gate sees the stand term the budget charges
  // (dtg/estimators/stand_uncertainty.h). Empty: the held angles are exact.
  std::vector<std::string> held_labels;
  Eigen::MatrixXd held_covariance_rad2;
  double drift_walk_deg_h_rth = 0.0;  // random walk of w0 within a start, deg/h per root hour
  JointLoss loss = JointLoss::kNone;  // the joint fit's robust loss, whose weights are reported
  double loss_scale = 3.0;
  // The shared noise level's degrees of freedom when every row carries a pooled sigma (F-test);
  // 0: per row (rows' sigma_dof) or known.
  double common_noise_dof = 0.0;
};

struct ResidualAnalysis {
  std::vector<RowResidual> rows;  // in the order of the set
  double chi2 = 0.0;              // of the projection e (with sigmas), or its sum of squares
  int dof = 0;
  bool has_sigmas = false;
  bool diagnostics = true;  // false: too large for per-row leverages (chi2 and dof only)
  // Degrees of freedom of the noise level in chi2's denominator (the F-test's second): infinite
  // when the sigmas are known.
  double noise_dof = 0.0;
  bool walk_applied = false;
  bool stand_applied = false;  // the held passport's covariance was in the residual covariance
  std::string note;            // what was simplified, e.g. a start too long for its walk covariance
};

constexpr int kMaxGlobalColumns = 1500;

ResidualAnalysis AnalyseResiduals(const ResidualAnalysisInput& in);

}  // namespace dtg
