// dtgcal report A.db (--session S|latest [--gyro SN] | --gyro SN) --out DIR [--lab LAB.yaml]
//   [--spec SPEC.yaml] [--no-pdf] [certificate details: --customer, --item-model, --owner-id,
//   --received, --temperature-c, ...]
// The calibration certificate of a stored session (dtg/report/report_writer.h): DIR/
// certificate.html (self-contained, inline SVG), certificate.json (dtg-certificate/1) and
// certificate.pdf (headless Chromium). The work is dtg_report's; this file declares and prints.
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>

#include "cli_common.h"
#include "dtg/report/report_writer.h"
#include "hw_cli.h"

namespace dtg::cli {

// Prints what WriteReport wrote (stdout: the paths; stderr: an invalid calibration).
void PrintReportFiles(const report::ReportFiles& f) {
  TextOut() << "certificate " << f.certificate_number << "\n  " << f.html << "\n  " << f.json
            << "\n  " << f.dcc << "\n";
  if (!f.pdf.empty()) TextOut() << "  " << f.pdf << " (" << f.pdf_bytes << " bytes)\n";
  if (!f.decision.empty()) TextOut() << "specification: " << f.decision << "\n";
  if (!f.valid_calibration)
    std::cerr << "dtgcal: warning: NOT A VALID CALIBRATION: inconsistent data (the certificate "
                 "says so)\n";
}

// The certificate's options that certify and report share: the lab file and what the operator
// states (customer, item, receipt, conditions, deviations). `temperature_c` is NaN until given.
void RegisterCertificateOptions(CLI::App* sub, std::string* lab_file, report::CertificateDetails* d,
                                double* temperature_c) {
  sub->add_option("--lab", *lab_file,
                  "lab file (dtg-lab/1 YAML): the laboratory, its procedure, certificate "
                  "numbering, signatories and current-measurement chain; kept by the archive, so "
                  "later reports use it without --lab. None given nor kept: the certificate says "
                  "'no lab file: not for issue'");
  sub->add_option("--customer", d->customer,
                  "the customer's name (default: the lab file's customer)");
  sub->add_option("--customer-address", d->customer_address, "the customer's address");
  sub->add_option("--item-model", d->item_model, "the calibrated gyro's model (type), e.g. GVK-6");
  sub->add_option("--owner-id", d->owner_id,
                  "the owner's identification of the gyro (inventory number)");
  sub->add_option("--received", d->received, "date the gyro was received, YYYY-MM-DD");
  sub->add_option("--temperature-c", *temperature_c,
                  "ambient temperature during the calibration, degC");
  sub->add_option("--condition", d->conditions,
                  "a further measurement condition, NAME=VALUE with its unit (e.g. 'relative "
                  "humidity=45 %'); repeatable");
  sub->add_option("--deviation", d->deviations,
                  "a deviation from the procedure, one sentence; repeatable");
}

// The temperature into the details once parsed.
void TakeTemperature(double temperature_c, report::CertificateDetails* d) {
  if (!std::isnan(temperature_c)) d->temperature_c = temperature_c;
}

namespace {

struct ReportCliOptions {
  report::ReportRequest request;
  bool no_pdf = false;
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
};

int RunReport(ReportCliOptions o) {
  o.request.pdf = !o.no_pdf;
  TakeTemperature(o.temperature_c, &o.request.certificate.details);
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
      "(self-contained, inline SVG figures), certificate.json (dtg-certificate/1), "
      "certificate.dcc.xml (PTB's Digital Calibration Certificate 3.3.0) and "
      "certificate.pdf (headless Chromium): a DRAFT with the ISO/IEC 17025 content (lab from "
      "--lab, customer, item, dates, procedure, conditions, traceability, deviations, a blank "
      "signature block), values with u and U = 2u (two significant digits), the budget, IEEE 813 "
      "names, the consistency test, residuals, Allan curves and, with --spec, "
      "PASS / CONDITIONAL PASS / CONDITIONAL FAIL / FAIL per parameter under the lab's ILAC-G8 "
      "decision rule (docs/report.md).");
  sub->add_option("archive", o->request.certificate.archive,
                  "session archive: a SQLite file or a postgresql:// URI")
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
  RegisterCertificateOptions(sub, &o->request.certificate.lab_file, &o->request.certificate.details,
                             &o->temperature_c);
  sub->callback([o, action] { *action = [o] { return RunReport(*o); }; });
}

}  // namespace dtg::cli
