#include "dtg/app/session_export.h"

#include <optional>

#include "dtg/app/output_paths.h"
#include "dtg/app/session_pick.h"
#include "dtg/app/session_samples.h"
#include "dtg/app/session_site.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/measurements.h"
#include "dtg/output_set.h"
#include "dtg/request_checks.h"
#include "dtg/samples_csv_writer.h"

namespace dtg::app {

void SessionExportRequest::Validate() const {
  RequireField("archive", !archive.empty());
  RequireField("session", !session.empty());
  CheckOutputPaths({{"archive", archive}}, {{"csv", csv}, {"samples", samples}});
  hw::ExportOptions options;
  options.batches = batches;
  if (lock_repeatability_arcsec) options.lock_repeatability_arcsec = *lock_repeatability_arcsec;
  options.Validate();
}

SessionExportOutcome Export(const SessionExportRequest& request) {
  request.Validate();
  SessionExportRequest r = request;  // with the name `latest` stands for, for every message
  r.session = ResolveSessionName(r.archive, r.session);
  SessionExportOutcome out;
  // Both outputs are one set (dtg/output_set.h): renamed together once both are written, so that
  // a failure or a signal leaves neither.
  OutputSet files;
  if (!r.samples.empty()) {
    const SessionSamples s = ReadSessionSamples(r.archive, r.session);
    OutputWriter& samples = files.Open(r.samples);
    SamplesCsvWriter text(
        [&samples](std::string_view piece) { samples.Write(piece); },
        "raw samples exported from " + r.archive + ", session " + r.session +
            "\nstart = the turn-on each visit was measured in; t_s = device time, s");
    for (const SampleBlock& b : s.blocks) text.Block(b);
    text.Finish();
    out.missing = s.missing;
  }
  if (!r.csv.empty() || r.samples.empty()) {
    out.exported = ExportStoredSession(r);
    out.missing = out.exported->missing;
    if (!r.csv.empty()) files.Add(r.csv, FormatExportedCsv(*out.exported, r));
  }
  files.Commit();
  return out;
}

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
  // One snapshot for every read: a session written meanwhile is seen whole or not at all.
  hw::ReadSnapshot snapshot(archive.db());
  const hw::SessionRecord session = RequireStoredSession(archive, r.archive, r.session);
  return hw::ExportSession(
      archive, session,
      SessionExportOptions(session, r.batches, r.lock_repeatability_arcsec.value_or(-1.0)));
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
