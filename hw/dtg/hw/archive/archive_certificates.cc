// The archive's part of the certificates (archive.h): the lab file's versions and the certificate
// numbers issued. Both tables are append-only (triggers), as the results are: a number once
// issued names one result forever, and the lab a certificate was issued under stays readable.
#include <fmt/format.h>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"

namespace dtg::hw {

// Additive to schema version 1 (older binaries never read them), so created by any writer.
// UNIQUE (prefix, sequence) and UNIQUE number: two writers can never issue one number twice.
const char* const kCertificateTables = R"sql(
CREATE TABLE IF NOT EXISTS labs (id INTEGER PRIMARY KEY, version INTEGER NOT NULL UNIQUE,
  created_utc TEXT NOT NULL, name TEXT NOT NULL, yaml TEXT NOT NULL);
CREATE TRIGGER IF NOT EXISTS labs_append_only_update BEFORE UPDATE ON labs
  BEGIN SELECT RAISE(ABORT, 'lab files are append-only'); END;
CREATE TRIGGER IF NOT EXISTS labs_append_only_delete BEFORE DELETE ON labs
  BEGIN SELECT RAISE(ABORT, 'lab files are append-only'); END;
CREATE TABLE IF NOT EXISTS certificate_numbers (id INTEGER PRIMARY KEY,
  number TEXT NOT NULL UNIQUE, prefix TEXT NOT NULL, sequence INTEGER NOT NULL,
  result_id INTEGER NOT NULL REFERENCES results(id), lab_version INTEGER NOT NULL,
  created_utc TEXT NOT NULL, UNIQUE (prefix, sequence));
CREATE TRIGGER IF NOT EXISTS certificate_numbers_append_only_update
  BEFORE UPDATE ON certificate_numbers
  BEGIN SELECT RAISE(ABORT, 'certificate numbers are append-only'); END;
CREATE TRIGGER IF NOT EXISTS certificate_numbers_append_only_delete
  BEFORE DELETE ON certificate_numbers
  BEGIN SELECT RAISE(ABORT, 'certificate numbers are append-only'); END;
)sql";

int Archive::KeepLab(const std::string& name, const std::string& yaml) {
  SqliteTransaction tx(db_);  // BEGIN IMMEDIATE: two writers never take one version number
  SqliteStatement last(db_, "SELECT version, yaml FROM labs ORDER BY version DESC LIMIT 1");
  int version = 0;
  if (last.Step()) {
    version = static_cast<int>(last.Int(0));
    if (last.Text(1) == yaml) return version;  // the same file again: nothing new to keep
  }
  last.Reset();
  SqliteStatement(db_,
                  "INSERT INTO labs (version, created_utc, name, yaml) VALUES (?1, ?2, ?3, ?4)")
      .Bind(1, static_cast<std::int64_t>(version) + 1)
      .Bind(2, UtcNow())
      .Bind(3, name)
      .Bind(4, yaml)
      .Run();
  tx.Commit();
  return version + 1;
}

std::vector<LabRecord> Archive::Labs() {
  std::vector<LabRecord> out;
  if (!has_lab_tables_) return out;
  SqliteStatement q(db_, "SELECT version, created_utc, name, yaml FROM labs ORDER BY version");
  while (q.Step()) out.push_back({static_cast<int>(q.Int(0)), q.Text(1), q.Text(2), q.Text(3)});
  return out;
}

std::optional<LabRecord> Archive::CurrentLab() {
  std::vector<LabRecord> all = Labs();
  if (all.empty()) return std::nullopt;
  return all.back();
}

CertificateNumberRecord Archive::IssueCertificateNumber(const std::string& prefix, int digits,
                                                        std::int64_t result_id, int lab_version) {
  SqliteTransaction tx(db_);  // BEGIN IMMEDIATE: the next sequence is read and taken at once
  SqliteStatement known(db_,
                        "SELECT number, sequence, lab_version, created_utc FROM "
                        "certificate_numbers WHERE result_id = ?1 AND prefix = ?2 ORDER BY id "
                        "LIMIT 1");
  known.Bind(1, result_id).Bind(2, prefix);
  if (known.Step())
    return {known.Text(0), prefix, known.Int(1), result_id, static_cast<int>(known.Int(2)),
            known.Text(3)};
  known.Reset();
  SqliteStatement last(
      db_, "SELECT coalesce(max(sequence), 0) FROM certificate_numbers WHERE prefix = ?1");
  last.Bind(1, prefix);
  last.Step();
  CertificateNumberRecord r;
  r.prefix = prefix;
  r.sequence = last.Int(0) + 1;
  last.Reset();
  r.number = fmt::format("{}{:0{}d}", prefix, r.sequence, digits);
  r.result_id = result_id;
  r.lab_version = lab_version;
  r.created_utc = UtcNow();
  SqliteStatement(db_,
                  "INSERT INTO certificate_numbers (number, prefix, sequence, result_id, "
                  "lab_version, created_utc) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
      .Bind(1, r.number)
      .Bind(2, prefix)
      .Bind(3, r.sequence)
      .Bind(4, result_id)
      .Bind(5, static_cast<std::int64_t>(lab_version))
      .Bind(6, r.created_utc)
      .Run();
  tx.Commit();
  return r;
}

std::vector<CertificateNumberRecord> Archive::CertificateNumbers() {
  std::vector<CertificateNumberRecord> out;
  if (!has_lab_tables_) return out;
  SqliteStatement q(db_,
                    "SELECT number, prefix, sequence, result_id, lab_version, created_utc FROM "
                    "certificate_numbers ORDER BY id");
  while (q.Step())
    out.push_back(
        {q.Text(0), q.Text(1), q.Int(2), q.Int(3), static_cast<int>(q.Int(4)), q.Text(5)});
  return out;
}

}  // namespace dtg::hw
