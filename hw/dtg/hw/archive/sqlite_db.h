// A thin RAII layer over the SQLite C API: one connection, prepared statements, transactions.
// Errors become dtg::Error carrying SQLite's message and the file name: bad input (exit 2) with
// id "archive.not-sqlite" for a file that is not SQLite and "archive.sqlite" otherwise, so that a
// wrong or damaged archive gives a clear message; a full disk ("archive.disk-full") or an I/O
// error ("archive.io") is a hardware failure (exit 4): the input was fine.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dtg/hw/archive/sql_db.h"

struct sqlite3;
struct sqlite3_stmt;

namespace dtg::hw {

// The message of a damaged archive file (SQLite's corruption report, or a failed quick_check):
// `what` with what it means and the way back to the data that are still readable.
std::string DamagedArchiveMessage(const std::string& what);

class SqliteDb;

class SqliteStatement : public SqlStatement {
 public:
  SqliteStatement(SqliteDb& db, const std::string& sql);
  ~SqliteStatement() override;
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  // Parameters are 1-based, as in SQL's ?1, ?2.
  SqliteStatement& Bind(int index, std::int64_t value) override;
  SqliteStatement& Bind(int index, double value) override;
  SqliteStatement& Bind(int index, const std::string& value) override;
  SqliteStatement& BindBlob(int index, const void* data, std::size_t bytes) override;
  SqliteStatement& BindNull(int index) override;
  // Steps once: true when a row is available, false when done.
  bool Step() override;
  // Steps to the end (for statements without rows).
  void Run() override;
  void Reset() override;

  // Columns are 0-based.
  std::int64_t Int(int column) const override;
  double Real(int column) const override;
  std::string Text(int column) const override;
  std::vector<unsigned char> Blob(int column) const override;
  bool IsNull(int column) const override;

 private:
  SqliteDb& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// kReadOnly (sql_db.h) never writes a byte to the file or its directory's journal files it did
// not find there (a reader of somebody else's file, a read-only filesystem, a chmod 444 archive).
class SqliteDb : public SqlDb {
 public:
  // Opens the file with a busy timeout (a concurrent reader, dtgcal sessions during a run, must
  // not fail) and, unless read-only, synchronous=FULL and foreign keys. The journal mode is
  // left alone: EnableWal() switches it once the caller knows the file is its own.
  // kReadOnly first opens `mode=ro`; when even that cannot read (a WAL file whose -shm cannot be
  // created: read-only directory or filesystem) it reopens with `immutable=1`, which SQLite
  // documents as safe only when nobody writes the file, true of a read-only filesystem.
  SqliteDb(const std::string& path, OpenMode mode);
  ~SqliteDb() override;
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  SqlBackend backend() const override { return SqlBackend::kSqlite; }
  std::unique_ptr<SqlStatement> Prepare(const std::string& sql) override;
  void Exec(const std::string& sql) override;
  void BeginWrite() override;  // BEGIN IMMEDIATE
  void BeginRead() override;   // BEGIN (deferred): a WAL snapshot from the first read on
  void Commit() override;
  void Rollback() noexcept override;
  bool InTransaction() const override;
  bool HasTable(const std::string& name) override;
  std::int64_t TableCount() override;
  // journal_mode=WAL (persistent in the file): readers never block the writer.
  void EnableWal();
  bool read_only() const override { return mode_ == OpenMode::kReadOnly; }
  std::int64_t LastInsertId() const;
  int Changes() const override;  // rows changed by the last statement
  const std::string& path() const override { return path_; }
  sqlite3* handle() { return db_; }
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  void Open(const std::string& uri, int flags);
  void Close();

  std::string path_;
  OpenMode mode_;
  sqlite3* db_ = nullptr;
};

// BEGIN IMMEDIATE on construction; ROLLBACK unless Commit() was called.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteDb& db);
  ~SqliteTransaction();
  void Commit();

 private:
  SqliteDb& db_;
  bool done_ = false;
};

}  // namespace dtg::hw
