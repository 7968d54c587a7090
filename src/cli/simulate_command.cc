// dtgcal simulate: synthetic measurements with their truth, from the static generator
// (src/dtg/sim/static_simulator.h). A thin wrapper: read the inputs, simulate, write atomically.
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "dtg/app/output_paths.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/sim/truth_json.h"

namespace dtg::cli {

namespace {

struct SimulateOptions {
  std::string plan, gyro, passport, csv_out, truth_out, samples_out;
  std::optional<std::string> gyro_id;
  SiteOptions site;
  std::uint64_t seed = 1;
  std::string level = "samples";
};

int RunSimulate(const SimulateOptions& o) {
  app::CheckOutputPaths(
      {{"--plan", o.plan},
       {"--gyro", o.gyro},
       {"--passport", o.passport},
       {"--site", o.site.site_file}},
      {{"--csv", o.csv_out}, {"--truth-json", o.truth_out}, {"--samples-out", o.samples_out}});
  const Site site = o.site.Resolve();
  const TestPlan plan = ReadTestPlanYaml(o.plan);
  sim::GyroDescription gyro = sim::ReadGyroDescriptionYaml(o.gyro);
  if (o.gyro_id) {
    // One gyro file for many simulated gyros (a production history for passport estimate).
    if (o.gyro_id->empty() || o.gyro_id->find_first_of(",\"\r\n") != std::string::npos)
      ThrowBadInput("cli.gyro-id",
                    "--gyro-id '" + *o.gyro_id +
                        "': an id is one non-empty CSV field (no comma, quote or line break)");
    gyro.id = *o.gyro_id;
  }
  const StandPassport passport =
      o.passport.empty()
          ? StandPassport{}
          : PassportAtPositions(ReadStandFile(o.passport), StandStopsOf(plan), o.passport);
  sim::StaticSimulationOptions options;
  options.level = o.level == "means" ? sim::StaticSimulationOptions::Level::kMeans
                                     : sim::StaticSimulationOptions::Level::kSamples;
  options.keep_samples = !o.samples_out.empty();
  if (options.keep_samples && options.level == sim::StaticSimulationOptions::Level::kMeans)
    ThrowBadInput("cli.level", "--samples-out needs --level samples (means are drawn directly)");
  sim::NormalSource rng(o.seed);
  const sim::StaticSimulation s = sim::SimulateStatic(plan, gyro, passport, site, rng, options);

  // Everything is formatted before anything is written, so that a failure leaves no output.
  const std::string comment = "simulated by dtgcal simulate: plan " + plan.name + ", gyro " +
                              gyro.id + ", seed " + std::to_string(o.seed) + ", level " + o.level;
  const std::string csv = FormatMeasurementsCsv(s.measurements, comment);
  const std::string truth =
      o.truth_out.empty() ? "" : sim::StaticTruthJson(s, o.seed, SiteJson(site)).dump(2) + "\n";
  const std::string samples = o.samples_out.empty() ? "" : sim::FormatSamplesCsv(s);
  WriteFileAtomically(o.csv_out, csv);
  if (!o.truth_out.empty()) WriteFileAtomically(o.truth_out, truth);
  if (!o.samples_out.empty()) WriteFileAtomically(o.samples_out, samples);
  std::cout << "simulated " << s.measurements.rows.size() << " positions in "
            << s.truth.starts.size() << " starts -> " << o.csv_out << "\n";
  return 0;
}

}  // namespace

void RegisterSimulate(CLI::App& app, Action* action);
const CommandRegistration kRegistration("simulate", &RegisterSimulate);

// dtgcal simulate --plan P.yaml --gyro G.yaml [--passport S.json] --lat DEG [--seed N] --csv OUT
//                 [--truth-json T] [--samples-out RAW]
void RegisterSimulate(CLI::App& app, Action* action) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Synthetic measurements (dtg-measurements/1) of a simulated gyro on the stand, with the "
      "truth behind them.\nUnits: currents mA, rates deg/h, angles deg; the same seed gives the "
      "same bytes.");
  sub->add_option("--plan", o->plan, "test plan YAML (dtg-test-plan/1)")->required();
  sub->add_option("--gyro", o->gyro,
                  "gyro description YAML: Kx Ky Kxy Kyx (deg/h/mA), wgx wgy wkvx wkvy (deg/h/g), "
                  "wh (deg/h/g^2), w0x w0y (deg/h) and noise keys (docs/simulator.md)")
      ->required();
  sub->add_option("--passport", o->passport,
                  "stand passport JSON (dtg-stand-passport/1): orientation errors of each "
                  "position, deg; ideal stand when absent");
  o->site.Register(sub);
  sub->add_option("--gyro-id", o->gyro_id,
                  "the gyro's id in the CSV and the truth instead of the description's own (one "
                  "description, many simulated gyros)");
  sub->add_option("--seed", o->seed, "seed of the random draws (unsigned 64-bit)")->default_val(1);
  sub->add_option("--csv", o->csv_out, "write the measurements CSV here")->required();
  sub->add_option("--truth-json", o->truth_out,
                  "write the truth (gyro, w0 drawn per start, angles per visit, passport) here");
  sub->add_option("--samples-out", o->samples_out,
                  "write every current sample (start, position, t_s, Jx_mA, Jy_mA) here");
  sub->add_option("--level", o->level,
                  "samples: simulate every sample; means: draw each mean from its exact "
                  "distribution (faster, same statistics, other draws)")
      ->check(CLI::IsMember({"samples", "means"}))
      ->default_val("samples");
  sub->callback([o, action] { *action = [o] { return RunSimulate(*o); }; });
}

}  // namespace dtg::cli
