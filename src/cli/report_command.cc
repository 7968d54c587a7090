// dtgcal report A.db (--session S|latest [--gyro SN] | --gyro SN) --out DIR [--spec SPEC.yaml]
//   [--no-pdf]
// The calibration certificate of a stored session (dtg/report/report_writer.h): DIR/
// certificate.html (self-contained, inline SVG), certificate.json (dtg-certificate/1) and
// certificate.pdf (headless Chromium). The work is dtg_report's; this file declares and prints.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/report/report_writer.h"
#include "hw_cli.h"

namespace dtg::cli {

// Prints what WriteReport wrote (stdout: the paths; stderr: an invalid calibration).
void PrintReportFiles(const report::ReportFiles& f) {
  TextOut() << "certificate " << f.certificate_number << "\n  " << f.html << "\n  " << f.json
            << "\n";
  if (!f.pdf.empty()) TextOut() << "  " << f.pdf << " (" << f.pdf_bytes << " bytes)\n";
  if (!f.decision.empty()) TextOut() << "specification: " << f.decision << "\n";
  if (!f.valid_calibration)
    std::cerr << "dtgcal: warning: NOT A VALID CALIBRATION: inconsistent data (the certificate "
                 "says so)\n";
}

namespace {

struct ReportCliOptions {
  report::ReportRequest request;
  bool no_pdf = false;
};

int RunReport(ReportCliOptions o) {
  o.request.pdf = !o.no_pdf;
  PrintReportFiles(report::WriteReport(o.request));
  return 0;
}

}  // namespace

void RegisterReport(CLI::App& app, Action* action);
const CommandRegistration kRegistration("report", &RegisterReport);

void RegisterReport(CLI::App& app, Action* action) {
  auto o = std::make_shared<ReportCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Calibration certificate of a stored session (its latest result): DIR/certificate.html "
      "(self-contained, inline SVG figures), certificate.json (dtg-certificate/1) and "
      "certificate.pdf (headless Chromium). Values with u and U = 2u (two significant digits), "
      "budget lines, IEEE 813 names, the consistency test, residuals, Allan curves and, with "
      "--spec, PASS/FAIL/INDETERMINATE per parameter (docs/report.md).");
  sub->add_option("archive", o->request.certificate.archive, "session archive (SQLite)")
      ->required();
  sub->add_option("--session", o->request.certificate.session,
                  "session name; latest: the archive's newest session (of --gyro when given)");
  sub->add_option("--gyro", o->request.certificate.gyro,
                  "gyro serial: without --session, the session of that gyro's latest calibration "
                  "result; with --session latest, that gyro's newest session");
  sub->add_option("--out", o->request.out_dir,
                  "directory for the certificate files (created when missing; existing "
                  "certificate files are never overwritten)")
      ->required();
  sub->add_option("--spec", o->request.certificate.spec_file,
                  "gyro specification (dtg-gyro-spec/1 YAML: nominal and tolerance per "
                  "parameter, in the parameter's unit)");
  sub->add_flag("--no-pdf", o->no_pdf, "write the HTML and JSON only (no Chromium needed)");
  sub->callback([o, action] { *action = [o] { return RunReport(*o); }; });
}

}  // namespace dtg::cli
