#include "dtg/hw/archive/sqlite_db.h"

#include <sqlite3.h>

#include <cctype>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/archive/lock_holder.h"
#include "dtg/hw/hw_error.h"

namespace dtg::hw {

namespace {

// How long a statement waits for another process's write lock before archive.busy.
constexpr int kBusyTimeout_ms = 10000;

// SQLite's failure as our error. The file's content decides between "not SQLite" (the caller
// names it as not an archive) and other bad input; a full disk or an I/O error is the machine's
// failure, not the input's: exit 4, like the stand's, and the session stays resumable once
// there is room (tests/faults/campaign.py, disk-full).
// Who holds the lock, when the kernel can tell: " by process 1234 (dtgcal certify ...)".
std::string HolderText(const std::string& db_path) {
  const std::optional<LockHolder> holder = WriteLockHolder(db_path);
  if (!holder) return "";
  return " by process " + std::to_string(holder->pid) +
         (holder->command.empty() ? "" : " (" + holder->command + ")");
}

[[noreturn]] void ThrowSqlite(int code, const std::string& db_path, const std::string& message) {
  switch (code & 0xff) {
    case SQLITE_NOTADB:
      ThrowBadInput("archive.not-sqlite", message);
    case SQLITE_CORRUPT:
      ThrowBadInput("archive.damaged", DamagedArchiveMessage(message));
    case SQLITE_FULL:
      ThrowHardware("archive.disk-full", message + " (free space, then resume the session)");
    case SQLITE_IOERR:
      ThrowHardware("archive.io", message);
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      // A temporary condition, not bad input: after the busy timeout, say so, who, and how to
      // go on.
      ThrowHardware("archive.busy", message + " (the archive's write lock was held" +
                                        HolderText(db_path) + " for more than " +
                                        std::to_string(kBusyTimeout_ms / 1000) +
                                        " s; try again, or resume the session, when it is done)");
    case SQLITE_ERROR:
      // A statement of this version's schema that the file cannot run ("no such table",
      // "no such column"): the file passed the version check, so its tables were changed since.
      ThrowBadInput("archive.sqlite",
                    message +
                        " (the archive's tables are not those dtgcal made: altered by "
                        "another program? Keep the file aside and use a backup)");
    default:
      ThrowBadInput("archive.sqlite", message);
  }
}

// An RFC 3986 file: URI of a path, so that '?', '#' or '%' in a file name stay part of it.
std::string FileUri(const std::string& path, const char* query) {
  static const char* kHex = "0123456789ABCDEF";
  std::string uri = "file:";
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      uri += '%';
      uri += kHex[c >> 4];
      uri += kHex[c & 15];
    }
  }
  return uri + "?" + query;
}

}  // namespace

std::string DamagedArchiveMessage(const std::string& what) {
  return what +
         ": the archive file is damaged (a disk or copy fault); nothing was written to it. "
         "Keep it aside and recover what is readable into a new archive with SQLite's own "
         "tool: sqlite3 DAMAGED.db .recover | sqlite3 NEW.db";
}

