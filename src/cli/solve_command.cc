#include "cli_common.h"
#include "fit_options.h"

#include <iostream>
#include <memory>

#include "dtg/app/solve.h"
#include "dtg/calibration.h"

namespace dtg::cli {

namespace {

struct SolveOptions {
  app::SolveRequest request;
  SiteOptions site;  // bound to request.site on run
  FitOptions fit;    // bound to request.fit on run
};

int RunSolve(SolveOptions o) {
  o.request.site = o.site;
  o.request.fit = o.fit.Request();
  const app::SolveOutcome out = app::Solve(o.request);
  for (const std::string& note : out.notes) std::cerr << "solve: " << note << "\n";
  TextOut() << FormatCalibrationTable(out.result);
  return 0;
}

}  // namespace

void RegisterSolve(CLI::App& app, Action* action);
const CommandRegistration kRegistration("solve", &RegisterSolve);

// dtgcal solve MEAS.csv --lat DEG --method analytic|iterative|joint [--passport P] [--json OUT]
//   [--spec SPEC.yaml]
void RegisterSolve(CLI::App& app, Action* action) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* sub = app.add_subcommand(
      "solve",
      "Estimate the gyro's parameters from a measurements file (dtg-measurements/1).\n"
      "Units: K* deg/h/mA, wg*/wkv* deg/h/g, wh deg/h/g^2, w0* deg/h, currents mA, angles deg.");
  app::SolveRequest& r = o->request;
  sub->add_option("measurements", r.measurements,
                  "measurements CSV(s) (dtg-measurements/1); several: one joint fit with the "
                  "stand's angles shared, each start named FILE/START, a file without a gyro "
                  "column its own gyro named after the file");
  sub->add_option("--archive", r.archive,
                  "session archive holding the --session sessions (solved as exported, with the "
                  "stand's current passport unless --passport or --ideal-stand)");
  sub->add_option("--session", r.sessions,
                  "archive session(s) to solve (repeatable; several: --method joint; latest: the "
                  "archive's newest), their starts named SESSION/START; the site is theirs unless "
                  "--lat/--site");
  sub->add_flag("--ideal-stand", r.ideal_stand,
                "with --archive: the ideal stand, not the stand's current passport");
  o->site.Register(sub);
  sub->add_option("--method", r.method,
                  "analytic: seed eq. 7, exact 4x4 solve; iterative: successive approximations; "
                  "joint: Ceres least squares over every row (any plan, several gyros)")
      ->check(CLI::IsMember({"analytic", "iterative", "joint"}))
      ->default_val("analytic");
  sub->add_option("--passport", r.passport,
                  "stand passport JSON (dtg-stand-passport/1): orientation errors of each "
                  "position, deg (a kinematic one: of any stop); ideal stand when absent");
  sub->add_option("--json", r.json, "write the result as dtg-calibration/1 JSON to this file");
  sub->add_option("--spec", r.spec,
                  "gyro specification (dtg-gyro-spec/1 YAML): a result with a value outside a "
                  "plausible range is refused (exit 3, fit.implausible), nothing written");
  sub->add_option("--tolerance", r.tolerance,
                  "iterative: stop when the relative change of K and Wn is below this")
      ->default_val(r.tolerance);
  sub->add_option("--max-iterations", r.max_iterations,
                  "iterative: give up (exit 3) after this many iterations")
      ->default_val(r.max_iterations);
  sub->add_flag("--estimate-passport", r.estimate_passport,
                "joint: also fit (alpha, beta, gamma) of every position in the file; passport "
                "sigmas are priors; gauge mean gamma = 0 unless a gamma prior fixes it");
  sub->add_flag("--fit-wh", r.fit_wh,
                "joint: fit the anisoelastic term wh, deg/h/g^2 (needs tilted positions)");
  sub->add_option("--loss", r.loss,
                  "joint: robust loss on the whitened current residuals: none|huber|cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->default_val("none");
  sub->add_option("--loss-scale", r.loss_scale,
                  "joint: scale of the robust loss, in sigmas of the current residual")
      ->default_val(r.loss_scale);
  sub->add_flag("--allow-unobservable", r.allow_unobservable,
                "joint: a converged fit with unobservable directions is reported (listed, null "
                "sigmas) instead of exit 3; a fit that did not converge is still exit 3");
  o->fit.Register(sub, true);
  sub->callback([o, action] { *action = [o] { return RunSolve(*o); }; });
}

}  // namespace dtg::cli
