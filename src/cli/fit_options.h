// Options of every command that solves (solve, certify): the consistency gate, the drift's
// random walk, and the passport priors of a joint fit that estimates the stand's angles.
#pragma once

#include <CLI/CLI.hpp>

#include "dtg/app/fit_request.h"

namespace dtg::cli {

struct FitOptions {
  static constexpr double kNotGiven = -1e300;
  double consistency_alpha = 1e-3;
  bool accept_inconsistent = false;
  bool accept_prior_conflict = false;
  // Not given: unset. (CLI11 binds plain numbers; the request keeps "not given" apart.)
  double drift_walk_deg_h_rth = kNotGiven;
  double level_prior_arcsec = kNotGiven;
  double azimuth_prior_arcsec = kNotGiven;
  int threads = 1;  // joint fit; 0: every core

  // `priors`: also --level-prior-arcsec and --azimuth-prior-arcsec (joint with the passport
  // estimated).
  void Register(CLI::App* app, bool priors);
  // The request's fit fields, as given (checked by the workflow's Validate).
  app::FitRequest Request() const;
};

}  // namespace dtg::cli
