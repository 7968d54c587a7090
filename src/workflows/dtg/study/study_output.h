// What a study writes to its output directory:
//   trials.csv    one row per (trial, method): the grid values, status, error and sigma of
//                 every scored parameter (tidy: one observation per row)
//   summary.json  `dtg-study-summary/1`: per grid point and method, n, failure rate, mean
//                 iterations and per parameter bias, scatter (std), rms, mean sigma and
//                 z2 = mean((error/sigma)^2)
//   shard.json    which trials this directory holds ({study hash, first, last, total})
//   plot.svg, plot.png (and plot.dat, plot.gp)  the study's figure, rendered by gnuplot
// The summary is always computed from the text of trials.csv, so a merge of shards gives the
// same bytes as a single run.
#pragma once

#include <string>
#include <vector>

#include "dtg/study/study_runner.h"

namespace dtg::study {

// FNV-1a 64 of the study file, plan and gyro texts, hex: identifies one study across shards.
std::string StudyHash(const StudySpec& spec);

std::string TrialsCsvHeader(const StudySpec& spec);
std::string FormatTrialsCsvRows(const StudySpec& spec, const std::vector<TrialRow>& rows);

// Summary of the CSV text (header + rows) as pretty JSON.
std::string SummarizeTrialsCsv(const StudySpec& spec, const std::string& csv_text);

struct PlotStatus {
  bool rendered = false;
  std::string message;  // why not, when not
};

// Writes every file of the output directory (creating it), each atomically.
PlotStatus WriteStudyOutput(const std::string& dir, const StudySpec& spec, long first, long last,
                            const std::string& csv_text, bool plots);

// Merges shard directories of one study into `out_dir`; checks that they belong to the same
// study (hash) and cover every trial exactly once. Returns the plot status.
PlotStatus MergeStudyOutputs(const std::vector<std::string>& dirs, const std::string& out_dir,
                             bool plots);

}  // namespace dtg::study
