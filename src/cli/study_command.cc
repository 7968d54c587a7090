// dtgcal study run STUDY.yaml --out DIR [--shard K/N] [--threads N]
// dtgcal study merge DIR... --out DIR
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/app/study.h"
#include "dtg/error.h"
#include "dtg/text_number.h"
#include "progress.h"

namespace dtg::cli {

namespace {

struct StudyRunOptions {
  app::StudyRunRequest request;
  std::string shard = "1/1";
  bool no_plots = false, no_sigmas = false;
};

struct StudyMergeOptions {
  app::StudyMergeRequest request;
  bool no_plots = false;
};

// --shard K/N into the request's shard_k and shard_n (which it checks).
void ParseShard(const std::string& text, app::StudyRunRequest* r) {
  const size_t slash = text.find('/');
  const std::optional<long> k =
      slash == std::string::npos ? std::nullopt : ParseLong(text.substr(0, slash));
  const std::optional<long> n =
      slash == std::string::npos ? std::nullopt : ParseLong(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *k < 1 || *k > *n || *n > 100000)
    ThrowBadInput("cli.shard", "--shard " + text + ": expected K/N with 1 <= K <= N (e.g. 3/8)");
  r->shard_k = static_cast<int>(*k);
  r->shard_n = static_cast<int>(*n);
}

int RunStudy(StudyRunOptions o) {
  app::StudyRunRequest& r = o.request;
  ParseShard(o.shard, &r);
  r.plots = !o.no_plots;
  r.sigmas = !o.no_sigmas;
  std::unique_ptr<Progress> progress;
  r.started = [&](const std::string& name, long trials) {
    progress = std::make_unique<Progress>("study " + name, trials);
  };
  r.progress = [&](long done) { progress->Update(done); };
  const app::StudyRunOutcome out = app::RunStudy(r);
  progress->Finish();
  std::cout << "study " << out.spec.name << ": trials " << out.first << ".." << out.last << " of "
            << out.spec.TotalTrials() << " -> " << r.out << "/trials.csv, summary.json";
  if (out.plot.rendered) std::cout << ", plot.svg, plot.png";
  std::cout << "\n";
  if (!out.plot.rendered && r.plots)
    std::cerr << "dtgcal: warning: no plot: " << out.plot.message << "\n";
  return 0;
}

int MergeStudy(StudyMergeOptions o) {
  app::StudyMergeRequest& r = o.request;
  r.plots = !o.no_plots;
  const study::PlotStatus plot = app::MergeStudies(r);
  std::cout << "merged " << r.dirs.size() << " shard(s) -> " << r.out << "\n";
  if (!plot.rendered && r.plots) std::cerr << "dtgcal: warning: no plot: " << plot.message << "\n";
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
  r->add_option("study", run->request.study, "study file (YAML, dtg-study/1)")->required();
  r->add_option("--out", run->request.out, "output directory (trials.csv, summary.json, plots)")
      ->required();
  r->add_option("--shard", run->shard,
                "K/N: run only the K-th of N equal blocks of trials (job arrays); merge with "
                "'dtgcal study merge'")
      ->default_val("1/1");
  r->add_option("--threads", run->request.threads, "worker threads (0: all cores)")->default_val(0);
  r->add_flag("--no-plots", run->no_plots, "do not render plots with gnuplot");
  r->add_flag("--no-sigmas", run->no_sigmas,
              "skip first-order sigmas of the seed's methods (faster; z2 not reported)");
  r->callback([run, action] { *action = [run] { return RunStudy(*run); }; });

  auto merge = std::make_shared<StudyMergeOptions>();
  CLI::App* m = study->add_subcommand("merge", "Merge the output directories of a study's shards");
  m->add_option("dirs", merge->request.dirs, "shard output directories")->required();
  m->add_option("--out", merge->request.out, "merged output directory")->required();
  m->add_flag("--no-plots", merge->no_plots, "do not render plots with gnuplot");
  m->callback([merge, action] { *action = [merge] { return MergeStudy(*merge); }; });
}

const CommandRegistration kRegistration("study", &RegisterStudy);

}  // namespace
}  // namespace dtg::cli
