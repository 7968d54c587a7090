// The part of a request that every fitting workflow shares (solve, certify, passport estimate):
// the consistency gate, the drift's random walk, the passport priors of a fit that estimates the
// stand's angles, and the joint fit's threads. Field names are those of dtg/error.h's facts.
#pragma once

#include <optional>

#include "dtg/estimators/calibrate.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/request_checks.h"

namespace dtg::app {

// Threads of one fit: 0 (every core) to 1024.
inline constexpr Range kRequestThreadsRange{0.0, 1024.0};

struct FitRequest {
  double consistency_alpha = 1e-3;     // the gate's significance level, (0, 1)
  bool accept_inconsistent = false;    // keep an inconsistent result, flagged
  bool accept_prior_conflict = false;  // keep a passport whose priors the data contradict, flagged
  // deg/h per root hour, [0, 100); not given: the workflow's default (certify: the simulated
  // gyro's on the simulator, else estimated from the session; solve and passport estimate: the
  // simulated gyro's on sim sessions, else 0).
  std::optional<double> drift_walk_deg_h_rth;
  // 1-sigma priors on alpha, beta (level) and gamma (azimuth) of every position without a
  // passport sigma, arcsec, (0, 36000]; joint with the passport estimated only.
  std::optional<double> level_prior_arcsec;
  std::optional<double> azimuth_prior_arcsec;
  int threads = 1;  // joint fit; 0: every core

  // Throws dtg::Error (bad input, request.<field>).
  void Validate() const;
  bool HasPriors() const { return level_prior_arcsec || azimuth_prior_arcsec; }
  // Sets the gate, the walk (when given, with its source: given) and the threads of `options`.
  void ApplyTo(CalibrationOptions* options) const;
  // The passport with the priors on every position of the set.
  StandPassport WithPriors(const StandPassport& passport, const MeasurementSet& set) const;
};

}  // namespace dtg::app
