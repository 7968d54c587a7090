// Counts, from SQLite's own hooks rather than the archive's code, the transactions that store
// samples: how many commits wrote at least one sample_chunks row, and how many rows they wrote.
#pragma once

#include <sqlite3.h>

#include <cstring>

#include "dtg/hw/archive/sqlite_db.h"

namespace dtg::hw::probe {

class ChunkCommitCounter {
 public:
  explicit ChunkCommitCounter(SqliteDb& db) : db_(db.handle()) {
    sqlite3_update_hook(db_, &OnUpdate, this);
    sqlite3_commit_hook(db_, &OnCommit, this);
    sqlite3_rollback_hook(db_, &OnRollback, this);
  }
  ~ChunkCommitCounter() {
    sqlite3_update_hook(db_, nullptr, nullptr);
    sqlite3_commit_hook(db_, nullptr, nullptr);
    sqlite3_rollback_hook(db_, nullptr, nullptr);
  }
  ChunkCommitCounter(const ChunkCommitCounter&) = delete;
  ChunkCommitCounter& operator=(const ChunkCommitCounter&) = delete;

  int commits() const { return commits_; }  // commits that stored at least one chunk
  int rows() const { return rows_; }        // chunks committed

 private:
  static void OnUpdate(void* self, int op, const char*, const char* table, sqlite3_int64) {
    if (op == SQLITE_INSERT && std::strcmp(table, "sample_chunks") == 0)
      ++static_cast<ChunkCommitCounter*>(self)->pending_;
  }
  static int OnCommit(void* self) {
    auto* c = static_cast<ChunkCommitCounter*>(self);
    if (c->pending_ > 0) {
      ++c->commits_;
      c->rows_ += c->pending_;
    }
    c->pending_ = 0;
    return 0;  // let the commit go ahead
  }
  static void OnRollback(void* self) { static_cast<ChunkCommitCounter*>(self)->pending_ = 0; }

  sqlite3* db_;
  int pending_ = 0, commits_ = 0, rows_ = 0;
};

}  // namespace dtg::hw::probe
