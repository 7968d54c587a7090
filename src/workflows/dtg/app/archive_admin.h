// The archive as a whole, for its administrator and its auditor: `dtgcal archive init` (the
// archive created, and on PostgreSQL the lab's roles granted: hw/archive/pg_roles.h) and
// `dtgcal audit` (the audit trail: who did what when, hw/archive/archive.h AuditRecord).
#pragma once

#include <string>
#include <vector>

#include "dtg/hw/archive/archive.h"

namespace dtg::app {

struct ArchiveInitRequest {
  std::string archive;  // a SQLite file or a postgresql:// URI
  bool roles = true;    // PostgreSQL: create the roles and grant them (needs CREATEROLE)
  void Validate() const;
};

struct ArchiveInitOutcome {
  bool created = false;        // the tables were made now (else they were there)
  bool roles_granted = false;  // dtg_viewer, dtg_operator, dtg_signatory, dtg_admin
};

ArchiveInitOutcome InitArchive(const ArchiveInitRequest& request);

struct AuditListRequest {
  std::string archive;
  std::string session;  // only this session's entries (empty: all)
  void Validate() const;
};

std::vector<hw::AuditRecord> ListAudit(const AuditListRequest& request);

}  // namespace dtg::app
