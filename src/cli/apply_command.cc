// dtgcal apply RESULT.json SAMPLES.csv (--measurements M.csv | --plan P.yaml) --out RATES.csv:
// compensated rates of case x and y (w = K J + w0 + Wn n + wh nz n, deg/h or rad/s) of every raw
// sample, with their uncertainty from the result's covariance. The workflow is dtg_app's
// (dtg/app/apply.h); this file fills the request and reports.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/app/apply.h"

namespace dtg::cli {

namespace {

int RunApply(const app::ApplyRequest& r) {
  const app::ApplyOutcome out = app::Apply(r);
  for (const std::string& note : out.notes) std::cerr << "dtgcal: warning: " << note << "\n";
  std::cerr << "dtgcal: compensated " << out.samples << " sample(s) of gyro " << out.gyro << " (w0 "
            << r.w0 << ", covariance " << ParameterCovarianceSourceName(out.covariance) << ")";
  if (r.out != "-") std::cerr << ": wrote " << r.out;
  std::cerr << "\n";
  return 0;
}

}  // namespace

void RegisterApply(CLI::App& app, Action* action);
const CommandRegistration kRegistration("apply", &RegisterApply);

void RegisterApply(CLI::App& app, Action* action) {
  auto r = std::make_shared<app::ApplyRequest>();
  CLI::App* sub = app.add_subcommand(
      "apply",
      "Compensated rates from raw torquer currents: w = K J + w0 + Wn n + wh nz n (deg/h, or "
      "rad/s with --unit) of case x and y for every sample, n the specific force (g) of the "
      "sample's stand position, with sigmas and correlation from the result's covariance (the "
      "calibration's uncertainty, not the currents' noise).");
  sub->add_option("result", r->result, "calibration result (dtg-calibration/1)")->required();
  sub->add_option("samples", r->samples,
                  "raw-samples CSV (start,position,t_s,Jx_mA,Jy_mA: simulate --samples-out, "
                  "export --samples)")
      ->required();
  sub->add_option("--measurements", r->measurements,
                  "measurements file (dtg-measurements/1) whose rows give the positions' set "
                  "angles theta_deg, phi_deg (the same session's export --csv or simulate --csv)");
  sub->add_option("--plan", r->plan, "test plan (dtg-test-plan/1) giving the positions' angles");
  sub->add_option("--passport", r->passport,
                  "stand passport: the positions' orientation errors (deg); default: the ideal "
                  "stand");
  sub->add_option("--w0", r->w0,
                  "turn-on drift: start (each sample's start's own w0 in the result) or mean (the "
                  "turn-on mean, for a new turn-on; its sigma adds the starts' scatter)")
      ->default_str("start");
  sub->add_option("--unit", r->unit, "unit of the rates and sigmas: deg/h or rad/s")
      ->default_str("deg/h");
  sub->add_option("--gyro", r->gyro, "the gyro of a result with several (its id)");
  sub->add_option("--out", r->out, "write the rates (dtg-rates/1 CSV) here ('-': standard output)")
      ->required();
  sub->callback([r, action] { *action = [r] { return RunApply(*r); }; });
}

}  // namespace dtg::cli
