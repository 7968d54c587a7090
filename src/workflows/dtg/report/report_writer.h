// The `report` workflow (and certify's report): the certificate of a stored session written into a
// directory as certificate.html (self-contained), certificate.json (dtg-certificate/1),
// certificate.dcc.xml (PTB's DCC 3.3.0, certificate_dcc.h) and certificate.pdf (headless
// Chromium). Everything is built and printed in memory first, so a
// failure leaves no file; existing files are never replaced (a certificate once issued is not
// silently rewritten).
#pragma once

#include <string>

#include "dtg/output_set.h"
#include "dtg/report/certificate.h"

namespace dtg::report {

// Request fields (dtg/error.h): the certificate's (archive, session, spec_file, lab_file and the
// details'), out_dir, pdf.
struct ReportRequest {
  CertificateRequest certificate;
  std::string out_dir;  // created when missing
  bool pdf = true;      // false: HTML, JSON and DCC only (no Chromium needed)
  // Throws dtg::Error (bad input, request.<field>): archive and out_dir given, no target file is
  // an input (the session is checked by BuildCertificate: certify names it after its run).
  // CheckReportTargets and WriteReport call it first.
  void Validate() const;
};

struct ReportFiles {
  std::string html, json, dcc, pdf;  // paths written (pdf empty without it)
  std::string certificate_number;
  bool valid_calibration = true;
  std::string decision;  // PASS, FAIL, INDETERMINATE; empty without a specification
  std::size_t pdf_bytes = 0;
};

// DIR/certificate.EXTENSION.
std::string CertificatePath(const std::string& out_dir, const std::string& extension);

// What can be known before any work (certify checks it before it runs the session): throws
// dtg::Error (bad input) as Validate does (`request.output-clash` when a target is an input),
// `report.exists` when a target file exists, `spec.*` for a bad specification, `lab.*` for a bad
// lab file, `request.<field>` for the details, `report.chromium`
// when the PDF is asked for and no Chromium is found (its remedy: pdf=false).
void CheckReportTargets(const ReportRequest& request);

// The workflow's entry. Throws as CheckReportTargets (first), BuildCertificate, the figures and
// PrintPdf do. The certificate's files are staged in `outputs` when given (the caller commits it
// with its own files: certify's csv and json), else in a set of their own; either way they are
// renamed together, so that a failure or a signal leaves none of them.
ReportFiles WriteReport(const ReportRequest& request, OutputSet* outputs = nullptr);

// The files of a built certificate, in memory: the HTML with its figures, the JSON twin, the DCC
// and (with `pdf`) the PDF. Throws as the figures and PrintPdf do.
struct RenderedCertificate {
  std::string html, json, dcc, pdf;
};
RenderedCertificate RenderCertificate(const Certificate& c, bool pdf);

// The number, validity, decision and PDF size of a rendered certificate into `files`.
void FillReportFiles(const Certificate& c, const RenderedCertificate& r, ReportFiles* files);

}  // namespace dtg::report
