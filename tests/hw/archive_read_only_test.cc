// Readers open the archive read-only (issue 14, item 5): a foreign SQLite file is refused and
// left byte for byte as it was, no -wal/-shm appears beside a file that is not ours, our archive
// is switched to WAL only by a writer, and an archive in a read-only directory can be read.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/integrity_memo.h"
#include "dtg/hw/archive/sqlite_db.h"
#include "fake_rig.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

using test::FileExists;
using test::ReadFile;

// Bytes 18 and 19 of an SQLite file are its read and write format versions: 1 for a rollback
// journal, 2 for WAL (sqlite.org/fileformat2.html, section 1.3.3).
int FormatVersion(const std::string& path) { return ReadFile(path).at(18); }

void ExpectNoSideFiles(const std::string& path) {
  for (const char* suffix : {"-wal", "-shm", "-journal"})
    EXPECT_FALSE(FileExists(path + suffix)) << path << suffix;
}

// Somebody else's database: one table, the default rollback journal.
std::string MakeForeignFile(const test::ScratchDir& dir) {
  const std::string path = dir.File("foreign.sqlite");
  SqliteDb db(path, OpenMode::kCreate);
  db.Exec("CREATE TABLE readings (t REAL, v REAL); INSERT INTO readings VALUES (1, 2), (3, 4);");
  return path;
}

TEST(ArchiveReadOnly, ForeignSqliteFileIsRefusedNamedAndLeftByteIdentical) {
  test::ScratchDir dir;
  const std::string path = MakeForeignFile(dir);
  const std::string before = ReadFile(path);
  ASSERT_EQ(FormatVersion(path), 1);
  for (OpenMode mode : {OpenMode::kReadOnly, OpenMode::kReadWrite, OpenMode::kCreate}) {
    try {
      Archive archive(path, mode);
      ADD_FAILURE() << "a foreign file was accepted";
    } catch (const dtg::Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
      EXPECT_EQ(e.id(), "archive.not-an-archive");
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_EQ(ReadFile(path), before) << "mode " << static_cast<int>(mode);
    ExpectNoSideFiles(path);
  }
}

TEST(ArchiveReadOnly, EveryReaderCommandRefusesAForeignFileWithExit2AndLeavesIt) {
  test::ScratchDir dir;
  const std::string path = MakeForeignFile(dir);
  const std::string before = ReadFile(path);
  const std::vector<std::vector<std::string>> commands = {
      {"sessions", path},
      {"history", path, "--gyro", "G1"},
      {"export", path, "--session", "s", "--csv", dir.File("out.csv")},
      {"run", "--resume", "s", "--archive", path}};
  for (const std::vector<std::string>& args : commands) {
    const test::CommandResult r = test::RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("archive.not-an-archive"), std::string::npos) << r.err;
    EXPECT_EQ(ReadFile(path), before) << args[0];
    ExpectNoSideFiles(path);
  }
  EXPECT_FALSE(FileExists(dir.File("out.csv")));
}

// A SQLite file without tables but with a version of its own (issue 29: `certify` took it over)
// is somebody else's, and stays as it was.
TEST(ArchiveReadOnly, TablelessFileWithItsOwnVersionIsNotAdopted) {
  test::ScratchDir dir;
  const std::string path = dir.File("versioned.sqlite");
  { SqliteDb(path, OpenMode::kCreate).Exec("PRAGMA user_version = 7"); }
  const std::string before = ReadFile(path);
  try {
    Archive archive(path, OpenMode::kCreate);
    ADD_FAILURE() << "a foreign file was adopted";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.id(), "archive.not-an-archive");
  }
  EXPECT_EQ(ReadFile(path), before);
  // A new, empty file is ours to make.
  EXPECT_NO_THROW(Archive(dir.File("new.db"), OpenMode::kCreate));
}

// An archive with enough rows to spread one table over many pages, its WAL folded into the file.
void MakeArchiveOfManyPages(const std::string& path) {
  Archive archive(path, OpenMode::kCreate);
  SqliteDb raw(path, OpenMode::kReadWrite);
  raw.Exec(
      "CREATE TABLE filler (x TEXT); WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 "
      "FROM n WHERE i < 2000) INSERT INTO filler SELECT hex(randomblob(100)) FROM n;");
  raw.Exec("PRAGMA wal_checkpoint(TRUNCATE)");
}

// Zeroes pages 20 and 21 (a disk or copy fault); returns the file's new bytes.
std::string ZeroTwoPages(const std::string& path) {
  std::string bytes = ReadFile(path);
  EXPECT_GT(bytes.size(), 40u * 4096u);
  if (bytes.size() < 22u * 4096u) return bytes;
  std::fill(bytes.begin() + 20 * 4096, bytes.begin() + 22 * 4096, '\0');
  { std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes; }
  return bytes;
}

