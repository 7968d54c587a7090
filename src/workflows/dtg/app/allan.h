// The `allan` workflow's entry (the request is dtg_allan's, dtg/allan/allan_run.h): the samples
// read (a raw-samples file, a session of an archive, or a series in memory), analysed, and the
// dtg-allan/1 document and the figure written. The CLI fills the request from its options and
// prints the table; Python fills it from its keywords and returns the document.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "dtg/allan/allan_run.h"

namespace dtg::app {

// What the analysis reports as it goes; every member may be empty.
struct AllanHooks {
  std::function<void(double fraction)> read;  // of a samples file's text read
  // Before the analysis: the samples it will analyse (both axes), to decide on a progress display.
  std::function<void(std::size_t samples)> analysis_begins;
  std::function<void(std::size_t done, std::size_t total)> series_done;  // after each series
};

struct AllanOutcome {
  allan::AllanRun run;
  // A session's planned positions without a complete measurement (left out of the analysis).
  std::vector<std::string> missing;
};

// Validates the request (and that no output is an input or another output), reads, analyses and
// writes `json` and the figure (each formatted before the first is written). Throws dtg::Error as
// AllanRequest::Validate, ReadSessionSamples (archive.*, export.empty), ReadSamplesInput,
// RunAllan and RenderAllanPlot do.
AllanOutcome Allan(const allan::AllanRequest& request, const AllanHooks& hooks = {});

}  // namespace dtg::app
