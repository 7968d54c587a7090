// Options of every command that solves (solve, certify): the consistency gate, the drift's
// random walk, and the passport priors of a joint fit that estimates the stand's angles.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

#include "dtg/estimators/calibrate.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"

namespace dtg::cli {

struct FitOptions {
  double consistency_alpha = 1e-3;
  bool accept_inconsistent = false;
  double drift_walk_deg_h_rth = -1.0;  // < 0: not given
  double level_prior_arcsec = -1.0;    // < 0: not given
  double azimuth_prior_arcsec = -1.0;
  int threads = 1;  // joint fit; 0: every core

  // `priors`: also --level-prior-arcsec and --azimuth-prior-arcsec (joint with the passport
  // estimated).
  void Register(CLI::App* app, bool priors);
  // Sets the gate and the walk (when given) of `options`; throws dtg::Error (bad input) on
  // values out of range.
  void ApplyTo(CalibrationOptions* options) const;
  // The passport with the command line's priors on every position of the set.
  StandPassport Priors(const StandPassport& passport, const MeasurementSet& set) const;
  bool HasPriors() const { return level_prior_arcsec >= 0 || azimuth_prior_arcsec >= 0; }
};

}  // namespace dtg::cli
