// The main job: run (or resume) a session, export its measurements, solve them and append the
// calibration result to the archive. With the certificate of that result written next:
// jobs::Certify (dtg/jobs/certify_job.h), above dtg_report.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "dtg/app/fit_request.h"
#include "dtg/app/session_run.h"
#include "dtg/calibration.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/measurements.h"
#include "dtg/output_set.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg::app {

// Request fields (dtg/error.h): the run's (session_run.h), csv, json, passport, ideal_stand,
// method, spec_file and the fit's (fit_request.h).
struct CertifyRequest {
  RunOptions run;         // default_session_prefix is set to "certify"
  std::string csv_file;   // csv: also write the exported measurements here (empty: no)
  std::string json_file;  // json: also write the result (dtg-calibration/1) here (empty: no)
  // passport: the stand passport to take the angles from; empty: the stand's current passport
  // in the archive (a stored passport estimate), else the ideal stand; ideal_stand: the ideal
  // stand.
  std::string passport_file;
  bool ideal_stand = false;
  std::string method = "analytic";  // analytic | iterative | joint
  // The consistency gate and the walk; the walk not given: the simulator's gyro description's
  // value on the sim backend, else estimated from the session's rows
  // (dtg/estimators/consistency/drift_walk_estimate.h); the result says which (noise.drift_walk).
  FitRequest fit;
  // spec_file: a gyro specification (dtg-gyro-spec/1), read before the run; a result with a
  // value outside one of its plausible ranges is not stored (fit.implausible,
  // dtg/app/plausibility.h). Empty: no check. (The certificate's decision: jobs::Certify.)
  std::string spec_file;
  // Throws dtg::Error (bad input, request.<field>); Certify calls it first.
  void Validate() const;
};

struct CertifyHooks {
  RunHooks run;
  // Called when the run has finished (complete, already complete or interrupted).
  std::function<void(const RunStatus&)> run_finished;
};

struct CertifyResult {
  RunStatus run;  // run.outcome kInterrupted: nothing below was done
  std::string session_name;
  std::int64_t result_id = 0;  // of the stored result
  CalibrationResult result;
};

// Throws dtg::Error as the run, the export (no complete position: unanswerable), the passport
// and the solver do; an inconsistent fit (fit.inconsistent, exit 3) stores no result unless
// calibration.gate.accept_inconsistent (then it is stored flagged fit.consistent: false); an
// implausible one (fit.implausible, exit 3) stores no result. The session's measurements stay in
// the archive either way. The csv and json files are staged in `outputs` when given (the caller
// commits it, with its own files: jobs::Certify's certificate), else in a set of their own renamed
// once the result is stored; a failure leaves neither.
CertifyResult Certify(CertifyRequest request, const CertifyHooks& hooks = {},
                      OutputSet* outputs = nullptr);

}  // namespace dtg::app
