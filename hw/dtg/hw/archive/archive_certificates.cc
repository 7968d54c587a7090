// The archive's part of the certificates (archive.h): the lab file's versions, the certificate
// numbers issued and the approved certificates (their files, signed manifest and signature). The
// tables are append-only (triggers), as the results are: a number once issued names one result
// forever, the lab a certificate was issued under stays readable, and an approved certificate is
// never changed (an amendment is a new row, a new version).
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
CREATE TABLE IF NOT EXISTS approvals (id INTEGER PRIMARY KEY, number TEXT NOT NULL UNIQUE,
  base_number TEXT NOT NULL, version INTEGER NOT NULL,
  result_id INTEGER NOT NULL REFERENCES results(id), signatory TEXT NOT NULL,
  public_key TEXT NOT NULL, signed_utc TEXT NOT NULL, amends TEXT, reason TEXT,
  manifest TEXT NOT NULL, signature TEXT NOT NULL, html BLOB NOT NULL, json BLOB NOT NULL,
  dcc BLOB NOT NULL, pdf BLOB, UNIQUE (base_number, version));
CREATE TRIGGER IF NOT EXISTS approvals_append_only_update BEFORE UPDATE ON approvals
  BEGIN SELECT RAISE(ABORT, 'approved certificates are append-only'); END;
CREATE TRIGGER IF NOT EXISTS approvals_append_only_delete BEFORE DELETE ON approvals
  BEGIN SELECT RAISE(ABORT, 'approved certificates are append-only'); END;
)sql";

int Archive::KeepLab(const std::string& name, const std::string& yaml) {
  Transaction tx(*db_);  // BEGIN IMMEDIATE: two writers never take one version number
  Statement last(*db_, "SELECT version, yaml FROM labs ORDER BY version DESC LIMIT 1");
  int version = 0;
  if (last.Step()) {
    version = static_cast<int>(last.Int(0));
    if (last.Text(1) == yaml) return version;  // the same file again: nothing new to keep
  }
  last.Reset();
  Statement(*db_, "INSERT INTO labs (version, created_utc, name, yaml) VALUES (?1, ?2, ?3, ?4)")
      .Bind(1, static_cast<std::int64_t>(version) + 1)
      .Bind(2, UtcNow())
      .Bind(3, name)
      .Bind(4, yaml)
      .Run();
  Audit("lab.version", 0, 0, "version " + std::to_string(version + 1) + ": " + name);
  tx.Commit();
  return version + 1;
}

std::vector<LabRecord> Archive::Labs() {
  std::vector<LabRecord> out;
  if (!has_lab_tables_) return out;
  Statement q(*db_, "SELECT version, created_utc, name, yaml FROM labs ORDER BY version");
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
  Transaction tx(*db_);  // BEGIN IMMEDIATE: the next sequence is read and taken at once
  Statement known(*db_,
                  "SELECT number, sequence, lab_version, created_utc FROM "
                  "certificate_numbers WHERE result_id = ?1 AND prefix = ?2 ORDER BY id "
                  "LIMIT 1");
  known.Bind(1, result_id).Bind(2, prefix);
  if (known.Step())
    return {known.Text(0), prefix, known.Int(1), result_id, static_cast<int>(known.Int(2)),
            known.Text(3)};
  known.Reset();
  Statement last(*db_,
                 "SELECT coalesce(max(sequence), 0) FROM certificate_numbers WHERE prefix = ?1");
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
  Statement(*db_,
            "INSERT INTO certificate_numbers (number, prefix, sequence, result_id, "
            "lab_version, created_utc) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
      .Bind(1, r.number)
      .Bind(2, prefix)
      .Bind(3, r.sequence)
      .Bind(4, result_id)
      .Bind(5, static_cast<std::int64_t>(lab_version))
      .Bind(6, r.created_utc)
      .Run();
  Audit("certificate.number", 0, result_id, r.number + " for result " + std::to_string(result_id));
  tx.Commit();
  return r;
}

std::vector<CertificateNumberRecord> Archive::CertificateNumbers() {
  std::vector<CertificateNumberRecord> out;
  if (!has_lab_tables_) return out;
  Statement q(*db_,
              "SELECT number, prefix, sequence, result_id, lab_version, created_utc FROM "
              "certificate_numbers ORDER BY id");
  while (q.Step())
    out.push_back(
        {q.Text(0), q.Text(1), q.Int(2), q.Int(3), static_cast<int>(q.Int(4)), q.Text(5)});
  return out;
}

namespace {

std::string BlobText(const Statement& q, int column) {
  const std::vector<unsigned char> b = q.Blob(column);
  return std::string(b.begin(), b.end());
}

}  // namespace

void Archive::AppendApproval(const ApprovalRecord& r) {
  Transaction tx(*db_);
  Statement insert(*db_,
                   "INSERT INTO approvals (number, base_number, version, result_id, "
                   "signatory, public_key, signed_utc, amends, reason, manifest, signature, "
                   "html, json, dcc, pdf) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
                   "?11, ?12, ?13, ?14, ?15)");
  insert.Bind(1, r.number)
      .Bind(2, r.base_number)
      .Bind(3, static_cast<std::int64_t>(r.version))
      .Bind(4, r.result_id)
      .Bind(5, r.signatory)
      .Bind(6, r.public_key)
      .Bind(7, r.signed_utc);
  if (r.amends.empty())
    insert.BindNull(8).BindNull(9);
  else
    insert.Bind(8, r.amends).Bind(9, r.reason);
  insert.Bind(10, r.manifest)
      .Bind(11, r.signature)
      .BindBlob(12, r.html.data(), r.html.size())
      .BindBlob(13, r.json.data(), r.json.size())
      .BindBlob(14, r.dcc.data(), r.dcc.size());
  if (r.pdf.empty())
    insert.BindNull(15);
  else
    insert.BindBlob(15, r.pdf.data(), r.pdf.size());
  insert.Run();
  Audit(r.version > 1 ? "amendment" : "approval", 0, r.result_id,
        r.number + " (version " + std::to_string(r.version) + ") signed by " + r.signatory +
            (r.amends.empty() ? "" : ", replacing " + r.amends + ": " + r.reason));
  tx.Commit();
}

std::vector<ApprovalRecord> Archive::Approvals() {
  std::vector<ApprovalRecord> out;
  if (!db_->HasTable("approvals")) return out;  // an archive no approval was written to
  Statement q(*db_,
              "SELECT id, number, base_number, version, result_id, signatory, public_key, "
              "signed_utc, coalesce(amends, ''), coalesce(reason, ''), manifest, signature, "
              "html, json, dcc, pdf FROM approvals ORDER BY id");
  while (q.Step()) {
    ApprovalRecord r;
    r.id = q.Int(0);
    r.number = q.Text(1);
    r.base_number = q.Text(2);
    r.version = static_cast<int>(q.Int(3));
    r.result_id = q.Int(4);
    r.signatory = q.Text(5);
    r.public_key = q.Text(6);
    r.signed_utc = q.Text(7);
    r.amends = q.Text(8);
    r.reason = q.Text(9);
    r.manifest = q.Text(10);
    r.signature = q.Text(11);
    r.html = BlobText(q, 12);
    r.json = BlobText(q, 13);
    r.dcc = BlobText(q, 14);
    r.pdf = BlobText(q, 15);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace dtg::hw
