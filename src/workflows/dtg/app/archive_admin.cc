#include "dtg/app/archive_admin.h"

#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/hw/archive/pg_roles.h"

namespace dtg::app {

void ArchiveInitRequest::Validate() const { RequireField("archive", !archive.empty()); }

ArchiveInitOutcome InitArchive(const ArchiveInitRequest& request) {
  request.Validate();
  ArchiveInitOutcome out;
  bool existed = false;
  try {
    hw::Archive probe(request.archive, hw::OpenMode::kReadOnly);
    existed = true;
  } catch (const dtg::Error&) {
    existed = false;  // missing, empty, or not ours: the create below says which
  }
  hw::Archive archive(request.archive, hw::OpenMode::kCreate);
  out.created = !existed;
  if (request.roles && archive.on_server()) {
    hw::GrantArchiveRoles(archive.db());
    out.roles_granted = true;
  }
  return out;
}

void AuditListRequest::Validate() const { RequireField("archive", !archive.empty()); }

std::vector<hw::AuditRecord> ListAudit(const AuditListRequest& request) {
  request.Validate();
  hw::Archive archive(request.archive, hw::OpenMode::kReadOnly);
  hw::ReadSnapshot snapshot(archive.db());
  if (!request.session.empty() && !archive.FindSession(request.session))
    ThrowBadInput("archive.no-session", request.archive + ": no session '" + request.session + "'");
  std::vector<hw::AuditRecord> out;
  for (hw::AuditRecord& r : archive.AuditTrail())
    if (request.session.empty() || r.session == request.session) out.push_back(std::move(r));
  return out;
}

}  // namespace dtg::app
