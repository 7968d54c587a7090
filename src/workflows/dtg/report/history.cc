#include "dtg/report/history.h"

#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/output_set.h"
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
  // Both outputs are one set: a failing plot, or a signal, leaves no JSON either.
  OutputSet files;
  if (!r.json.empty()) files.Add(r.json, out.json.dump(2) + "\n");
  if (!r.plot.empty()) files.Add(r.plot, HistorySvg(out.json, "history of gyro " + r.gyro));
  files.Commit();
  return out;
}

}  // namespace dtg::report
