#include "dtg/app/study.h"

#include <tuple>

#include "dtg/app/output_paths.h"
#include "dtg/error.h"

namespace dtg::app {

namespace {

// The files a study writes into `out`, and `out` itself, against its inputs.
void CheckStudyOutputs(const std::vector<NamedPath>& inputs, const std::string& out_dir) {
  if (out_dir.empty()) return;
  RefuseStandardOutput("out", out_dir, "a directory");
  std::vector<NamedPath> outputs = {{"out", out_dir, true}};
  for (const char* name :
       {"trials.csv", "summary.json", "shard.json", "plot.svg", "plot.png", "plot.gp", "plot.dat"})
    outputs.push_back({"out", out_dir + "/" + name, true});
  CheckOutputPaths(inputs, outputs);
}

}  // namespace

void StudyRunRequest::Validate() const {
  if (study.empty())
    ThrowBadField("request.study", "give the study file (" + RequestField("study") + ")",
                  {"study", "", "", "", {}});
  CheckInRange("request.shard_n", "shard_n", shard_n, kShardCountRange, "");
  CheckInRange("request.shard_k", "shard_k", shard_k, {1.0, static_cast<double>(shard_n)}, "");
  study::RunOptions run;
  run.threads = threads;
  run.Validate();
  CheckStudyOutputs({{"study", study}}, out);
}

StudyRunOutcome RunStudy(const StudyRunRequest& r) {
  r.Validate();
  StudyRunOutcome out;
  out.spec = study::ReadStudySpec(r.study);
  const study::StudySpec& spec = out.spec;
  CheckStudyOutputs({{"study", r.study}, {"plan", spec.plan_path}, {"gyro", spec.gyro_path}},
                    r.out);
  std::tie(out.first, out.last) = study::ShardRange(spec.TotalTrials(), r.shard_k, r.shard_n);
  if (r.started) r.started(spec.name, out.last - out.first);
  study::RunOptions run;
  run.first_trial = out.first;
  run.last_trial = out.last;
  run.threads = r.threads;
  run.sigmas = r.sigmas;
  run.progress = r.progress;
  out.csv =
      study::TrialsCsvHeader(spec) + study::FormatTrialsCsvRows(spec, study::RunTrials(spec, run));
  out.summary = study::SummarizeTrialsCsv(spec, out.csv);
  if (!r.out.empty())
    out.plot = study::WriteStudyOutput(r.out, spec, out.first, out.last, out.csv, r.plots);
  return out;
}

void StudyMergeRequest::Validate() const {
  if (dirs.empty())
    ThrowBadField("request.dirs",
                  "give the shards' output directories (" + RequestField("dirs") + ")",
                  {"dirs", "", "", "", {}});
  if (out.empty())
    ThrowBadField("request.out", "give the merged output directory (" + RequestField("out") + ")",
                  {"out", "", "", "", {}});
  std::vector<NamedPath> inputs;
  for (const std::string& d : dirs) inputs.push_back({"dirs", d});
  CheckStudyOutputs(inputs, out);
}

study::PlotStatus MergeStudies(const StudyMergeRequest& r) {
  r.Validate();
  return study::MergeStudyOutputs(r.dirs, r.out, r.plots);
}

}  // namespace dtg::app
