#include "dtg/hw/archive/archive_copy.h"

#include <cstring>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/pg_db.h"
#include "dtg/output_target.h"

namespace dtg::hw {

namespace {

// A column's kind: how it is read and bound. Any column may be NULL (copied as NULL).
enum class Kind { kInt, kReal, kText, kBlob };

struct Column {
  const char* name;
  Kind kind;
};

struct Table {
  const char* name;
  const char* key;  // the primary key (ORDER BY, messages)
  std::vector<Column> columns;
};

constexpr Kind I = Kind::kInt, R = Kind::kReal, T = Kind::kText, B = Kind::kBlob;

// The schema's columns (archive.cc, archive_certificates.cc, pg_schema.h), parents first.
const std::vector<Table>& Tables() {
  static const std::vector<Table> tables = {
      {"stands", "id", {{"id", I}, {"serial", T}, {"first_seen_utc", T}}},
      {"gyros", "id", {{"id", I}, {"serial", T}, {"first_seen_utc", T}}},
      {"sessions",
       "id",
       {{"id", I},
        {"name", T},
        {"stand_id", I},
        {"gyro_id", I},
        {"plan_yaml", T},
        {"plan_name", T},
        {"site_json", T},
        {"operator", T},
        {"software_version", T},
        {"backend", T},
        {"backend_options_json", T},
        {"state", T},
        {"created_utc", T},
        {"planned_duration_s", R},
        {"actual_duration_s", R}}},
      {"positions",
       "id",
       {{"id", I},
        {"session_id", I},
        {"seq", I},
        {"start_id", T},
        {"label", T},
        {"theta_deg", R},
        {"phi_deg", R},
        {"base_azimuth_deg", R},
        {"dwell_s", R},
        {"settle_s", R},
        {"planned_samples", I}}},
      {"turn_ons",
       "id",
       {{"id", I}, {"session_id", I}, {"start_id", T}, {"name", T}, {"created_utc", T}}},
      {"measurements",
       "id",
       {{"id", I},
        {"position_id", I},
        {"turn_on_id", I},
        {"state", T},
        {"started_utc", T},
        {"ended_utc", T}}},
      {"sample_chunks",
       "id",
       {{"id", I}, {"measurement_id", I}, {"first_seq", I}, {"count", I}, {"data", B}}},
      {"events",
       "id",
       {{"id", I}, {"session_id", I}, {"time_utc", T}, {"kind", T}, {"message", T}}},
      {"results",
       "id",
       {{"id", I}, {"session_id", I}, {"created_utc", T}, {"method", T}, {"json", T}}},
      {"session_owners",
       "session_id",
       {{"session_id", I},
        {"pid", I},
        {"boot_id", T},
        {"host", T},
        {"start_ticks", I},
        {"claimed_utc", T}}},
      {"stand_passports",
       "id",
       {{"id", I},
        {"stand_id", I},
        {"version", I},
        {"created_utc", T},
        {"model", T},
        {"sources_json", T},
        {"json", T}}},
      {"labs", "id", {{"id", I}, {"version", I}, {"created_utc", T}, {"name", T}, {"yaml", T}}},
      {"certificate_numbers",
       "id",
       {{"id", I},
        {"number", T},
        {"prefix", T},
        {"sequence", I},
        {"result_id", I},
        {"lab_version", I},
        {"created_utc", T}}},
      {"approvals",
       "id",
       {{"id", I},
        {"number", T},
        {"base_number", T},
        {"version", I},
        {"result_id", I},
        {"signatory", T},
        {"public_key", T},
        {"signed_utc", T},
        {"amends", T},
        {"reason", T},
        {"manifest", T},
        {"signature", T},
        {"html", B},
        {"json", B},
        {"dcc", B},
        {"pdf", B}}},
      {"equipment",
       "id",
       {{"id", I},
        {"kind", T},
        {"serial", T},
        {"version", I},
        {"model", T},
        {"owner", T},
        {"interval_months", I},
        {"description", T},
        {"certificate", T},
        {"issuer", T},
        {"due", T},
        {"changed_utc", T},
        {"changed_by", T}}},
      {"audit",
       "id",
       {{"id", I},
        {"time_utc", T},
        {"db_user", T},
        {"os_user", T},
        {"host", T},
        {"action", T},
        {"session_id", I},
        {"ref_id", I},
        {"detail", T}}},
  };
  return tables;
}

std::string ColumnList(const Table& t) {
  std::string out;
  for (const Column& c : t.columns) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

std::string SelectAll(const Table& t) {
  return "SELECT " + ColumnList(t) + " FROM " + t.name + " ORDER BY " + t.key;
}

std::int64_t RowCount(SqlDb& db, const std::string& table) {
  Statement q(db, "SELECT count(*) FROM " + table);
  q.Step();
  return q.Int(0);
}

bool SameCell(const Statement& a, const Statement& b, int i, Kind kind) {
  if (a.IsNull(i) || b.IsNull(i)) return a.IsNull(i) == b.IsNull(i);
  switch (kind) {
    case Kind::kInt:
      return a.Int(i) == b.Int(i);
    case Kind::kReal: {
      const double x = a.Real(i), y = b.Real(i);
      return std::memcmp(&x, &y, sizeof x) == 0;
    }
    case Kind::kText:
      return a.Text(i) == b.Text(i);
    case Kind::kBlob:
      return a.Blob(i) == b.Blob(i);
  }
  return false;
}

}  // namespace

const std::vector<std::string>& ArchiveTables() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Table& t : Tables()) out.push_back(t.name);
    return out;
  }();
  return names;
}

