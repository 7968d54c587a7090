// The archive's audit trail (archive.h: AuditRecord): who did what when, one append-only row per
// change that matters to a lab's accreditation (ISO/IEC 17025 7.11: every change recorded),
// written in the same transaction as the change, so that there is never one without the other.
// The time is the database's clock, not the stand's; on PostgreSQL the database user is the
// server's session_user (a column the roles may not write: pg_roles.h), so a client cannot
// claim to be somebody else. The OS user and host are the client's word, kept beside it.
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>

#include "dtg/hw/archive/archive.h"

namespace dtg::hw {

// SQLite: additive to schema version 1 (older binaries never read it), created by any writer.
const char* const kAuditTable = R"sql(
CREATE TABLE IF NOT EXISTS audit (id INTEGER PRIMARY KEY,
  time_utc TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  db_user TEXT NOT NULL DEFAULT '', os_user TEXT NOT NULL, host TEXT NOT NULL,
  action TEXT NOT NULL, session_id INTEGER REFERENCES sessions(id), ref_id INTEGER,
  detail TEXT NOT NULL);
CREATE TRIGGER IF NOT EXISTS audit_append_only_update BEFORE UPDATE ON audit
  BEGIN SELECT RAISE(ABORT, 'the audit trail is append-only'); END;
CREATE TRIGGER IF NOT EXISTS audit_append_only_delete BEFORE DELETE ON audit
  BEGIN SELECT RAISE(ABORT, 'the audit trail is append-only'); END;
)sql";

namespace {

std::string OsUser() {
  if (const passwd* pw = getpwuid(geteuid()); pw && pw->pw_name) return pw->pw_name;
  if (const char* user = std::getenv("USER"); user && *user) return user;
  return "uid " + std::to_string(geteuid());
}

}  // namespace

void Archive::Audit(const std::string& action, std::int64_t session_id, std::int64_t ref_id,
                    const std::string& detail) {
  if (!has_audit_table_) return;  // a read of an old file: nothing is written there anyway
  Statement insert(*db_,
                   "INSERT INTO audit (os_user, host, action, session_id, ref_id, detail) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  insert.Bind(1, OsUser()).Bind(2, CurrentProcess().host).Bind(3, action);
  if (session_id > 0)
    insert.Bind(4, session_id);
  else
    insert.BindNull(4);
  if (ref_id > 0)
    insert.Bind(5, ref_id);
  else
    insert.BindNull(5);
  insert.Bind(6, detail).Run();
}

std::vector<AuditRecord> Archive::AuditTrail() {
  std::vector<AuditRecord> out;
  if (!has_audit_table_) return out;
  Statement q(*db_,
              "SELECT a.id, a.time_utc, a.db_user, a.os_user, a.host, a.action, "
              "coalesce(s.name, ''), coalesce(a.ref_id, 0), a.detail FROM audit a "
              "LEFT JOIN sessions s ON s.id = a.session_id ORDER BY a.id");
  while (q.Step())
    out.push_back({q.Int(0), q.Text(1), q.Text(2), q.Text(3), q.Text(4), q.Text(5), q.Text(6),
                   q.Int(7), q.Text(8)});
  return out;
}

}  // namespace dtg::hw
