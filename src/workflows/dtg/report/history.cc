#include "dtg/report/history.h"

#include <cstdio>

#include "dtg/app/output_paths.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/report/history_plot.h"

namespace dtg::report {

void HistoryRequest::Validate() const {
  app::RequireField("archive", !archive.empty());
  app::RequireField("gyro", !gyro.empty());
  app::CheckOutputPaths({{"archive", archive}}, {{"json", json}, {"plot", plot}});
}

HistoryOutcome History(const HistoryRequest& r) {
  r.Validate();
  HistoryOutcome out;
  out.history = ReadGyroHistory(r.archive, r.gyro);
  out.json = HistoryJson(out.history, r.gyro);
  // Every output is made before the first is written: a failing plot leaves no JSON either.
  std::string svg;
  if (!r.plot.empty()) svg = HistorySvg(out.json, "history of gyro " + r.gyro);
  if (!r.json.empty()) WriteFileAtomically(r.json, out.json.dump(2) + "\n");
  try {
    if (!r.plot.empty()) WriteFileAtomically(r.plot, svg);
  } catch (const Error&) {
    if (!r.json.empty()) std::remove(r.json.c_str());  // both or neither
    throw;
  }
  return out;
}

}  // namespace dtg::report
