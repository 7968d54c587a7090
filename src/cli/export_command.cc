// dtgcal export A.db --session NAME [--csv OUT.csv] [--samples RAW.csv]: the export workflow
// (dtg/app/session_export.h); this file fills the request and reports what was written.
#include <iostream>
#include <memory>

#include "dtg/app/session_export.h"
#include "dtg/error.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

struct ExportOptions {
  app::SessionExportRequest request;
  // CLI11 binds plain numbers: not given until set (the request keeps "not given" apart).
  static constexpr double kNotGiven = -1e300;
  double lock_repeatability_arcsec = kNotGiven;
};

int RunExport(ExportOptions o) {
  app::SessionExportRequest& r = o.request;
  if (o.lock_repeatability_arcsec != ExportOptions::kNotGiven)
    r.lock_repeatability_arcsec = o.lock_repeatability_arcsec;
  // The library exports without writing (Python reads the columns); a command must write.
  if (r.csv.empty() && r.samples.empty())
    ThrowBadInput("cli.export-output", "give --csv OUT.csv, --samples RAW.csv or both");
  const app::SessionExportOutcome out = app::Export(r);
  if (!out.missing.empty() && !r.csv.empty()) {
    std::string labels;
    for (const std::string& l : out.missing) labels += " " + l;
    std::cerr << "dtgcal: warning: session '" << r.session
              << "' is not complete; positions without a complete measurement:" << labels << "\n";
  }
  if (!r.csv.empty())
    std::cerr << "dtgcal: wrote " << out.exported->set.rows.size() << " row(s) to " << r.csv
              << "\n";
  if (!r.samples.empty()) std::cerr << "dtgcal: wrote the raw samples to " << r.samples << "\n";
  return 0;
}

}  // namespace

void RegisterExport(CLI::App& app, Action* action);
const CommandRegistration kRegistration("export", &RegisterExport);

void RegisterExport(CLI::App& app, Action* action) {
  auto o = std::make_shared<ExportOptions>();
  app::SessionExportRequest& r = o->request;
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write a session's measurements (dtg-measurements/1 CSV): one row per position with a "
      "complete measurement; start = the gyro turn-on it was measured in; Jx_mA, Jy_mA means; "
      "sigma_J*_mA: batch means of the samples (honest for correlated noise); samples; "
      "duration_s; t_start_s; lock_repeatability_arcsec (see --lock-repeatability-arcsec), "
      "which the estimators add to sigma_J from their own gyro model.");
  sub->add_option("archive", r.archive, "session archive: a SQLite file or a postgresql:// URI")
      ->required();
  sub->add_option("--session", r.session, "session name; latest: the archive's newest session")
      ->required();
  sub->add_option("--csv", r.csv, "output measurements file");
  sub->add_option("--samples", r.samples,
                  "also (or only) write every raw sample of the positions with a complete "
                  "measurement: start,position,t_s,Jx_mA,Jy_mA (the format of simulate "
                  "--samples-out; dtgcal allan reads it)");
  sub->add_option("--batches", r.batches,
                  "batches for the standard uncertainty of each mean, " + hw::kBatchesRange.Text())
      ->default_val(r.batches);
  sub->add_option(
      "--lock-repeatability-arcsec", o->lock_repeatability_arcsec,
      "the stand's locking repeatability, arcsec 1-sigma per angle per lock, " +
          hw::kLockRepeatabilityRange_arcsec.Text() +
          ", written in the lock_repeatability_arcsec column (the estimators add its term to "
          "sigma_J); 0: no column; default: the value recorded with the session (30 when none "
          "was)");
  sub->callback([o, action] { *action = [o] { return RunExport(*o); }; });
}

}  // namespace dtg::cli
