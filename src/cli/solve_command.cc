#include "cli_common.h"
#include "fit_options.h"

#include <iostream>
#include <memory>

#include "dtg/app/output_paths.h"
#include "dtg/app/session_passport.h"
#include "dtg/app/session_sets.h"
#include "dtg/calibration.h"
#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/measurement_merge.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"

namespace dtg::cli {

namespace {

struct SolveOptions {
  std::vector<std::string> measurements;
  SiteOptions site;
  std::string method = "analytic";
  std::string passport;
  std::string archive;  // with sessions: archived sessions to solve
  std::vector<std::string> sessions;
  bool ideal_stand = false;
  std::string json_out;
  IterativeOptions iterative;
  JointOptions joint;
  std::string loss = "none";
  FitOptions fit;
};

int RunSolve(const SolveOptions& o) {
  std::vector<app::NamedPath> inputs = {
      {"--passport", o.passport}, {"--site", o.site.site_file}, {"--archive", o.archive}};
  for (const std::string& m : o.measurements) inputs.push_back({"measurements", m});
  app::CheckOutputPaths(inputs, {{"--json", o.json_out}});
  if (o.measurements.empty() && o.sessions.empty())
    ThrowBadInput("cli.usage", "solve needs measurement files or --archive A.db --session S");
  if (!o.sessions.empty() && o.archive.empty())
    ThrowBadInput("cli.usage", "--session needs --archive A.db");
  if (!o.archive.empty() && o.sessions.empty())
    ThrowBadInput("cli.usage", "--archive needs --session S (the sessions to solve)");
  if (o.ideal_stand && !o.passport.empty())
    ThrowBadInput("cli.usage", "--ideal-stand and --passport exclude each other");
  const bool site_given = !o.site.latitude_text.empty() || !o.site.site_file.empty();
  app::ArchivedSets archived;
  if (!o.sessions.empty())
    archived = app::LoadArchivedSessions(
        o.archive, o.sessions, site_given ? std::optional<Site>(o.site.Resolve()) : std::nullopt);
  const Site site = archived.site ? *archived.site : o.site.Resolve();
  if (o.method != "joint" && (o.joint.estimate_passport || o.joint.fit_wh || o.loss != "none" ||
                              o.joint.allow_unobservable))
    ThrowBadInput("cli.joint-only",
                  "--estimate-passport, --fit-wh, --loss and --allow-unobservable need "
                  "--method joint");
  if (o.measurements.size() + o.sessions.size() > 1 && o.method != "joint")
    ThrowBadInput("cli.joint-only",
                  "several measurement files or sessions are one joint fit: --method joint");
  std::vector<NamedSet> sets;
  for (const std::string& m : o.measurements)
    sets.push_back({SourceStem(m), ReadMeasurementsCsv(m)});
  for (NamedSet& s : archived.sets) sets.push_back(std::move(s));
  const MeasurementSet set = MergeMeasurementSets(sets);
  if (o.fit.HasPriors() && !o.joint.estimate_passport)
    ThrowBadInput("cli.prior",
                  "--level-prior-arcsec and --azimuth-prior-arcsec need --method joint "
                  "--estimate-passport");
  // Archived sessions: the passport given, else the stand's current one in the archive.
  app::PassportChoice choice;
  if (!o.sessions.empty()) {
    hw::Archive archive(o.archive, hw::OpenMode::kReadOnly);
    choice = app::ChoosePassport(archive, o.archive, archived.stand, o.passport, o.ideal_stand);
    if (choice.used.contains("version")) std::cerr << "solve: " << choice.source << "\n";
  } else if (!o.passport.empty()) {
    choice.passport = ReadStandFile(o.passport);
    choice.source = o.passport;
  }
  StandPassport passport = choice.passport;
  passport = PassportForFit(passport, StandStopsOf(set), o.joint.estimate_passport, choice.source);
  if (o.fit.HasPriors()) passport = o.fit.Priors(passport, set);
  CalibrationOptions options;
  const std::optional<Method> method = MethodFromName(o.method);
  if (!method) ThrowBadInput("cli.method", "--method " + o.method + " is not available");
  options.method = *method;
  options.iterative = o.iterative;
  options.joint = o.joint;
  o.fit.ApplyTo(&options);  // after the joint options: it sets their thread count
  options.joint.loss = o.loss == "huber"    ? JointLoss::kHuber
                       : o.loss == "cauchy" ? JointLoss::kCauchy
                                            : JointLoss::kNone;
  if (o.fit.drift_walk_deg_h_rth < 0.0)  // not given: sim sessions' gyro's, as certify takes it
    options.drift_walk_deg_h_rth = archived.simulated_drift_walk_deg_h_rth;
  CalibrationResult result = Calibrate(set, passport, site, options);
  result.site = SiteJson(site);
  if (!o.sessions.empty()) {
    result.method_details["archive"] = o.archive;
    result.method_details["sessions"] = o.sessions;
  }
  if (!choice.used.empty()) result.method_details["passport"] = choice.used;
  if (!o.json_out.empty()) WriteCalibrationJson(o.json_out, result);
  std::cout << FormatCalibrationTable(result);
  return 0;
}

}  // namespace

void RegisterSolve(CLI::App& app, Action* action);
const CommandRegistration kRegistration("solve", &RegisterSolve);

// dtgcal solve MEAS.csv --lat DEG --method analytic|iterative|joint [--passport P] [--json OUT]
void RegisterSolve(CLI::App& app, Action* action) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* sub = app.add_subcommand(
      "solve",
      "Estimate the gyro's parameters from a measurements file (dtg-measurements/1).\n"
      "Units: K* deg/h/mA, wg*/wkv* deg/h/g, wh deg/h/g^2, w0* deg/h, currents mA, angles deg.");
  sub->add_option("measurements", o->measurements,
                  "measurements CSV(s) (dtg-measurements/1); several: one joint fit with the "
                  "stand's angles shared, each start named FILE/START, a file without a gyro "
                  "column its own gyro named after the file");
  sub->add_option("--archive", o->archive,
                  "session archive holding the --session sessions (solved as exported, with the "
                  "stand's current passport unless --passport or --ideal-stand)");
  sub->add_option("--session", o->sessions,
                  "archive session(s) to solve (repeatable; several: --method joint), their "
                  "starts named SESSION/START; the site is theirs unless --lat/--site");
  sub->add_flag("--ideal-stand", o->ideal_stand,
                "with --archive: the ideal stand, not the stand's current passport");
  o->site.Register(sub);
  sub->add_option("--method", o->method,
                  "analytic: seed eq. 7, exact 4x4 solve; iterative: successive approximations; "
                  "joint: Ceres least squares over every row (any plan, several gyros)")
      ->check(CLI::IsMember({"analytic", "iterative", "joint"}))
      ->default_val("analytic");
  sub->add_option("--passport", o->passport,
                  "stand passport JSON (dtg-stand-passport/1): orientation errors of each "
                  "position, deg (a kinematic one: of any stop); ideal stand when absent");
  sub->add_option("--json", o->json_out, "write the result as dtg-calibration/1 JSON to this file");
  sub->add_option("--tolerance", o->iterative.tolerance,
                  "iterative: stop when the relative change of K and Wn is below this")
      ->default_val(o->iterative.tolerance);
  sub->add_option("--max-iterations", o->iterative.max_iterations,
                  "iterative: give up (exit 3) after this many iterations")
      ->default_val(o->iterative.max_iterations);
  sub->add_flag("--estimate-passport", o->joint.estimate_passport,
                "joint: also fit (alpha, beta, gamma) of every position in the file; passport "
                "sigmas are priors; gauge mean gamma = 0 unless a gamma prior fixes it");
  sub->add_flag("--fit-wh", o->joint.fit_wh,
                "joint: fit the anisoelastic term wh, deg/h/g^2 (needs tilted positions)");
  sub->add_option("--loss", o->loss,
                  "joint: robust loss on the whitened current residuals: none|huber|cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->default_val("none");
  sub->add_option("--loss-scale", o->joint.loss_scale,
                  "joint: scale of the robust loss, in sigmas of the current residual")
      ->default_val(o->joint.loss_scale);
  sub->add_flag("--allow-unobservable", o->joint.allow_unobservable,
                "joint: a converged fit with unobservable directions is reported (listed, null "
                "sigmas) instead of exit 3; a fit that did not converge is still exit 3");
  o->fit.Register(sub, true);
  sub->callback([o, action] { *action = [o] { return RunSolve(*o); }; });
}

}  // namespace dtg::cli
