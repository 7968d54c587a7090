// The one entry to every estimator: Calibrate(measurements, passport, site, options) ->
// CalibrationResult (dtg-calibration/1) for the seed's analytic and iterative solutions and the
// joint fit. `dtgcal solve`, certify (dtg/app), studies and plan design all come through here,
// so a method or an option added once is available to each of them.
//
// Noise terms that need a gyro model (the stand's lock repeatability) are added here, from the
// method's own estimates, iterated with the fit (dtg/estimators/noise_terms.h).
//
// Failures throw dtg::Error: bad input (kBadInput), or the data cannot answer (kUnanswerable)
// with a Reason (singular, diverged, unobservable) that callers steer by instead of ids.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "dtg/calibration.h"
#include "dtg/estimators/consistency/gate.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/measurements.h"
#include "dtg/method.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg {

struct CalibrationOptions {
  Method method = Method::kAnalytic;
  IterativeOptions iterative;  // iterative only
  JointOptions joint;          // joint only
  // Seed methods: propagate sigma_J to the parameters' sigmas (first order, one Jet pass per
  // input current). false leaves them null: the cheap path for studies that do not score them.
  bool seed_sigmas = true;
  // Rows with a lock repeatability (dtg/estimators/noise_terms.h): refits with the lock term
  // from the previous fit's gyro after the first fit with the rows' own sigmas.
  int noise_term_passes = 2;
  // Random walk of the turn-on drift inside a start, deg/h per root hour (the gyro
  // description's drift_random_walk_deg_h_per_rth): correlates the rows of one start
  // (dtg/estimators/consistency/residual_analysis.h, seed sigmas); 0: none.
  double drift_walk_deg_h_rth = 0.0;
  // Where that walk comes from, said in the result (NoiseNotes::drift_walk); absent: not said.
  // kEstimated: estimated from the rows after the fit without a walk
  // (dtg/estimators/consistency/drift_walk_estimate.h; drift_walk_deg_h_rth is not used), and
  // the result says the estimate, or none when it is 0 or cannot be made.
  std::optional<DriftWalkSource> drift_walk_source;
  // Pool sigmas estimated from the samples (sigma_dof column) across the rows of a gyro where
  // they are one noise level (dtg/estimators/consistency/noise_pooling.h).
  bool pool_noise = true;
  // Residual analysis and the consistency gate (dtg/estimators/consistency/gate.h); studies
  // that only score values turn it off.
  bool analyse_residuals = true;
  GateOptions gate;
  // Where the angles are held at a passport with a covariance or sigmas, add its uncertainty to
  // every sigma (dtg/estimators/stand_uncertainty.h; 6 re-solves per position); studies that
  // score values only turn it off.
  bool propagate_passport = true;
  // Every field's range (the method's own options only for that method); throws dtg::Error (bad
  // input, request.<field>). Calibrate calls it first.
  void Validate() const;
};

CalibrationResult Calibrate(const MeasurementSet& set, const StandPassport& passport,
                            const Site& site, const CalibrationOptions& options);

}  // namespace dtg
