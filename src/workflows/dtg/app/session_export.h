// The `export` workflow: a stored session's measurements (dtg-measurements/1), exported with the
// site and lock repeatability recorded with the session, and/or its raw samples. The CLI fills a
// SessionExportRequest from its options, Python from its keywords (the field names).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/hw/archive/export.h"

namespace dtg::app {

// Request fields (dtg/error.h): archive, session, batches, lock_repeatability_arcsec, csv,
// samples.
struct SessionExportRequest {
  std::string archive;  // session archive (a SQLite file or a postgresql:// URI); must exist
  std::string session;  // session name
  int batches = 16;     // batches for the standard uncertainty of each mean (hw::kBatchesRange)
  // The stand's locking repeatability, arcsec (hw::kLockRepeatabilityRange_arcsec); not given:
  // the value recorded with the session.
  std::optional<double> lock_repeatability_arcsec;
  std::string csv;      // write the measurements here (empty: not written)
  std::string samples;  // write the raw samples here (start,position,t_s,Jx_mA,Jy_mA; empty: no)
  // Throws dtg::Error (bad input, request.<field>): archive and session given, no output is the
  // archive or the other output, batches and the lock repeatability in range. Export calls it.
  void Validate() const;
};

struct SessionExportOutcome {
  // The measurements (also when nothing is written); not made when only `samples` is asked.
  std::optional<hw::ExportResult> exported;
  std::vector<std::string> missing;  // planned positions without a complete measurement
};

// Validates, exports and writes the asked files, each formatted before the first is written.
// Throws dtg::Error: bad input (the request, "archive.no-session" for an unknown session),
// unanswerable (`export.empty`: no complete position), and as hw::ExportSession does.
SessionExportOutcome Export(const SessionExportRequest& request);

// The session `name` of the open archive `archive_path`. Throws dtg::Error (bad input,
// "archive.no-session", listing the sessions there are) when there is none.
hw::SessionRecord RequireStoredSession(hw::Archive& archive, const std::string& archive_path,
                                       const std::string& name);

// The export step alone (certificates fingerprint it): throws dtg::Error (bad input,
// "archive.no-session") for an unknown session, and as hw::ExportSession does.
hw::ExportResult ExportStoredSession(const SessionExportRequest& request);

// The text the `csv` output holds for `exported`, its comment naming the archive (as spelled in
// the request) and the session: what a certificate fingerprints (SHA-256).
std::string FormatExportedCsv(const hw::ExportResult& exported,
                              const SessionExportRequest& request);

// Writes `exported` to `csv_file` atomically, its comment naming the archive and session.
void WriteExportedCsv(const std::string& csv_file, const hw::ExportResult& exported,
                      const SessionExportRequest& request);

}  // namespace dtg::app
