// The certify job: certify (dtg/app/certify.h: run or resume a session, export it, solve, store
// the result) and, when asked, the certificate of the stored result (dtg/report/report_writer.h),
// as `dtgcal certify --report DIR` runs them. dtg_report sits on dtg_app, so app::Certify cannot
// write the certificate; the composition lives here, above both, and the front ends call it
// instead of chaining the two steps themselves.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "dtg/app/certify.h"
#include "dtg/report/report_writer.h"

namespace dtg::jobs {

// Request fields (dtg/error.h): certify's (certify.h, spec_file among them), out_dir, pdf,
// lab_file and the certificate's details.
struct CertifyJobRequest {
  app::CertifyRequest certify;
  // The lab file (dtg-lab/1), read before the run and kept by the archive once the result is
  // stored (with or without a certificate); the certificate is issued under it. Empty: the lab
  // the archive keeps, if any.
  std::string lab_file;
  report::CertificateDetails details;  // what the operator states on the certificate
  // The certificate of the stored result written into this directory (certificate.html, .json
  // and .pdf; created when missing); empty: no certificate. Its archive is certify's, its session
  // the one the run names, its specification to decide on certify's spec_file (whose plausible
  // ranges certify checks with or without a certificate).
  std::string out_dir;
  bool pdf = true;  // with out_dir; false: HTML and JSON only (no Chromium needed)

  // Certify's fields, then the certificate's (report::ReportRequest::Validate) and that no
  // output of certify (csv, json) is the specification or a certificate file. Throws dtg::Error
  // (bad input, request.<field>, request.output-clash); Certify calls it first.
  void Validate() const;
};

struct CertifyJobHooks {
  app::CertifyHooks certify;
  // Called once the result is stored, before the certificate is made and before any output file
  // is renamed into place (so a certificate that fails still leaves the stored result said).
  std::function<void(const app::CertifyResult&)> certified;
};

struct CertifyJobOutcome {
  app::CertifyResult certify;  // certify.run.outcome kInterrupted: nothing below was done
  std::optional<report::ReportFiles> report;  // with out_dir, once the result is stored
};

// The job's entry. Before the run: Validate, the lab file and, with out_dir, what the
// certificate's targets allow to know (report::CheckReportTargets: existing
// files, the specification, Chromium), so a session measured for an hour does not end in a refused
// certificate. The run checks the equipment register's due dates under the lab file's
// equipment_policy (app::RunOptions::past_due_policy; certify.run.warning, or equipment.past-due).
// Throws dtg::Error as those checks, app::Certify and report::WriteReport do.
// Certify's csv and json and the certificate's files are one set (dtg/output_set.h), renamed
// together at the end: a failure leaves none.
CertifyJobOutcome Certify(const CertifyJobRequest& request, const CertifyJobHooks& hooks = {});

}  // namespace dtg::jobs
