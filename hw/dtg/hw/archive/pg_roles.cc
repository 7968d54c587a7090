#include "dtg/hw/archive/pg_roles.h"

#include "dtg/error.h"
#include "dtg/hw/archive/sql_db.h"

namespace dtg::hw {

std::string ArchiveRolesSql() {
  return R"sql(
DO $$
DECLARE r text;
BEGIN
  FOREACH r IN ARRAY ARRAY['dtg_viewer', 'dtg_operator', 'dtg_signatory', 'dtg_admin'] LOOP
    IF NOT EXISTS (SELECT 1 FROM pg_roles WHERE rolname = r) THEN
      EXECUTE format('CREATE ROLE %I NOLOGIN', r);
    END IF;
  END LOOP;
  EXECUTE format('GRANT CONNECT ON DATABASE %I TO dtg_viewer', current_database());
  EXECUTE format('GRANT USAGE ON SCHEMA %I TO dtg_viewer', current_schema());
  EXECUTE format('GRANT SELECT ON ALL TABLES IN SCHEMA %I TO dtg_viewer', current_schema());
  EXECUTE format('GRANT USAGE ON ALL SEQUENCES IN SCHEMA %I TO dtg_operator, dtg_signatory, '
                 'dtg_admin', current_schema());
END $$;
ALTER ROLE dtg_admin CREATEROLE;
GRANT dtg_viewer TO dtg_operator, dtg_signatory, dtg_admin;
GRANT INSERT ON stands, gyros, sessions, positions, turn_ons, measurements, sample_chunks,
  events, results, stand_passports, labs, certificate_numbers, session_owners TO dtg_operator;
GRANT UPDATE (state, actual_duration_s) ON sessions TO dtg_operator;
GRANT UPDATE (state, ended_utc) ON measurements TO dtg_operator;
GRANT UPDATE ON session_owners TO dtg_operator;
GRANT INSERT ON labs, certificate_numbers, approvals TO dtg_signatory;
GRANT INSERT, UPDATE ON stands, gyros TO dtg_admin;
GRANT INSERT (kind, serial, version, model, owner, interval_months, description, certificate,
  issuer, due, changed_utc) ON equipment TO dtg_admin;
GRANT INSERT (os_user, host, action, session_id, ref_id, detail) ON audit
  TO dtg_operator, dtg_signatory, dtg_admin;
)sql";
}

void GrantArchiveRoles(SqlDb& db) {
  if (db.backend() != SqlBackend::kPostgres)
    ThrowBadInput("archive.roles",
                  db.path() +
                      ": a SQLite file has no users or roles; who may write it is the "
                      "file's permissions (a lab's roles need a PostgreSQL archive)");
  Transaction tx(db);
  db.Exec(ArchiveRolesSql());
  tx.Commit();
}

}  // namespace dtg::hw
