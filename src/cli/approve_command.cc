// dtgcal approve A.db (--session S | --gyro SN) --signatory NAME --key KEYFILE --out DIR
//   [--lab LAB.yaml] [--spec SPEC.yaml] [--no-pdf] [--amendment-reason TEXT] [certificate details]
// The certificate of the session's latest result approved and signed by a signatory of the lab
// (dtg/report/approve.h): DIR/certificate.html, .json, .dcc.xml, .pdf and certificate.sig, stored
// append-only in the archive. The work is dtg_report's; this file declares and prints.
#include <cmath>
#include <limits>
#include <memory>

#include "cli_common.h"
#include "dtg/report/approve.h"
#include "hw_cli.h"

namespace dtg::cli {

void PrintReportFiles(const report::ReportFiles& f);
void RegisterCertificateOptions(CLI::App* sub, std::string* lab_file, report::CertificateDetails* d,
                                double* temperature_c);
void TakeTemperature(double temperature_c, report::CertificateDetails* d);

namespace {

struct ApproveCliOptions {
  report::ApproveRequest request;
  bool no_pdf = false;
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
};

int RunApprove(ApproveCliOptions o) {
  o.request.report.pdf = !o.no_pdf;
  TakeTemperature(o.temperature_c, &o.request.report.certificate.details);
  const report::ApproveOutcome out = report::Approve(o.request);
  PrintReportFiles(out.files);
  TextOut() << "  " << out.signature_file << "\napproved: " << out.certificate_number
            << " (version " << out.version << ")"
            << (out.amends.empty() ? std::string() : ", substitutes " + out.amends)
            << ", signed by " << o.request.signatory << " with " << out.public_key << "\n";
  return 0;
}

}  // namespace

void RegisterApprove(CLI::App& app, Action* action);
const CommandRegistration kRegistration("approve", &RegisterApprove);

void RegisterApprove(CLI::App& app, Action* action) {
  auto o = std::make_shared<ApproveCliOptions>();
  report::CertificateRequest& c = o->request.report.certificate;
  CLI::App* sub = app.add_subcommand(
      "approve",
      "Approve and sign the certificate of a stored session (its latest result) as a signatory "
      "of the lab: DIR/certificate.html, .json, .dcc.xml, .pdf, no longer a DRAFT, and "
      "DIR/certificate.sig, the Ed25519 signature of their SHA-256 (dtgcal keygen makes the key; "
      "the lab file lists its public key). The approved files and the signature are stored "
      "append-only in the archive. An approved certificate is approved once; "
      "--amendment-reason issues an amendment that substitutes it (docs/report.md).");
  sub->add_option("archive", c.archive, "session archive: a SQLite file or a postgresql:// URI")
      ->required();
  sub->add_option("--session", c.session,
                  "session name; latest: the archive's newest session (of --gyro when given)");
  sub->add_option("--gyro", c.gyro,
                  "gyro serial: without --session, the session of that gyro's latest result");
  sub->add_option("--signatory", o->request.signatory,
                  "the signatory's name, as the lab file lists it")
      ->required();
  sub->add_option("--key", o->request.key_file,
                  "the signatory's key file (dtg-signing-key/1, from dtgcal keygen)")
      ->required();
  sub->add_option("--out", o->request.report.out_dir,
                  "directory for the approved certificate's files (created when missing; existing "
                  "files are never overwritten)")
      ->required();
  sub->add_option("--spec", c.spec_file, "gyro specification (dtg-gyro-spec/1 YAML)");
  sub->add_flag("--no-pdf", o->no_pdf,
                "approve the HTML, JSON and DCC only (no Chromium needed; no PDF is signed)");
  sub->add_option("--amendment-reason", o->request.amendment_reason,
                  "issue an amendment of the approved certificate (number NUMBER-A1, ...) that "
                  "substitutes it, for this reason (one line)");
  RegisterCertificateOptions(sub, &c.lab_file, &c.details, &o->temperature_c);
  sub->callback([o, action] { *action = [o] { return RunApprove(*o); }; });
}

}  // namespace dtg::cli
