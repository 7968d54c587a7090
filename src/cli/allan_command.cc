// dtgcal allan SAMPLES.csv | A.db --session S [--position L]... [--taus all|octave|decade]
//   [--calibration RESULT.json | --unit mA|deg/h] [--json OUT] [--kalibr IMU.yaml] [--plot PREFIX]
// Overlapping Allan deviation of every (start, position, axis) series with chi-square intervals
// from the Greenhall-Riley EDF, the IEEE 952 noise terms (in deg/h also in datasheet units), the
// pooled curve of each axis and the dwell where the curves bottom out. The workflow is dtg_app's
// entry (dtg/app/allan.h) over dtg_allan's request, shared with the Python module; this file fills
// the request, shows progress and prints the table.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/allan/allan_table.h"
#include "dtg/app/allan.h"
#include "progress.h"

namespace dtg::cli {

namespace {

// Work above which progress is shown (about a second each: reading ~1e6 samples of text, the
// analysis of ~2e7 samples).
constexpr std::size_t kProgressBytes = 40'000'000;
constexpr std::size_t kProgressSamples = 20'000'000;

int RunAllanCommand(allan::AllanRequest r) {
  r.plot_title = "dtgcal allan";
  std::unique_ptr<Progress> reading, analysis;
  app::AllanHooks hooks;
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(r.samples, ec);
  if (r.session.empty() && !ec && bytes > kProgressBytes)
    hooks.read = [&](double f) {
      if (!reading) reading = std::make_unique<Progress>("reading samples", 1000);
      reading->Update(static_cast<long>(f * 1000));
    };
  bool show_analysis = false;
  hooks.analysis_begins = [&](std::size_t samples) {
    if (reading) reading->Finish();
    show_analysis = samples > kProgressSamples;
  };
  hooks.series_done = [&](std::size_t done, std::size_t total) {
    if (!show_analysis) return;
    if (!analysis) analysis = std::make_unique<Progress>("allan", static_cast<long>(total));
    analysis->Update(static_cast<long>(done));
  };
  const app::AllanOutcome out = app::Allan(r, hooks);
  if (analysis) analysis->Finish();
  if (!out.missing.empty()) {
    std::string labels;
    for (const std::string& l : out.missing) labels += " " + l;
    std::cerr << "dtgcal: warning: session '" << r.session
              << "': positions without a complete measurement (left out):" << labels << "\n";
  }
  TextOut() << allan::FormatAllanTable(out.run.series);
  if (!r.json.empty()) std::cerr << "dtgcal: wrote " << r.json << "\n";
  if (!r.kalibr.empty()) std::cerr << "dtgcal: wrote " << r.kalibr << "\n";
  if (!r.plot.empty())
    std::cerr << "dtgcal: wrote " << r.PlotSvg() << " and " << r.PlotPng() << "\n";
  return 0;
}

}  // namespace

void RegisterAllan(CLI::App& app, Action* action);
const CommandRegistration kRegistration("allan", &RegisterAllan);

void RegisterAllan(CLI::App& app, Action* action) {
  auto r = std::make_shared<allan::AllanRequest>();
  CLI::App* sub = app.add_subcommand(
      "allan",
      "Noise analysis of raw samples: overlapping Allan deviation of every (start, position, "
      "axis) series at tau = m/rate (s), with 68.3 % and 95 % chi-square intervals from the "
      "Greenhall-Riley equivalent degrees of freedom of the noise identified at each tau, the "
      "IEEE 952 noise terms, the pooled curve of each axis (the series that are one process) and "
      "the dwell where the curves bottom out (docs/allan.md). Units: mA, or deg/h through K; in "
      "deg/h the terms also in datasheet units (ARW deg/sqrt(h) and rad/s/sqrt(Hz), bias "
      "instability deg/h, RRW deg/h/sqrt(h) and rad/s^2/sqrt(Hz)).");
  sub->add_option("samples", r->samples,
                  "raw-samples CSV (start,position,t_s,Jx_mA,Jy_mA: simulate --samples-out, "
                  "export --samples), or a session archive with --session")
      ->required();
  sub->add_option("--session", r->session,
                  "session name (latest: the archive's newest): read the samples from the archive");
  sub->add_option("--position", r->positions, "analyse only this position label (repeatable)");
  sub->add_option("--taus", r->taus,
                  "averaging factors m (tau = m / rate_hz, s), all up to N/4 samples: octave "
                  "(1, 2, 4, ...), decade (1, 2, 4, 10, 20, ...) or all")
      ->check(CLI::IsMember({"all", "octave", "decade"}))
      ->default_val("octave");
  sub->add_option("--calibration", r->calibration,
                  "dtg-calibration/1 result whose K (deg/h/mA) turns currents into rates: the "
                  "series are then in deg/h");
  sub->add_option("--unit", r->unit,
                  "mA (the currents as measured) or deg/h (through K: --calibration, else the "
                  "session's stored result)")
      ->check(CLI::IsMember({"mA", "deg/h"}))
      ->default_val("mA");
  sub->add_option("--json", r->json, "write the analysis as dtg-allan/1 JSON here");
  sub->add_option("--kalibr", r->kalibr,
                  "write Kalibr's imu.yaml gyroscope keys here (gyroscope_noise_density "
                  "rad/s/sqrt(Hz), gyroscope_random_walk rad/s^2/sqrt(Hz), update_rate Hz) from "
                  "the pooled curve of each axis, the larger axis; needs the series in deg/h");
  sub->add_option("--plot", r->plot,
                  "write the log-log figure (68.3 % bars, fitted IEEE 952 slopes) to PREFIX.svg "
                  "and PREFIX.png (gnuplot)");
  sub->callback([r, action] { *action = [r] { return RunAllanCommand(*r); }; });
}

}  // namespace dtg::cli
