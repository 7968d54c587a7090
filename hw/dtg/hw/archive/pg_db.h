// The archive on a PostgreSQL server, through libpq's C API: one connection per Archive.
// Statements are the archive's (`?N` parameters become `$N`); values travel as text except
// blobs (bytea, binary both ways), doubles as 17 significant digits and read back with
// extra_float_digits = 3, so that every double comes back bit for bit (the same export as
// SQLite's). Errors become the archive's dtg::Error ids by SQLSTATE class: a lock wait past
// lock_timeout or a serialisation failure is archive.busy (exit 4), a full disk
// archive.disk-full, an I/O or data-corruption report archive.io / archive.damaged, a missing
// privilege archive.permission (exit 2), an unreachable server archive.unreachable (exit 4,
// naming the host and database); anything else the database refused is archive.postgresql
// (exit 2) with the server's message.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dtg/hw/archive/sql_db.h"

struct pg_conn;
struct pg_result;

namespace dtg::hw {

class PgDb;

class PgStatement : public SqlStatement {
 public:
  PgStatement(PgDb& db, const std::string& sql);
  ~PgStatement() override;
  PgStatement(const PgStatement&) = delete;
  PgStatement& operator=(const PgStatement&) = delete;

  PgStatement& Bind(int index, std::int64_t value) override;
  PgStatement& Bind(int index, double value) override;
  PgStatement& Bind(int index, const std::string& value) override;
  PgStatement& BindBlob(int index, const void* data, std::size_t bytes) override;
  PgStatement& BindNull(int index) override;
  bool Step() override;
  void Run() override;
  void Reset() override;
  std::int64_t Int(int column) const override;
  double Real(int column) const override;
  std::string Text(int column) const override;
  std::vector<unsigned char> Blob(int column) const override;
  bool IsNull(int column) const override;

 private:
  struct Param {
    bool null = true;
    unsigned type = 0;  // the parameter's type oid (0: let the server infer it)
    int format = 0;     // 0 text, 1 binary (bytea)
    std::string value;
  };
  Param& At(int index);
  const char* Cell(int column) const;

  PgDb& db_;
  std::string sql_;  // with $N
  std::vector<Param> params_;
  pg_result* result_ = nullptr;
  int row_ = -1;  // the current row of result_
};

class PgDb : public SqlDb {
 public:
  // Connects (libpq URI: postgresql://user@host:port/db?sslmode=...). kReadOnly makes every
  // transaction of the connection READ ONLY. lock_timeout = the SQLite backend's busy timeout.
  PgDb(const std::string& uri, OpenMode mode);
  ~PgDb() override;
  PgDb(const PgDb&) = delete;
  PgDb& operator=(const PgDb&) = delete;

  SqlBackend backend() const override { return SqlBackend::kPostgres; }
  std::unique_ptr<SqlStatement> Prepare(const std::string& sql) override;
  void Exec(const std::string& sql) override;
  void BeginWrite() override;
  void BeginRead() override;
  void Commit() override;
  void Rollback() noexcept override;
  bool InTransaction() const override;
  int Changes() const override { return changes_; }
  bool HasTable(const std::string& name) override;
  std::int64_t TableCount() override;
  const std::string& path() const override { return location_; }
  bool read_only() const override { return mode_ == OpenMode::kReadOnly; }

  pg_conn* handle() { return conn_; }
  // Checks a result: returns it when it succeeded, else clears it and throws the mapped error.
  pg_result* Checked(pg_result* result, const std::string& what);
  void set_changes(int n) { changes_ = n; }

 private:
  std::string location_;  // the URI without a password
  OpenMode mode_;
  pg_conn* conn_ = nullptr;
  int changes_ = 0;
};

// The URI with any password removed (user:secret@host -> user@host, password=... dropped).
std::string RedactedUri(const std::string& uri);

// The database a connection URI names, as "host port dbname": libpq's own parse of the URI (its
// query parameters included) with libpq's defaults for what it leaves out ($PGHOST else the
// default socket directory, $PGPORT else 5432, $PGDATABASE else the user), host names in lower case
// and socket directories without a trailing '/'. Two URIs with the same identity reach the same
// database (`?host=/tmp/x` and
// `@%2Ftmp%2Fx`, an explicit port 5432 or none). Throws dtg::Error (bad input, archive.open) for a
// URI libpq does not parse.
std::string PgDatabaseIdentity(const std::string& uri);

// The advisory-lock keys (pg_advisory_lock(int4, int4)) of the archive: the writers' lock and the
// sessions' owner locks (second key: the session id).
inline constexpr int kPgWriteLockKey = 0x64746701;
inline constexpr int kPgOwnerLockKey = 0x64746702;

}  // namespace dtg::hw
