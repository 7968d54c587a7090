// The `study run` and `study merge` workflows: a sensitivity study (dtg-study/1) run whole or as
// one shard of its trials, its trials, summary and plots (dtg/study/study_output.h) written into
// an output directory; the shards' directories merged into one. The CLI fills the requests from
// its options, Python from its keyword arguments (the field names are the keywords).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dtg/request_checks.h"
#include "dtg/study/study_output.h"
#include "dtg/study/study_runner.h"
#include "dtg/study/study_spec.h"

namespace dtg::app {

// The number of shards a study may be split into.
inline constexpr Range kShardCountRange{1.0, 100000.0};

struct StudyRunRequest {
  std::string study;  // the study file, dtg-study/1
  // The output directory (trials.csv, summary.json, shard.json, plots); empty: nothing written.
  std::string out;
  // Run the shard_k-th of shard_n equal blocks of trials (1 <= shard_k <= shard_n,
  // kShardCountRange); merge the shards' directories with MergeStudies.
  int shard_k = 1, shard_n = 1;
  int threads = 0;     // worker threads, 0: every core (study::kStudyThreadsRange)
  bool sigmas = true;  // first-order sigmas of the seed's methods (z2 needs them)
  bool plots = true;   // render the plots with gnuplot (into `out`)
  // Called once the study is read, before its trials run (its name, the shard's trial count),
  // then from worker threads with the number of trials finished so far.
  std::function<void(const std::string& name, long trials)> started;
  std::function<void(long done)> progress;

  // Throws dtg::Error (bad input, request.<field>). RunStudy calls it first.
  void Validate() const;
};

struct StudyRunOutcome {
  study::StudySpec spec;
  long first = 0, last = 0;  // the trials run: [first, last) of spec.TotalTrials()
  std::string csv;           // trials.csv: header and rows
  std::string summary;       // dtg-study-summary/1 of the rows, pretty JSON
  study::PlotStatus plot;    // with out and plots: whether gnuplot rendered them, else why not
};

// Throws dtg::Error: bad input (the request, the study file, an output that is an input).
StudyRunOutcome RunStudy(const StudyRunRequest& request);

struct StudyMergeRequest {
  std::vector<std::string> dirs;  // the shards' output directories
  std::string out;                // the merged output directory
  bool plots = true;

  // Throws dtg::Error (bad input, request.<field>). MergeStudies calls it first.
  void Validate() const;
};

// Throws dtg::Error: bad input (the request; study.merge: shards of different studies, trials
// missing or twice). Returns the plot status.
study::PlotStatus MergeStudies(const StudyMergeRequest& request);

}  // namespace dtg::app
