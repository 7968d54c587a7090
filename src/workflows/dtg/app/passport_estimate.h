// `dtgcal passport estimate`: the stand's passport from one joint fit over every given session
// (files and archive sessions; any gyros, starts, base azimuths), written as a
// dtg-stand-passport/1 file that every --passport option reads (docs/formats.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/app/fit_request.h"
#include "dtg/app/site_spec.h"
#include "dtg/calibration.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/kinematic/kinematic_fit.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg::app {

// The range of unvisited_index_sigma_arcsec: [0, 3600] arcsec.
inline constexpr Range kUnvisitedIndexSigmaRange_arcsec{0.0, 3600.0};
// The range of gauge_prior_arcsec: [0, 36000] arcsec (10 degrees).
inline constexpr Range kGaugePriorRange_arcsec{0.0, 36000.0};

// Request fields (dtg/error.h): measurements, archive, sessions, the site's (lat_deg, height_m,
// site), the fit's (consistency_alpha, accept_inconsistent, drift_walk_deg_h_rth,
// level_prior_arcsec, azimuth_prior_arcsec, threads), stand, model,
// unvisited_index_sigma_arcsec, gauge_prior_arcsec, out, store.
struct PassportEstimateRequest {
  std::vector<std::string> files;     // measurements: CSVs
  std::string archive;                // with sessions: the archive they are in
  std::vector<std::string> sessions;  // archive sessions (exported as `export` would)
  // The site: required with files; sessions carry theirs. A site read already, or the spec.
  std::optional<Site> site;
  SiteSpec site_spec;
  // The gate, the walk (not given: the simulated gyro's for sim sessions, else 0), the priors
  // (centred on 0: the free angles' only prior), the threads.
  FitRequest fit;
  std::string stand;  // the stand's id; default: the sessions' stand serial, else "stand"
  // "free": angles per position label; "kinematic": the stand's error sources (physics.md 9a),
  // fitted to the free angles, which predict any position the drives reach.
  std::string model = "free";
  // Kinematic: the 1-sigma of the own part of the index error of a stop no source visited
  // (assumed 0 beside its drive's mean); not given: the spread of the estimated index errors
  // about their drive's mean, at least their largest sigma.
  std::optional<double> unvisited_index_sigma_arcsec;
  // The stand's 1-sigma along the directions the fit's inner constraints hold (the common
  // rotation about case z; tilts common to a start's positions): the lab's knowledge, arcsec;
  // not given: the positions' own scatter (dtg/estimators/joint/gauge_variance.h).
  std::optional<double> gauge_prior_arcsec;
  // Where the passport goes: a dtg-stand-passport/1 file (out), a new passport version of the
  // stand in `archive` (store), or both; neither: nothing is written (a caller that only wants
  // the value, as Python may).
  std::string out;
  bool store = false;
  bool require_output = false;  // the command line's rule: out or store must be given
  // Throws dtg::Error (bad input, request.<field>); EstimatePassport calls it first.
  void Validate() const;
};

// One direction of the fit that the data determine weakly or not at all.
struct PassportDirection {
  std::vector<std::string> parameters;
  std::vector<double> weights;
  double relative_singular_value = 0.0;
  // Harmless for a later certification: it moves only angles and turn-on drifts, so a plan that
  // groups positions into starts the same way absorbs it into w0; otherwise it drags the gyro's
  // K, Wn or wh along and a later certification inherits it.
  bool harmless = false;
};

struct PassportEstimate {
  StandPassport passport;
  int stored_version = 0;  // with store: the passport version stored
  CalibrationResult fit;   // the free fit (for a kinematic passport: the one it is reduced from)
  std::optional<KinematicFit> kinematic;
  std::vector<std::string> sources;
  std::vector<PassportDirection> directions;
};

// Throws dtg::Error: bad input (the request, files, sessions, sites that differ), unanswerable
// (the joint fit's: unobservable without priors, no convergence, inconsistent data). Writes `out`
// and stores the version only after the whole estimate has succeeded.
PassportEstimate EstimatePassport(const PassportEstimateRequest& request);

// The text report: each stand parameter with its sigma, the fit, the directions.
std::string FormatPassportReport(const PassportEstimate& estimate);

}  // namespace dtg::app