void RefuseSameArchive(const std::string& source, const std::string& destination) {
  const bool server = IsServerLocation(source);
  if (server != IsServerLocation(destination)) return;
  const bool same = server ? PgDatabaseIdentity(source) == PgDatabaseIdentity(destination)
                           : source == destination ||
                                 ResolveOutput(source).SameFileAs(ResolveOutput(destination));
  if (!same) return;
  const std::string a = server ? RedactedUri(source) : source;
  const std::string b = server ? RedactedUri(destination) : destination;
  ThrowBadInput("archive.copy-same",
                a + (a == b ? "" : " and " + b) + (server ? " name" : " are") +
                    " the same archive" +
                    (server ? " (database " + PgDatabaseIdentity(source) + ")" : std::string()) +
                    ": a copy goes into another archive, new or empty; nothing was opened");
}

std::vector<TableRows> CopyArchive(const std::string& source, const std::string& destination) {
  RefuseSameArchive(source, destination);
  Archive from(source, OpenMode::kReadOnly);
  SqlDb& src = from.db();
  ReadSnapshot snapshot(src);  // one state of the source, whoever writes it meanwhile
  Archive to(destination, OpenMode::kCreate);
  SqlDb& dst = to.db();
  std::vector<TableRows> copied;
  Transaction tx(dst);
  for (const Table& t : Tables()) {
    if (dst.HasTable(t.name) && RowCount(dst, t.name) > 0)
      ThrowBadInput("archive.copy-not-empty",
                    dst.path() + ": the destination archive is not empty (table " + t.name +
                        " has rows); a copy goes into a new or empty archive only, so that the "
                        "ids its results and certificates refer to stay the source's");
  }
  for (const Table& t : Tables()) {
    TableRows rows{t.name, 0};
    if (!src.HasTable(t.name)) {  // an older archive that never had it
      copied.push_back(rows);
      continue;
    }
    Statement read(src, SelectAll(t));
    std::string placeholders;
    for (std::size_t i = 0; i < t.columns.size(); ++i)
      placeholders += (i ? ", ?" : "?") + std::to_string(i + 1);
    Statement write(dst, std::string("INSERT INTO ") + t.name + " (" + ColumnList(t) +
                             ") VALUES (" + placeholders + ")");
    while (read.Step()) {
      for (std::size_t i = 0; i < t.columns.size(); ++i) {
        const int c = static_cast<int>(i);
        if (read.IsNull(c)) {
          write.BindNull(c + 1);
          continue;
        }
        switch (t.columns[i].kind) {
          case Kind::kInt:
            write.Bind(c + 1, read.Int(c));
            break;
          case Kind::kReal:
            write.Bind(c + 1, read.Real(c));
            break;
          case Kind::kText:
            write.Bind(c + 1, read.Text(c));
            break;
          case Kind::kBlob: {
            const std::vector<unsigned char> bytes = read.Blob(c);
            write.BindBlob(c + 1, bytes.data(), bytes.size());
            break;
          }
        }
      }
      write.Run();
      ++rows.rows;
    }
    // PostgreSQL's identity columns do not see ids given explicitly: start them after the copy.
    if (dst.backend() == SqlBackend::kPostgres && std::string(t.key) == "id")
      Statement(dst, std::string("SELECT setval(pg_get_serial_sequence('") + t.name +
                         "', 'id'), (SELECT coalesce(max(id), 0) + 1 FROM " + t.name + "), false)")
          .Run();
    copied.push_back(rows);
  }
  tx.Commit();
  return copied;
}

std::vector<TableRows> CompareArchiveRows(const std::string& a_location,
                                          const std::string& b_location) {
  Archive a(a_location, OpenMode::kReadOnly);
  Archive b(b_location, OpenMode::kReadOnly);
  ReadSnapshot snapshot_a(a.db());
  ReadSnapshot snapshot_b(b.db());
  std::vector<TableRows> compared;
  for (const Table& t : Tables()) {
    TableRows rows{t.name, 0};
    const bool in_a = a.db().HasTable(t.name), in_b = b.db().HasTable(t.name);
    const std::int64_t na = in_a ? RowCount(a.db(), t.name) : 0;
    const std::int64_t nb = in_b ? RowCount(b.db(), t.name) : 0;
    if (na != nb)
      ThrowBadInput("archive.copy-differs", std::string("table ") + t.name + ": " +
                                                std::to_string(na) + " rows in " + a_location +
                                                ", " + std::to_string(nb) + " in " + b_location);
    if (na == 0) {
      compared.push_back(rows);
      continue;
    }
    Statement qa(a.db(), SelectAll(t));
    Statement qb(b.db(), SelectAll(t));
    while (qa.Step()) {
      qb.Step();
      for (std::size_t i = 0; i < t.columns.size(); ++i)
        if (!SameCell(qa, qb, static_cast<int>(i), t.columns[i].kind))
          ThrowBadInput("archive.copy-differs", std::string("table ") + t.name + ", " + t.key +
                                                    " " + std::to_string(qa.Int(0)) + ": column " +
                                                    t.columns[i].name +
                                                    " differs between the two archives");
      ++rows.rows;
    }
    compared.push_back(rows);
  }
  return compared;
}

}  // namespace dtg::hw
