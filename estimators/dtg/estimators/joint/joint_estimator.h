// The joint estimator (docs/physics.md section 11, the design card): one nonlinear least-squares
// problem over every row of a measurements file, solved with Ceres.
//
//   minimise  sum_rows rho(|(J^(p) - J_measured) / sigma_J|^2)          current residuals, mA
//           + sum_priors ((angle - passport) / sigma_passport)^2       passport priors, rad
//           + (mean gamma / sigma_gauge)^2                             gauge, when no gamma prior
// over, per gyro: K (Kx, Kxy, Kyx, Ky; deg/h/mA), Wn (wgx, wgy, wkvx, wkvy; deg/h/g), optionally
// wh (deg/h/g^2); per (gyro, start): w0 (deg/h); per stand position label, with
// --estimate-passport: (alpha, beta, gamma) (rad inside, deg in the result), shared by every
// start, base azimuth and gyro that uses the label. J^ is PredictCurrents_mA of dtg_model.h.
//
// Without sigma columns the rows get one common noise level s (mA), estimated from the residuals
// (s^2 = chi2_data / dof, iterated with the priors in place), so the sigmas are those of the
// usual s^2 (J^T J)^-1 scaling; chi2 is then not reported.
//
// Uncertainty and observability come from the Jacobian at the solution (observability.h).
// A direction whose relative singular value is below JointOptions::null_threshold makes the
// problem unanswerable: dtg::Error (unanswerable, exit 3) listing the directions in parameter
// names, unless allow_unobservable (then the result carries the list and null sigmas).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/estimators/observability/thresholds.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/request_checks.h"
#include "dtg/site.h"

namespace dtg {

enum class JointLoss { kNone, kHuber, kCauchy };

// The ranges JointOptions::Validate checks, each written once (dtg/request_checks.h).
inline constexpr Range kLossScaleRange{0.0, 1e6, true, false};       // sigmas of the residual
inline constexpr Range kGaugeSigmaRange_rad{0.0, 1.0, true, false};  // the mean-gamma gauge
inline constexpr Range kThreadCountRange{1.0, 1024.0};               // threads of one fit
// The drift's random walk inside a start, deg/h per root hour: [0, 100) (beyond it the drift is
// no longer a turn-on constant over a dwell of minutes).
inline constexpr Range kDriftWalkRange_deg_h_rth{0.0, 100.0, false, true};

struct JointOptions {
  // Fit (alpha, beta, gamma) of every position label in the file; passport sigmas are priors,
  // passport values without sigmas are starting values. false: angles held at the passport.
  bool estimate_passport = false;
  // Fit the anisoelastic g^2 term wh (observable only where nx*nz or ny*nz != 0).
  bool fit_wh = false;
  // Robust loss on the whitened current residuals; loss_scale is in units of sigma_J
  // (Ceres' HuberLoss(a)/CauchyLoss(a) with a = loss_scale).
  JointLoss loss = JointLoss::kNone;
  double loss_scale = 3.0;
  // Return a result (list in observability.unobservable, null sigmas) instead of exit 3.
  bool allow_unobservable = false;
  // The request fields the exit-3 error on unobservable directions names as remedies, after the
  // data's own (priors, positions, base azimuths): the workflow's way out. solve: the passport
  // held (estimate_passport off) or allow_unobservable; passport estimate: the kinematic model.
  std::vector<Remedy> unobservable_remedies = {{"estimate_passport", "false"},
                                               {"allow_unobservable", "true"}};
  // Relative singular value of the column-scaled Jacobian below which a direction is
  // unobservable (exit 3) / near-unobservable (listed only). Round-off sits near 1e-15; 1e-8
  // leaves seven orders of margin. 1e-3 flags directions whose sigma is inflated > 1000 times
  // over a well-determined parameter of the same column norm: measured, the common tilts of a
  // theta group on 8 positions x 4 azimuths without priors (absorbed by w0 at first order,
  // docs/physics.md section 11) sit at 1.5e-5..3.3e-5, while every direction of the same plan with
  // 10-arcsec tilt priors is above 1e-2.
  double null_threshold = 1e-8;
  double near_threshold = 1e-3;
  // Width of the soft mean-gamma gauge (rad). Only the variance along the gauge direction
  // depends on it: it adds (gauge_sigma)^2 in quadrature to the angles' variances (1e-7 rad =
  // 0.02 arcsec, negligible beside arcsecond sigmas), while keeping the constraint row within
  // ~1e6 of the data rows so that the SVD stays accurate.
  double gauge_sigma_rad = 1e-7;
  // The drift's random walk inside a start (deg/h per root hour) and each gyro's K (from a first
  // fit) that puts it into current space: with both, sigma columns, dwell times on every row and
  // no robust loss, the rows of a start are fitted with their dense covariance (generalised least
  // squares, joint/start_gls_residual.h), so that estimates, sigmas and chi2 carry the walk.
  double drift_walk_deg_h_rth = 0.0;
  std::map<std::string, Eigen::Matrix2d> walk_K_deg_h_mA;
  int max_iterations = 200;
  // Threads of the observability analysis, whose result does not depend on them; Ceres' solver
  // runs on one whatever this says (its multi-threaded sums follow the scheduling), so the
  // result is the same bits for any value (docs/joint.md, "Deterministic results").
  int num_threads = 1;
  // With the passport estimated, a gyro with at most this many starts is one parameter block
  // (its parameters and drifts, gyro_block_residual.h), eliminated whole by the Schur solver;
  // more starts (a dense block of 8 + 2 x starts) or 0 keep one block per start. The answer is
  // the same either way; the per-gyro block is what makes a fit over thousands of gyros fast.
  int max_starts_per_gyro_block = 32;
  // Refinements of the common noise level when the file has no sigma columns.
  int noise_level_passes = 3;
  // Throws dtg::Error (bad input, request.<field>) naming the field out of range.
  void Validate() const;
};

// Throws dtg::Error: bad input (invalid options, empty set, mixed sigmas), unanswerable
// (unobservable directions without allow_unobservable, a singular K, solver failure).
CalibrationResult JointCalibration(const MeasurementSet& set, const StandPassport& passport,
                                   const Site& site, const JointOptions& options);

}  // namespace dtg
