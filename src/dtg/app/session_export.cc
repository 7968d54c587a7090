#include "dtg/app/session_export.h"

#include <optional>

#include "dtg/app/session_site.h"
#include "dtg/error.h"
#include "dtg/measurements.h"

namespace dtg::app {

hw::ExportResult ExportStoredSession(const SessionExportRequest& r) {
  hw::Archive archive(r.archive, hw::OpenMode::kReadOnly);
  const std::optional<hw::SessionRecord> session = archive.FindSession(r.session);
  if (!session) {
    std::string names;
    for (const hw::SessionRecord& s : archive.Sessions())
      names += (names.empty() ? "" : ", ") + s.name;
    ThrowBadInput(
        "archive.no-session",
        r.archive + ": no session '" + r.session + "' (" +
            (names.empty() ? std::string("the archive has no sessions") : "sessions: " + names) +
            ")");
  }
  return hw::ExportSession(archive, *session,
                           SessionExportOptions(*session, r.batches, r.lock_repeatability_arcsec));
}

void WriteExportedCsv(const std::string& csv_file, const hw::ExportResult& e,
                      const SessionExportRequest& r) {
  WriteMeasurementsCsv(csv_file, e.set,
                       "dtg-measurements/1 exported from " + r.archive + ", session " + r.session +
                           "\n" + e.sigma_note);
}

}  // namespace dtg::app
