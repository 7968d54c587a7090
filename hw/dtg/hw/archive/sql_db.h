// The archive's view of a SQL database, whichever holds it: SQLite (sqlite_db.h, one file, the
// default for one stand) or a PostgreSQL server (pg_db.h, a lab's shared archive). The archive's
// statements are written once, in the SQL both understand (`?N` parameters, `INSERT ...
// RETURNING id`, `ON CONFLICT ... DO UPDATE`); only the schema's DDL differs per backend.
// Errors of either become the same dtg::Error kinds and ids (archive.busy, archive.disk-full,
// archive.io, archive.damaged ...), with the database's own message.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dtg::hw {

enum class SqlBackend { kSqlite, kPostgres };

// How a connection opens its archive. kReadOnly never writes (a reader of somebody else's file,
// a read-only filesystem, a viewer's database role); the writing modes may create the archive
// (kCreate: the file, or the schema in an empty PostgreSQL database) and write to it.
enum class OpenMode { kReadOnly, kReadWrite, kCreate };

// A prepared statement. Parameters are 1-based (?1, ?2), columns 0-based.
class SqlStatement {
 public:
  virtual ~SqlStatement() = default;
  virtual SqlStatement& Bind(int index, std::int64_t value) = 0;
  virtual SqlStatement& Bind(int index, double value) = 0;
  virtual SqlStatement& Bind(int index, const std::string& value) = 0;
  virtual SqlStatement& BindBlob(int index, const void* data, std::size_t bytes) = 0;
  virtual SqlStatement& BindNull(int index) = 0;
  // Steps once: true when a row is available, false when done.
  virtual bool Step() = 0;
  // Steps to the end (for statements without rows), then Reset().
  virtual void Run() = 0;
  // Back to before the first Step, bindings cleared.
  virtual void Reset() = 0;
  virtual std::int64_t Int(int column) const = 0;
  virtual double Real(int column) const = 0;
  virtual std::string Text(int column) const = 0;
  virtual std::vector<unsigned char> Blob(int column) const = 0;
  virtual bool IsNull(int column) const = 0;
};

class SqlDb {
 public:
  virtual ~SqlDb() = default;
  virtual SqlBackend backend() const = 0;
  virtual std::unique_ptr<SqlStatement> Prepare(const std::string& sql) = 0;
  // One or more statements without parameters.
  virtual void Exec(const std::string& sql) = 0;
  // A write transaction that serialises writers: no other writer runs between its reads and
  // its writes (SQLite's BEGIN IMMEDIATE; on PostgreSQL an advisory transaction lock of the
  // archive). Waits up to the busy timeout, then archive.busy.
  virtual void BeginWrite() = 0;
  // A read transaction on one snapshot: several statements see the same committed state while
  // writers go on (SQLite's WAL read transaction; PostgreSQL's REPEATABLE READ READ ONLY).
  virtual void BeginRead() = 0;
  virtual void Commit() = 0;
  virtual void Rollback() noexcept = 0;
  virtual bool InTransaction() const = 0;
  virtual int Changes() const = 0;  // rows changed by the last statement
  virtual bool HasTable(const std::string& name) = 0;
  virtual std::int64_t TableCount() = 0;  // the archive's namespace's tables (0: empty)
  // Where the archive is, for messages: the file, or the server URI without its password.
  virtual const std::string& path() const = 0;
  virtual bool read_only() const = 0;
};

// A statement of `db`, by value: Statement(db, "SELECT ...").Bind(1, x).Run().
class Statement {
 public:
  Statement(SqlDb& db, const std::string& sql) : s_(db.Prepare(sql)) {}
  Statement& Bind(int index, std::int64_t value) {
    s_->Bind(index, value);
    return *this;
  }
  Statement& Bind(int index, double value) {
    s_->Bind(index, value);
    return *this;
  }
  Statement& Bind(int index, const std::string& value) {
    s_->Bind(index, value);
    return *this;
  }
  Statement& BindBlob(int index, const void* data, std::size_t bytes) {
    s_->BindBlob(index, data, bytes);
    return *this;
  }
  Statement& BindNull(int index) {
    s_->BindNull(index);
    return *this;
  }
  bool Step() { return s_->Step(); }
  void Run() { s_->Run(); }
  void Reset() { s_->Reset(); }
  std::int64_t Int(int column) const { return s_->Int(column); }
  double Real(int column) const { return s_->Real(column); }
  std::string Text(int column) const { return s_->Text(column); }
  std::vector<unsigned char> Blob(int column) const { return s_->Blob(column); }
  bool IsNull(int column) const { return s_->IsNull(column); }

 private:
  std::unique_ptr<SqlStatement> s_;
};

// Which lock a write transaction takes. kArchive: BeginWrite, the archive's write lock (SQLite's
// BEGIN IMMEDIATE, PostgreSQL's advisory lock) that every writer takes in turn. kRowsOnly: a
// plain BEGIN, for a writer whose rows no other writer touches and who reads nothing another
// could change under it (a session buffer's upload, session_buffer.cc), so that a long one holds
// up no other stand.
enum class WriteLock { kArchive, kRowsOnly };

// A write transaction begun on construction; rolled back unless Commit() was called.
class Transaction {
 public:
  explicit Transaction(SqlDb& db, WriteLock lock = WriteLock::kArchive) : db_(db) {
    if (lock == WriteLock::kArchive)
      db_.BeginWrite();
    else
      db_.Exec("BEGIN");
  }
  ~Transaction() {
    if (!done_) db_.Rollback();
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit() {
    db_.Commit();
    done_ = true;
  }

 private:
  SqlDb& db_;
  bool done_ = false;
};

// A read snapshot for several statements (BeginRead); nothing when a transaction is open already
// (the outer one decides what is seen).
class ReadSnapshot {
 public:
  explicit ReadSnapshot(SqlDb& db) : db_(db), mine_(!db.InTransaction()) {
    if (mine_) db_.BeginRead();
  }
  ~ReadSnapshot() {
    if (mine_) db_.Rollback();  // nothing was written: ending it is all
  }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;

 private:
  SqlDb& db_;
  bool mine_;
};

// True for a PostgreSQL connection URI (postgresql://... or postgres://...), false for a file.
bool IsServerLocation(const std::string& location);

// The connection of an archive location: PostgreSQL for a server URI, else the SQLite file.
std::unique_ptr<SqlDb> OpenSqlDb(const std::string& location, OpenMode mode);

}  // namespace dtg::hw
