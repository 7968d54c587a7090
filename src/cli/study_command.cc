// dtgcal study run STUDY.yaml --out DIR [--shard K/N] [--threads N]
// dtgcal study merge DIR... --out DIR
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/study/study_output.h"
#include "dtg/study/study_runner.h"
#include "dtg/text_number.h"
#include "progress.h"

namespace dtg::cli {

namespace {

struct StudyRunOptions {
  std::string study_file, out_dir, shard = "1/1";
  int threads = 0;
  bool no_plots = false, no_sigmas = false;
};

struct StudyMergeOptions {
  std::vector<std::string> dirs;
  std::string out_dir;
  bool no_plots = false;
};

std::pair<int, int> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  const std::optional<long> k =
      slash == std::string::npos ? std::nullopt : ParseLong(text.substr(0, slash));
  const std::optional<long> n =
      slash == std::string::npos ? std::nullopt : ParseLong(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *k < 1 || *k > *n || *n > 100000)
    ThrowBadInput("cli.shard", "--shard " + text + ": expected K/N with 1 <= K <= N (e.g. 3/8)");
  return {static_cast<int>(*k), static_cast<int>(*n)};
}

// The files a study writes into --out, and --out itself, against its inputs.
void CheckStudyOutputs(const std::vector<app::NamedPath>& inputs, const std::string& out_dir) {
  std::vector<app::NamedPath> outputs = {{"--out", out_dir}};
  for (const char* name :
       {"trials.csv", "summary.json", "shard.json", "plot.svg", "plot.png", "plot.gp", "plot.dat"})
    outputs.push_back({"--out", out_dir + "/" + name});
  app::CheckOutputPaths(inputs, outputs);
}

int RunStudy(const StudyRunOptions& o) {
  const auto [k, n] = ParseShard(o.shard);
  if (o.threads < 0) ThrowBadInput("cli.threads", "--threads must be >= 0");
  CheckStudyOutputs({{"study", o.study_file}}, o.out_dir);
  const study::StudySpec spec = study::ReadStudySpec(o.study_file);
  CheckStudyOutputs({{"study", o.study_file}, {"plan", spec.plan_path}, {"gyro", spec.gyro_path}},
                    o.out_dir);
  const auto [first, last] = study::ShardRange(spec.TotalTrials(), k, n);
  Progress progress("study " + spec.name, last - first);
  study::RunOptions run;
  run.first_trial = first;
  run.last_trial = last;
  run.threads = o.threads;
  run.sigmas = !o.no_sigmas;
  run.progress = [&](long done) { progress.Update(done); };
  const std::vector<study::TrialRow> rows = study::RunTrials(spec, run);
  progress.Finish();
  const std::string csv = study::TrialsCsvHeader(spec) + study::FormatTrialsCsvRows(spec, rows);
  const study::PlotStatus plot =
      study::WriteStudyOutput(o.out_dir, spec, first, last, csv, !o.no_plots);
  std::cout << "study " << spec.name << ": trials " << first << ".." << last << " of "
            << spec.TotalTrials() << " -> " << o.out_dir << "/trials.csv, summary.json";
  if (plot.rendered) std::cout << ", plot.svg, plot.png";
  std::cout << "\n";
  if (!plot.rendered && !o.no_plots)
    std::cerr << "dtgcal: warning: no plot: " << plot.message << "\n";
  return 0;
}

int MergeStudy(const StudyMergeOptions& o) {
  std::vector<app::NamedPath> inputs;
  for (const std::string& d : o.dirs) inputs.push_back({"shard directory", d});
  CheckStudyOutputs(inputs, o.out_dir);
  const study::PlotStatus plot = study::MergeStudyOutputs(o.dirs, o.out_dir, !o.no_plots);
  std::cout << "merged " << o.dirs.size() << " shard(s) -> " << o.out_dir << "\n";
  if (!plot.rendered && !o.no_plots)
    std::cerr << "dtgcal: warning: no plot: " << plot.message << "\n";
  return 0;
}

void RegisterStudy(CLI::App& app, Action* action) {
  CLI::App* study = app.add_subcommand(
      "study",
      "Sensitivity studies: Monte Carlo over a grid of misalignment, noise, ADC, passport "
      "and alignment errors, comparing the estimators (see docs/studies.md)");
  study->require_subcommand(1);
  auto run = std::make_shared<StudyRunOptions>();
  CLI::App* r = study->add_subcommand("run", "Run a study (or one shard of it)");
  r->add_option("study", run->study_file, "study file (YAML, dtg-study/1)")->required();
  r->add_option("--out", run->out_dir, "output directory (trials.csv, summary.json, plots)")
      ->required();
  r->add_option("--shard", run->shard,
                "K/N: run only the K-th of N equal blocks of trials (job arrays); merge with "
                "'dtgcal study merge'")
      ->default_val("1/1");
  r->add_option("--threads", run->threads, "worker threads (0: all cores)")->default_val(0);
  r->add_flag("--no-plots", run->no_plots, "do not render plots with gnuplot");
  r->add_flag("--no-sigmas", run->no_sigmas,
              "skip first-order sigmas of the seed's methods (faster; z2 not reported)");
  r->callback([run, action] { *action = [run] { return RunStudy(*run); }; });

  auto merge = std::make_shared<StudyMergeOptions>();
  CLI::App* m = study->add_subcommand("merge", "Merge the output directories of a study's shards");
  m->add_option("dirs", merge->dirs, "shard output directories")->required();
  m->add_option("--out", merge->out_dir, "merged output directory")->required();
  m->add_flag("--no-plots", merge->no_plots, "do not render plots with gnuplot");
  m->callback([merge, action] { *action = [merge] { return MergeStudy(*merge); }; });
}

const CommandRegistration kRegistration("study", &RegisterStudy);

}  // namespace
}  // namespace dtg::cli
