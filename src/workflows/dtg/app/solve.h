// The `solve` workflow: the gyro's parameters from measurements (files, sets already read, or
// sessions of an archive) with a stand passport (a file, a value, the stand's current one in
// the archive, or the ideal stand). The CLI fills a SolveRequest from its options, Python from
// its keyword arguments (the field names are the keywords); neither calls a workflow step itself.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/app/fit_request.h"
#include "dtg/app/site_spec.h"
#include "dtg/calibration.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/measurement_merge.h"
#include "dtg/passport.h"

namespace dtg::app {

struct SolveRequest {
  // The measurements: files (dtg-measurements/1), sets read already (each named), and/or
  // `sessions` of `archive`, solved as exported. Several: one joint fit, the stand's angles shared.
  std::vector<std::string> measurements;
  std::vector<NamedSet> measurement_sets;
  std::string archive;
  std::vector<std::string> sessions;
  // The site (fields lat_deg, height_m, site) or a site already read; archived sessions carry
  // theirs when neither is given.
  SiteSpec site;
  std::optional<Site> site_value;
  // analytic | iterative | joint.
  std::string method = "analytic";
  // The passport: a file (JSON, or a kinematic stand truth .yaml), or a value read already (with
  // the name messages use); neither: the stand's current one for archived sessions, else the
  // ideal stand; ideal_stand: the ideal stand always.
  std::string passport;
  std::optional<StandPassport> passport_value;
  std::string passport_source = "passport";
  bool ideal_stand = false;
  // iterative
  double tolerance = IterativeOptions{}.tolerance;
  int max_iterations = IterativeOptions{}.max_iterations;
  // joint
  bool estimate_passport = false;
  bool fit_wh = false;
  std::string loss = "none";  // none | huber | cauchy
  double loss_scale = JointOptions{}.loss_scale;
  bool allow_unobservable = false;
  FitRequest fit;
  // A gyro specification (dtg-gyro-spec/1): a result with a value outside one of its plausible
  // ranges is refused (fit.implausible, dtg/app/plausibility.h) before it is written; empty: no
  // check. Its tolerances play no part here (the certificate decides against them).
  std::string spec;
  // Write the result (dtg-calibration/1) here; empty: not written.
  std::string json;

  // Every field and their combinations; throws dtg::Error (bad input, request.<field>) naming
  // the field. Solve calls it first.
  void Validate() const;
};

struct SolveOutcome {
  CalibrationResult result;
  // What the caller may show the user: which stored passport was taken.
  std::vector<std::string> notes;
};

// Throws dtg::Error: bad input (the request, the files), unanswerable (the estimator's, and
// fit.implausible against the spec's plausible ranges: nothing written).
SolveOutcome Solve(const SolveRequest& request);

}  // namespace dtg::app
