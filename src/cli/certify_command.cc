// dtgcal certify --backend sim|serial:DEV|tcp:HOST:PORT [--plan P] [--lat DEG] [--archive A.db]
//   [--spec SPEC.yaml] [--report DIR [--no-pdf]]
// The main job (dtg/jobs/certify_job.h): run (or resume) a session, export it, solve with the
// seed's analytic method, append the result to the archive and, with --report, write its
// certificate.
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>

#include "cli_common.h"
#include "dtg/calibration.h"
#include "dtg/error.h"
#include "dtg/jobs/certify_job.h"
#include "fit_options.h"
#include "hw_cli.h"
#include "terminal_prompt.h"

namespace dtg::cli {

namespace {

struct CertifyOptions {
  RunOptions run;
  std::string csv;
  std::string json;
  std::string passport;  // solve: the stand passport to take the angles from
  std::string method = "analytic";
  bool ideal_stand = false;
  FitOptions fit;
  std::string report_dir;  // --report: the certificate of the stored result
  std::string spec;
  bool no_pdf = false;
  std::string lab;
  report::CertificateDetails details;
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace

// report_command.cc
void PrintReportFiles(const report::ReportFiles& f);
void RegisterCertificateOptions(CLI::App* sub, std::string* lab_file, report::CertificateDetails* d,
                                double* temperature_c);
void TakeTemperature(double temperature_c, report::CertificateDetails* d);

namespace {

int RunCertify(const CertifyOptions& o) {
  if (o.no_pdf && o.report_dir.empty())
    ThrowBadInput("cli.usage", "--no-pdf goes with --report DIR");
  const report::CertificateDetails& d = o.details;
  if (o.report_dir.empty() &&
      (!d.customer.empty() || !d.customer_address.empty() || !d.item_model.empty() ||
       !d.owner_id.empty() || !d.received.empty() || !std::isnan(o.temperature_c) ||
       !d.conditions.empty() || !d.deviations.empty()))
    ThrowBadInput("cli.usage",
                  "the certificate's details (--customer, --customer-address, --item-model, "
                  "--owner-id, --received, --temperature-c, --condition, --deviation) go with "
                  "--report DIR");
  jobs::CertifyJobRequest job;
  app::CertifyRequest& c = job.certify;
  c.run = o.run;
  c.csv_file = o.csv;
  c.json_file = o.json;
  c.passport_file = o.passport;
  c.ideal_stand = o.ideal_stand;
  c.method = o.method;
  c.fit = o.fit.Request();
  c.spec_file = o.spec;
  job.out_dir = o.report_dir;
  job.pdf = !o.no_pdf;
  job.lab_file = o.lab;
  job.details = o.details;
  TakeTemperature(o.temperature_c, &job.details);
  TerminalPrompt prompt;
  jobs::CertifyJobHooks hooks;
  hooks.certify.run = TerminalRunHooks(&prompt);
  int run_status = 0;
  hooks.certify.run_finished = [&](const app::RunStatus& s) {
    run_status = ReportRun(s, o.run.archive);
  };
  // The stored result is said before its certificate is written.
  hooks.certified = [&](const app::CertifyResult& r) {
    TextOut() << "session " << r.session_name << " (archive " << o.run.archive << ", result "
              << r.result_id << ")\n";
    TextOut() << FormatCalibrationTable(r.result);
  };
  const jobs::CertifyJobOutcome out = jobs::Certify(job, hooks);
  if (run_status != 0) return run_status;
  if (out.report) PrintReportFiles(*out.report);
  return 0;
}

}  // namespace

void RegisterCertify(CLI::App& app, Action* action);
const CommandRegistration kRegistration("certify", &RegisterCertify);

void RegisterCertify(CLI::App& app, Action* action) {
  auto o = std::make_shared<CertifyOptions>();
  CLI::App* sub = app.add_subcommand(
      "certify",
      "The main job: acquire the plan on the stand (dtgcal run), export the measurements, solve "
      "them (the seed's analytic method unless --method) and append the calibration result to the "
      "archive.\n"
      "Defaults: --backend sim, the shipped eight-position plan, --lat 55.75, --archive "
      "dtgcal.db, the Table 2 gyro in the simulator. Units as in `dtgcal solve`.");
  o->run.Register(sub, true);
  sub->add_option("--csv", o->csv, "also write the exported measurements to this file");
  sub->add_option("--json", o->json, "also write the result (dtg-calibration/1) to this file");
  sub->add_option("--passport", o->passport,
                  "solve: stand passport JSON with the orientation errors of each position; "
                  "default: the stand's current passport in the archive (passport estimate "
                  "--store), else the ideal stand");
  sub->add_flag("--ideal-stand", o->ideal_stand,
                "solve with the ideal stand even when the archive keeps a passport of it");
  sub->add_option("--method", o->method,
                  "solve: analytic (seed eq. 7, the default), iterative, or joint (Ceres least "
                  "squares over every row: any plan; with the drift walk, generalised least "
                  "squares per start)")
      ->check(CLI::IsMember({"analytic", "iterative", "joint"}));
  o->fit.Register(sub, false);
  sub->add_option("--report", o->report_dir,
                  "after storing the result, write its certificate into this directory "
                  "(certificate.html, .json, .pdf; as `dtgcal report`)");
  sub->add_option("--spec", o->spec,
                  "gyro specification (dtg-gyro-spec/1 YAML): a result with a value outside a "
                  "plausible range is not stored (exit 3, fit.implausible); with --report also "
                  "the decision under the lab's ILAC-G8 rule (PASS, CONDITIONAL PASS, CONDITIONAL "
                  "FAIL, FAIL)");
  sub->add_flag("--no-pdf", o->no_pdf, "with --report: HTML and JSON only (no Chromium)");
  RegisterCertificateOptions(sub, &o->lab, &o->details, &o->temperature_c);
  sub->callback([o, action] { *action = [o] { return RunCertify(*o); }; });
}

}  // namespace dtg::cli