SqliteDb::SqliteDb(const std::string& path, OpenMode mode) : path_(path), mode_(mode) {
  if (mode == OpenMode::kReadOnly) {
    Open(FileUri(path, "mode=ro"), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
    // mode=ro opens lazily: the first read finds out whether the file can be read. A WAL file
    // whose -shm cannot be created (read-only directory or filesystem) fails here; a file that
    // is not SQLite (NOTADB) is left for the caller to name.
    const int rc =
        sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK && (rc & 0xff) != SQLITE_NOTADB) {
      Close();
      Open(FileUri(path, "immutable=1"), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
    }
    return;
  }
  Open(path, SQLITE_OPEN_READWRITE | (mode == OpenMode::kCreate ? SQLITE_OPEN_CREATE : 0));
  try {
    // FULL: a commit survives a power cut, not only a crash. Both are settings of this
    // connection: nothing is written to the file.
    Exec("PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
  } catch (...) {
    // A throwing constructor runs no destructor: close here.
    Close();
    throw;
  }
}

void SqliteDb::Open(const std::string& uri, int flags) {
  if (sqlite3_open_v2(uri.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    Close();
    ThrowBadInput("archive.open", path_ + ": cannot open the archive: " + message);
  }
  sqlite3_busy_timeout(db_, kBusyTimeout_ms);
  sqlite3_extended_result_codes(db_, 1);
}

void SqliteDb::Close() {
  sqlite3_close_v2(db_);
  db_ = nullptr;
}

void SqliteDb::EnableWal() {
  if (mode_ == OpenMode::kReadOnly) return;
  // The switch takes the file's exclusive lock without SQLite's busy handler: while another
  // process reads or writes (a second creator, a session under way) it fails at once with
  // SQLITE_BUSY. Wait for it here as every other statement waits, then report it as they do.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeout_ms);
  for (;;) {
    const int rc = sqlite3_exec(db_, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) return;
    if ((rc & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() >= deadline)
      Fail("the archive's journal mode cannot be set");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

SqliteDb::~SqliteDb() { Close(); }

void SqliteDb::Fail(const std::string& what) const {
  ThrowSqlite(sqlite3_extended_errcode(db_), path_,
              path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void SqliteDb::Exec(const std::string& sql) {
  char* error = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    ThrowSqlite(rc, path_, path_ + ": " + message);
  }
}

std::unique_ptr<SqlStatement> SqliteDb::Prepare(const std::string& sql) {
  return std::make_unique<SqliteStatement>(*this, sql);
}

void SqliteDb::BeginWrite() { Exec("BEGIN IMMEDIATE"); }
void SqliteDb::BeginRead() { Exec("BEGIN"); }
void SqliteDb::Commit() { Exec("COMMIT"); }
void SqliteDb::Rollback() noexcept {
  if (InTransaction()) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}
bool SqliteDb::InTransaction() const { return sqlite3_get_autocommit(db_) == 0; }

bool SqliteDb::HasTable(const std::string& name) {
  SqliteStatement q(*this, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?1");
  q.Bind(1, name);
  q.Step();
  return q.Int(0) > 0;
}

std::int64_t SqliteDb::TableCount() {
  SqliteStatement q(*this, "SELECT count(*) FROM sqlite_master");
  q.Step();
  return q.Int(0);
}

std::int64_t SqliteDb::LastInsertId() const { return sqlite3_last_insert_rowid(db_); }
int SqliteDb::Changes() const { return sqlite3_changes(db_); }

SqliteStatement::SqliteStatement(SqliteDb& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
    db.Fail("a query of the archive cannot be run");
}

SqliteStatement::~SqliteStatement() { sqlite3_finalize(stmt_); }

SqliteStatement& SqliteStatement::Bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK)
    db_.Fail("a value cannot be given to a query of the archive");
  return *this;
}
SqliteStatement& SqliteStatement::Bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK)
    db_.Fail("a value cannot be given to a query of the archive");
  return *this;
}
SqliteStatement& SqliteStatement::Bind(int index, const std::string& value) {
  if (sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK)
    db_.Fail("a value cannot be given to a query of the archive");
  return *this;
}
SqliteStatement& SqliteStatement::BindBlob(int index, const void* data, std::size_t bytes) {
  if (sqlite3_bind_blob64(stmt_, index, data, bytes, SQLITE_TRANSIENT) != SQLITE_OK)
    db_.Fail("a value cannot be given to a query of the archive");
  return *this;
}
SqliteStatement& SqliteStatement::BindNull(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK)
    db_.Fail("a value cannot be given to a query of the archive");
  return *this;
}

bool SqliteStatement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.Fail("a query of the archive failed");
}

void SqliteStatement::Run() {
  while (Step()) {
  }
  Reset();
}

void SqliteStatement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t SqliteStatement::Int(int column) const { return sqlite3_column_int64(stmt_, column); }
double SqliteStatement::Real(int column) const { return sqlite3_column_double(stmt_, column); }
std::string SqliteStatement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  return text ? std::string(reinterpret_cast<const char*>(text),
                            static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
              : std::string();
}
std::vector<unsigned char> SqliteStatement::Blob(int column) const {
  const auto* data = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, column));
  const int bytes = sqlite3_column_bytes(stmt_, column);
  return data ? std::vector<unsigned char>(data, data + bytes) : std::vector<unsigned char>();
}
bool SqliteStatement::IsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

SqliteTransaction::SqliteTransaction(SqliteDb& db) : db_(db) { db_.Exec("BEGIN IMMEDIATE"); }

SqliteTransaction::~SqliteTransaction() {
  if (!done_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void SqliteTransaction::Commit() {
  db_.Exec("COMMIT");
  done_ = true;
}

}  // namespace dtg::hw
