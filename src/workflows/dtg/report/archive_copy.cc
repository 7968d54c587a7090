#include "dtg/report/archive_copy.h"

#include <optional>

#include "dtg/app/output_paths.h"
#include "dtg/app/session_export.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/report/sha256.h"

namespace dtg::report {

namespace {

// The export's text of one session, as `dtgcal export A --session S --csv F` writes it; both
// sides are formatted with the source's name in the header line, so that the text compared is
// the data's. nullopt when the session has no complete position (export.empty).
std::optional<std::string> ExportText(const std::string& archive, const std::string& session,
                                      const std::string& header_name) {
  app::SessionExportRequest r;
  r.archive = archive;
  r.session = session;
  try {
    const hw::ExportResult e = app::ExportStoredSession(r);
    r.archive = header_name;
    return app::FormatExportedCsv(e, r);
  } catch (const dtg::Error& e) {
    if (e.id() == "export.empty") return std::nullopt;
    throw;
  }
}

[[noreturn]] void Differs(const std::string& what) {
  ThrowBadInput("archive.copy-differs", what + " differs between the source and the copy");
}

}  // namespace

void ArchiveCopyRequest::Validate() const {
  app::RequireField("source", !source.empty());
  app::RequireField("destination", !destination.empty());
  hw::RefuseSameArchive(source, destination);
}

ArchiveCopyOutcome CopyArchive(const ArchiveCopyRequest& request) {
  request.Validate();
  ArchiveCopyOutcome out;
  out.copied = hw::CopyArchive(request.source, request.destination);
  out.compared = hw::CompareArchiveRows(request.source, request.destination);
  std::int64_t rows = 0;
  for (const hw::TableRows& t : out.compared) rows += t.rows;
  out.verified.push_back("every row of " + std::to_string(out.compared.size()) +
                         " tables equal, column by column (" + std::to_string(rows) + " rows)");

  hw::Archive source(request.source, hw::OpenMode::kReadOnly);
  hw::Archive copy(request.destination, hw::OpenMode::kReadOnly);
  for (const hw::SessionRecord& s : source.Sessions()) {
    const std::optional<std::string> a = ExportText(request.source, s.name, request.source);
    const std::optional<std::string> b = ExportText(request.destination, s.name, request.source);
    if (a.has_value() != b.has_value() || (a && *a != *b))
      Differs("the export of session " + s.name);
    out.verified.push_back(a ? "export of session " + s.name + ": SHA-256 " + Sha256Hex(*a) +
                                   " on both sides"
                             : "session " + s.name + ": no complete position on either side");
  }
  const std::vector<hw::ApprovalRecord> approvals = source.Approvals();
  const std::vector<hw::ApprovalRecord> copied = copy.Approvals();
  if (approvals.size() != copied.size()) Differs("the number of approved certificates");
  for (std::size_t i = 0; i < approvals.size(); ++i) {
    const hw::ApprovalRecord& a = approvals[i];
    const hw::ApprovalRecord& b = copied[i];
    std::string line = "approval " + a.number + " (version " + std::to_string(a.version) + "):";
    const std::vector<std::pair<std::string, std::pair<const std::string*, const std::string*>>>
        files = {{"html", {&a.html, &b.html}},
                 {"json", {&a.json, &b.json}},
                 {"dcc", {&a.dcc, &b.dcc}},
                 {"pdf", {&a.pdf, &b.pdf}}};
    for (const auto& [name, pair] : files) {
      if (name == "pdf" && pair.first->empty() && pair.second->empty()) continue;
      const std::string ha = Sha256Hex(*pair.first), hb = Sha256Hex(*pair.second);
      if (ha != hb) Differs("approval " + a.number + "'s " + name);
      line += " " + name + " " + ha.substr(0, 16) + "...";
    }
    if (a.manifest != b.manifest || a.signature != b.signature)
      Differs("approval " + a.number + "'s signed manifest");
    out.verified.push_back(line + " equal, and the signed manifest");
  }
  return out;
}

}  // namespace dtg::report
