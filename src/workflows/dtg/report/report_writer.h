// `dtgcal report` and `certify --report`: the certificate of a stored session written into a
// directory as certificate.html (self-contained), certificate.json (dtg-certificate/1) and
// certificate.pdf (headless Chromium). Everything is built and printed in memory first, so a
// failure leaves no file; existing files are never replaced (a certificate once issued is not
// silently rewritten).
#pragma once

#include <string>

#include "dtg/report/certificate.h"

namespace dtg::report {

struct ReportRequest {
  CertificateRequest certificate;
  std::string out_dir;  // created when missing
  bool pdf = true;      // false: HTML and JSON only (no Chromium needed)
};

struct ReportFiles {
  std::string html, json, pdf;  // paths written (pdf empty without it)
  std::string certificate_number;
  bool valid_calibration = true;
  std::string decision;  // PASS, FAIL, INDETERMINATE; empty without a specification
  std::size_t pdf_bytes = 0;
};

// DIR/certificate.EXTENSION.
std::string CertificatePath(const std::string& out_dir, const std::string& extension);

// What can be known before any work (certify checks it before it runs the session): throws
// dtg::Error (bad input) `cli.output-clash` when a target is an input, `report.exists` when a
// target file exists, `spec.*` for a bad specification, `report.chromium` when the PDF is asked
// for and no Chromium is found.
void CheckReportTargets(const ReportRequest& request);

// Throws as CheckReportTargets (first), BuildCertificate, the figures and PrintPdf do.
ReportFiles WriteReport(const ReportRequest& request);

}  // namespace dtg::report
