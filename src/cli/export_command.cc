// dtgcal export A.db --session NAME --csv OUT.csv (dtg/app/session_export.h)
#include <iostream>
#include <memory>

#include "dtg/app/output_paths.h"
#include "dtg/app/session_export.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

int RunExport(const app::SessionExportRequest& o, const std::string& csv) {
  app::CheckOutputPaths({{"archive", o.archive}}, {{"--csv", csv}});
  const hw::ExportResult e = app::ExportStoredSession(o);
  if (!e.missing.empty()) {
    std::string labels;
    for (const std::string& l : e.missing) labels += " " + l;
    std::cerr << "dtgcal: warning: session '" << o.session
              << "' is not complete; positions without a complete measurement:" << labels << "\n";
  }
  app::WriteExportedCsv(csv, e, o);
  std::cerr << "dtgcal: wrote " << e.set.rows.size() << " row(s) to " << csv << "\n";
  return 0;
}

}  // namespace

void RegisterExport(CLI::App& app, Action* action);
const CommandRegistration kRegistration("export", &RegisterExport);

void RegisterExport(CLI::App& app, Action* action) {
  struct ExportOptions : app::SessionExportRequest {
    std::string csv;
  };
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write a session's measurements (dtg-measurements/1 CSV): one row per position with a "
      "complete measurement; start = the gyro turn-on it was measured in; Jx_mA, Jy_mA means; "
      "sigma_J*_mA: batch means of the samples (honest for correlated noise); samples; "
      "duration_s; t_start_s; lock_repeatability_arcsec (see --lock-repeatability-arcsec), "
      "which the estimators add to sigma_J from their own gyro model.");
  sub->add_option("archive", o->archive, "session archive (SQLite)")->required();
  sub->add_option("--session", o->session, "session name")->required();
  sub->add_option("--csv", o->csv, "output measurements file")->required();
  sub->add_option("--batches", o->batches,
                  "batches for the standard uncertainty of each mean (>= 2)")
      ->default_val(16)
      ->check(CLI::Range(2, 1000));
  sub->add_option(
         "--lock-repeatability-arcsec", o->lock_repeatability_arcsec,
         "the stand's locking repeatability, arcsec 1-sigma per angle per lock, written in "
         "the lock_repeatability_arcsec column (the estimators add its term to sigma_J); "
         "0: no column; default: the value recorded with the session (30 when none was)")
      ->check(CLI::Range(0.0, 3600.0));
  sub->callback([o, action] { *action = [o] { return RunExport(*o, o->csv); }; });
}

}  // namespace dtg::cli
