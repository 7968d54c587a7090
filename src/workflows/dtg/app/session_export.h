// A stored session's measurements (dtg-measurements/1), exported with the site and lock
// repeatability recorded with the session.
#pragma once

#include <string>

#include "dtg/hw/archive/export.h"

namespace dtg::app {

struct SessionExportRequest {
  std::string archive;  // session archive (SQLite); must exist
  std::string session;  // session name
  int batches = 16;     // batches for the standard uncertainty of each mean (>= 2)
  double lock_repeatability_arcsec = -1.0;  // < 0: the value recorded with the session
};

// The session `name` of the open archive `archive_path`. Throws dtg::Error (bad input,
// "archive.no-session", listing the sessions there are) when there is none.
hw::SessionRecord RequireStoredSession(hw::Archive& archive, const std::string& archive_path,
                                       const std::string& name);

// Throws dtg::Error (bad input, "archive.no-session") for an unknown session, and as
// hw::ExportSession does.
hw::ExportResult ExportStoredSession(const SessionExportRequest& request);

// The text `export --csv` writes for `exported`, its comment naming the archive (as spelled in
// the request) and the session: what a certificate fingerprints (SHA-256).
std::string FormatExportedCsv(const hw::ExportResult& exported,
                              const SessionExportRequest& request);

// Writes `exported` to `csv_file` atomically, its comment naming the archive and session.
void WriteExportedCsv(const std::string& csv_file, const hw::ExportResult& exported,
                      const SessionExportRequest& request);

}  // namespace dtg::app
