// dtgcal certify --backend sim|serial:DEV|tcp:HOST:PORT [--plan P] [--lat DEG] [--archive A.db]
// The main job: run (or resume) a session, export it, solve with the seed's analytic method and
// append the result to the archive.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "hw_cli.h"
#include "dtg/calibration.h"
#include "dtg/measurements.h"
#include "dtg/hw/archive/export.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"

namespace dtg::cli {

namespace {

struct CertifyOptions {
  RunOptions run;
  std::string csv;
  std::string json;
  std::string passport;  // solve: the stand passport to take the angles from
};

int RunCertify(CertifyOptions o) {
  o.run.default_session_prefix = "certify";
  std::string name;
  const int run_status = ExecuteRun(o.run, &name);
  if (run_status != 0) return run_status;

  hw::Archive archive(o.run.archive, false);
  const std::optional<hw::SessionRecord> session = archive.FindSession(name);
  const hw::ExportOptions export_options = SessionExportOptions(*session, 16, -1.0);
  const hw::ExportResult e = hw::ExportSession(archive, *session, export_options);
  if (!e.warning.empty()) std::cerr << "dtgcal: warning: " << e.warning << "\n";
  if (!o.csv.empty())
    WriteMeasurementsCsv(o.csv, e.set, "dtg-measurements/1 from " + o.run.archive + ", session " +
                                           name + "\n" + e.sigma_note);
  const Site site = *export_options.site;
  const StandPassport passport = o.passport.empty() ? StandPassport{} : ReadPassportJson(o.passport);
  std::vector<EightPositionProblem> problems;
  for (const std::string& gyro : GyroIds(e.set))
    problems.push_back(BuildEightPositionProblem(e.set, gyro, passport, site));
  CalibrationResult result = AnalyticCalibration(problems);
  result.site = SiteJson(site);
  result.method_details["session"] = name;
  result.method_details["archive"] = o.run.archive;
  const std::int64_t id = archive.AppendResult(session->id, result.method, ToJson(result).dump());
  archive.LogEvent(session->id, "result", "calibration result " + std::to_string(id) + " stored");
  if (!o.json.empty()) WriteCalibrationJson(o.json, result);
  std::cout << "session " << name << " (archive " << o.run.archive << ", result " << id << ")\n";
  std::cout << FormatCalibrationTable(result);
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
      "them with the seed's analytic method and append the calibration result to the archive.\n"
      "Defaults: --backend sim, the shipped eight-position plan, --lat 55.75, --archive "
      "dtgcal.db, the Table 2 gyro in the simulator. Units as in `dtgcal solve`.");
  o->run.Register(sub, true);
  sub->add_option("--csv", o->csv, "also write the exported measurements to this file");
  sub->add_option("--json", o->json, "also write the result (dtg-calibration/1) to this file");
  sub->add_option("--passport", o->passport,
                  "solve: stand passport JSON with the orientation errors of each position");
  sub->callback([o, action] { *action = [o] { return RunCertify(*o); }; });
}

}  // namespace dtg::cli
