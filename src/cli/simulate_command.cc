// dtgcal simulate: synthetic measurements with their truth, from the static generator
// (src/dtg/sim/static_simulator.h), through the simulate workflow (dtg/app/simulate.h).
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/app/simulate.h"

namespace dtg::cli {

namespace {

struct SimulateOptions {
  app::SimulateRequest request;
  SiteOptions site;  // bound to request.site on run
};

int RunSimulate(SimulateOptions o) {
  app::SimulateRequest& r = o.request;
  r.site = o.site;
  r.made_by = "dtgcal simulate";
  const app::SimulateOutcome out = app::Simulate(r);
  TextOut() << "simulated " << out.simulation.measurements.rows.size() << " positions in "
            << out.simulation.truth.starts.size() << " starts -> " << r.csv << "\n";
  return 0;
}

}  // namespace

void RegisterSimulate(CLI::App& app, Action* action);
const CommandRegistration kRegistration("simulate", &RegisterSimulate);

// dtgcal simulate --plan P.yaml --gyro G.yaml [--passport S.json] --lat DEG [--seed N] --csv OUT
//                 [--truth-json T] [--samples-out RAW]
void RegisterSimulate(CLI::App& app, Action* action) {
  auto o = std::make_shared<SimulateOptions>();
  app::SimulateRequest& r = o->request;
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Synthetic measurements (dtg-measurements/1) of a simulated gyro on the stand, with the "
      "truth behind them.\nUnits: currents mA, rates deg/h, angles deg; the same seed gives the "
      "same bytes.");
  sub->add_option("--plan", r.plan, "test plan YAML (dtg-test-plan/1)")->required();
  sub->add_option("--gyro", r.gyro,
                  "gyro description YAML: Kx Ky Kxy Kyx (deg/h/mA), wgx wgy wkvx wkvy (deg/h/g), "
                  "wh (deg/h/g^2), w0x w0y (deg/h) and noise keys (docs/simulator.md)")
      ->required();
  sub->add_option("--passport", r.passport,
                  "stand passport JSON (dtg-stand-passport/1): orientation errors of each "
                  "position, deg; ideal stand when absent");
  o->site.Register(sub);
  sub->add_option("--gyro-id", r.gyro_id,
                  "the gyro's id in the CSV and the truth instead of the description's own (one "
                  "description, many simulated gyros)");
  sub->add_option("--seed", r.seed, "seed of the random draws (unsigned 64-bit)")->default_val(1);
  sub->add_option("--csv", r.csv, "write the measurements CSV here")->required();
  sub->add_option("--truth-json", r.truth_json,
                  "write the truth (gyro, w0 drawn per start, angles per visit, passport) here");
  sub->add_option("--samples-out", r.samples_out,
                  "write every current sample (start, position, t_s, Jx_mA, Jy_mA) here");
  sub->add_option("--level", r.level,
                  "samples: simulate every sample; means: draw each mean from its exact "
                  "distribution (faster, same statistics, other draws)")
      ->check(CLI::IsMember({"samples", "means"}))
      ->default_val("samples");
  sub->callback([o, action] { *action = [o] { return RunSimulate(*o); }; });
}

}  // namespace dtg::cli
