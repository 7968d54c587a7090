#include "dtg/app/session_export.h"

#include <optional>

#include "dtg/app/session_site.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/measurements.h"

namespace dtg::app {

hw::SessionRecord RequireStoredSession(hw::Archive& archive, const std::string& archive_path,
                                       const std::string& name) {
  const std::optional<hw::SessionRecord> session = archive.FindSession(name);
  if (session) return *session;
  std::string names;
  for (const hw::SessionRecord& s : archive.Sessions())
    names += (names.empty() ? "" : ", ") + s.name;
  ThrowBadInput(
      "archive.no-session",
      archive_path + ": no session '" + name + "' (" +
          (names.empty() ? std::string("the archive has no sessions") : "sessions: " + names) +
          ")");
}

hw::ExportResult ExportStoredSession(const SessionExportRequest& r) {
  hw::Archive archive(r.archive, hw::OpenMode::kReadOnly);
  const hw::SessionRecord session = RequireStoredSession(archive, r.archive, r.session);
  return hw::ExportSession(archive, session,
                           SessionExportOptions(session, r.batches, r.lock_repeatability_arcsec));
}

std::string FormatExportedCsv(const hw::ExportResult& e, const SessionExportRequest& r) {
  return FormatMeasurementsCsv(e.set, "dtg-measurements/1 exported from " + r.archive +
                                          ", session " + r.session + "\n" + e.sigma_note);
}

void WriteExportedCsv(const std::string& csv_file, const hw::ExportResult& e,
                      const SessionExportRequest& r) {
  WriteFileAtomically(csv_file, FormatExportedCsv(e, r));
}

}  // namespace dtg::app