// Zeroed pages (a disk or copy fault): a writer refuses the file before writing anything
// (issue 29: certify appended a session and a result), with the recovery route.
TEST(ArchiveReadOnly, AWriterRefusesADamagedArchiveAndLeavesIt) {
  test::ScratchDir dir;
  const std::string path = dir.File("a.db");
  MakeArchiveOfManyPages(path);
  const std::string bytes = ZeroTwoPages(path);
  try {
    Archive archive(path, OpenMode::kReadWrite);
    ADD_FAILURE() << "a damaged archive was opened for writing";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_EQ(e.id(), "archive.damaged");
    EXPECT_NE(std::string(e.what()).find(".recover"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFile(path), bytes);
}

// A writer checks once per process (`run` then `certify` open the file twice): the second open
// of an untouched file skips the check, but a file changed since this process closed it, here
// zeroed pages of the same size, is checked again and refused.
TEST(ArchiveReadOnly, AFileDamagedAfterThisProcessCheckedItIsCheckedAgain) {
  test::ScratchDir dir;
  const std::string path = dir.File("a.db");
  MakeArchiveOfManyPages(path);
  EXPECT_NO_THROW(Archive(path, OpenMode::kReadWrite));  // checked, and left as it was
  EXPECT_TRUE(KnownUndamaged(path));
  EXPECT_NO_THROW(Archive(path, OpenMode::kReadWrite));  // not checked again
  // File times come from the kernel's coarse clock (a few ms): a change within one tick of the
  // close could keep the time. Another program's damage comes later than that.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ZeroTwoPages(path);
  EXPECT_FALSE(KnownUndamaged(path));
  try {
    Archive archive(path, OpenMode::kReadWrite);
    ADD_FAILURE() << "a file damaged since the last check was opened for writing";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.id(), "archive.damaged");
  }
}

TEST(ArchiveReadOnly, ReadersDoNotConvertOurArchiveWritersDo) {
  test::ScratchDir dir;
  const std::string path = dir.File("a.db");
  {
    Archive archive(path, true);
    archive.CreateSession(fake::TestSession("r1"), fake::OnePosition());
  }
  {
    // An archive in rollback-journal mode (copied by a tool, or older): readers keep it so.
    SqliteDb db(path, OpenMode::kReadWrite);
    db.Exec("PRAGMA journal_mode=DELETE");
  }
  ASSERT_EQ(FormatVersion(path), 1);
  const std::string before = ReadFile(path);
  {
    Archive reader(path, OpenMode::kReadOnly);
    ASSERT_EQ(reader.Sessions().size(), 1u);
    EXPECT_EQ(reader.Sessions()[0].name, "r1");
    EXPECT_THROW(reader.LogEvent(reader.Sessions()[0].id, "x", "y"), dtg::Error);
  }
  EXPECT_EQ(ReadFile(path), before);
  ExpectNoSideFiles(path);
  { Archive writer(path, false); }
  EXPECT_EQ(FormatVersion(path), 2);
}

// Opens `path` read-only in a child process with the given uid (root ignores file modes, so a
// root test drops to `nobody` to see them); 0: read the session, 1: failed, 2: could write.
int ReadAsUser(const std::string& path, uid_t uid) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (getuid() == 0 && (setgid(uid) != 0 || setuid(uid) != 0)) _exit(3);
    try {
      Archive writer(path, false);
      writer.LogEvent(1, "x", "y");
      _exit(2);
    } catch (...) {
    }
    try {
      Archive archive(path, OpenMode::kReadOnly);
      _exit(archive.Sessions().size() == 1 && archive.Sessions()[0].name == "r1" ? 0 : 1);
    } catch (...) {
      _exit(1);
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

TEST(ArchiveReadOnly, ReadsAWalArchiveInAReadOnlyDirectory) {
  test::ScratchDir scratch;
  const std::string dir = scratch.File("ro");
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  const std::string path = dir + "/a.db";
  {
    Archive archive(path, true);
    archive.CreateSession(fake::TestSession("r1"), fake::OnePosition());
  }
  ASSERT_EQ(FormatVersion(path), 2);  // WAL, the case that needs a -shm to read
  ExpectNoSideFiles(path);            // closed cleanly: checkpointed, side files removed
  const std::string before = ReadFile(path);
  ASSERT_EQ(chmod(scratch.path().c_str(), 0755), 0);
  ASSERT_EQ(chmod(path.c_str(), 0444), 0);
  ASSERT_EQ(chmod(dir.c_str(), 0555), 0);
  EXPECT_EQ(ReadAsUser(path, getuid() == 0 ? 65534 : getuid()), 0);
  chmod(dir.c_str(), 0755);
  EXPECT_EQ(ReadFile(path), before);
  ExpectNoSideFiles(path);
}

}  // namespace
}  // namespace dtg::hw
