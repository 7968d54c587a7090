// The archive names the process holding its write lock (issue 29: archive.busy "naming the
// holder's process"). A child process takes the lock with BEGIN IMMEDIATE on its own connection;
// the parent asks who holds it and must get the child's pid, which it knows from fork(), in both
// of SQLite's journal modes. Nobody holding it, and a lock of the asking process itself, give
// no holder.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "dtg/hw/archive/lock_holder.h"
#include "support/test_support.h"
#include "support/write_lock_child.h"

namespace dtg::hw {
namespace {

void Exec(sqlite3* db, const char* sql) {
  ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
}

void MakeDatabase(const std::string& path, const char* journal_mode) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  Exec(db, (std::string("PRAGMA journal_mode=") + journal_mode).c_str());
  Exec(db, "CREATE TABLE t (x INTEGER)");
  sqlite3_close(db);
}

class LockHolder : public ::testing::TestWithParam<const char*> {};

TEST_P(LockHolder, IsTheChildThatHoldsIt) {
  test::ScratchDir d;
  const std::string path = d.File("a.db");
  MakeDatabase(path, GetParam());
  EXPECT_FALSE(WriteLockHolder(path).has_value()) << "nobody holds it yet";
  const pid_t child = test::ChildHoldingTheWriteLock(path, 0);
  ASSERT_GT(child, 0);
  const std::optional<hw::LockHolder> holder = WriteLockHolder(path);
  test::StopChild(child);
  ASSERT_TRUE(holder.has_value());
  EXPECT_EQ(holder->pid, child);
  // The child is a fork of this test: same command line, which names the test binary.
  EXPECT_NE(holder->command.find("lock_holder_test"), std::string::npos) << holder->command;
  EXPECT_FALSE(WriteLockHolder(path).has_value()) << "released when the child died";
}

INSTANTIATE_TEST_SUITE_P(JournalModes, LockHolder, ::testing::Values("WAL", "DELETE"));

TEST(LockHolderOwn, ALockOfThisProcessIsNotAnotherHolder) {
  test::ScratchDir d;
  const std::string path = d.File("a.db");
  MakeDatabase(path, "WAL");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  Exec(db, "BEGIN IMMEDIATE; INSERT INTO t VALUES (2)");
  EXPECT_FALSE(WriteLockHolder(path).has_value());
  Exec(db, "ROLLBACK");
  sqlite3_close(db);
}

}  // namespace
}  // namespace dtg::hw
