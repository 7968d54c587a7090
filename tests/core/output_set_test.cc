// dtg/output_set.h and dtg/temp_files.h in process: a set changes its targets only when
// committed, and then all of them; the sweep removes a dead writer's temporary file and nothing
// else; a registered temporary file is unlinked by SIGTERM, and the process still dies of it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sstream>
#include <string>
#include <vector>

#include "dtg/error.h"
#include "dtg/output_set.h"
#include "dtg/temp_files.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using test::FileExists;
using test::ReadFile;
using test::ScratchDir;

bool NoTemporaries(const ScratchDir& d) {
  for (const std::string& name : d.Files())
    if (name.find(".tmp.") != std::string::npos) return false;
  return true;
}

// A PID that no process has: a child that has exited and been reaped.
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

TEST(OutputSet, NothingChangesUntilTheCommitThenEverything) {
  ScratchDir d;
  d.Write("a.txt", "old a\n");
  {
    OutputSet set;
    set.Add(d.File("a.txt"), "new a\n");
    OutputWriter& b = set.Open(d.File("b.txt"));
    for (int k = 0; k < 3000; ++k) b.Write(std::string(1000, static_cast<char>('0' + k % 10)));
    EXPECT_EQ(ReadFile(d.File("a.txt")), "old a\n");
    EXPECT_FALSE(FileExists(d.File("b.txt")));
    EXPECT_FALSE(NoTemporaries(d));  // staged beside their targets
  }                                  // destroyed uncommitted (an exception on the way out, say)
  EXPECT_EQ(ReadFile(d.File("a.txt")), "old a\n");
  EXPECT_FALSE(FileExists(d.File("b.txt")));
  EXPECT_TRUE(NoTemporaries(d));

  OutputSet set;
  set.Add(d.File("a.txt"), "new a\n");
  OutputWriter& b = set.Open(d.File("b.txt"));
  std::string expected;
  for (int k = 0; k < 3000; ++k) {  // 3 MB in pieces: more than one write(2)
    const std::string piece(1000, static_cast<char>('0' + k % 10));
    b.Write(piece);
    expected += piece;
  }
  set.Commit();
  EXPECT_EQ(ReadFile(d.File("a.txt")), "new a\n");
  EXPECT_EQ(ReadFile(d.File("b.txt")), expected);
  EXPECT_TRUE(NoTemporaries(d));
}

// A rename that fails part way (here the third target became a directory after it was staged:
// rename(2) refuses with EISDIR) puts back what the first two replaced: the old contents of the
// one that existed, no file for the one that did not.
TEST(OutputSet, ARenameThatFailsPartWayPutsBackTheTargetsAlreadyReplaced) {
  ScratchDir d;
  d.Write("a.txt", "old a\n");
  d.Write("c.txt", "old c\n");
  OutputSet set;
  set.Add(d.File("a.txt"), "new a\n");
  set.Add(d.File("b.txt"), "new b\n");
  set.Add(d.File("c.txt"), "new c\n");
  ASSERT_EQ(::unlink(d.File("c.txt").c_str()), 0);
  ASSERT_EQ(::mkdir(d.File("c.txt").c_str(), 0700), 0);
  EXPECT_THROW(set.Commit(), Error);
  EXPECT_EQ(ReadFile(d.File("a.txt")), "old a\n");
  EXPECT_FALSE(FileExists(d.File("b.txt")));
  // The staged temporaries go when the set is destroyed; no kept old target is left now.
  for (const std::string& name : d.Files()) EXPECT_EQ(name.find(".old"), std::string::npos) << name;
}

TEST(OutputSet, OneTargetTwiceIsRefused) {
  ScratchDir d;
  OutputSet set;
  set.Add(d.File("a.txt"), "1");
  try {
    set.Add(d.File("./a.txt"), "2");
    FAIL() << "two entries for one file";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "output.clash");
  }
  set.Add("/dev/null", "x");  // streams may share
  set.Add("/dev/null", "y");
  set.Commit();
  EXPECT_EQ(ReadFile(d.File("a.txt")), "1");
}

TEST(OutputSet, ADirectoryIsRefused) {
  ScratchDir d;
  OutputSet set;
  try {
    set.Add(d.path(), "x");
    FAIL() << "a directory as an output";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "output.kind");
  }
}

// The start time of a process by its own reading of /proc/PID/stat (field 22, counted after the
// name's last ')'), as ps(1) documents it.
std::string StartTimeOf(pid_t pid) {
  const std::string stat = ReadFile("/proc/" + std::to_string(pid) + "/stat");
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));
  std::string field;
  for (int i = 3; i <= 22; ++i) fields >> field;
  return field;
}

TEST(TempFiles, ALiveProcessThatIsNotTheWriterDoesNotKeepItsFile) {
  ScratchDir d;
  const std::string target = d.File("s.csv");
  const std::string parent = std::to_string(::getppid()), start = StartTimeOf(::getppid());
  ASSERT_FALSE(start.empty());
  d.Write("s.csv.tmp." + parent + "-" + start, "the live writer's");
  // The same PID with another start time: the PID was reused, its writer is gone.
  const std::string other = std::to_string(std::stoll(start) + 1);
  d.Write("s.csv.tmp." + parent + "-" + other, "a reused PID's");
  d.Write("s.csv.tmp." + parent + "-x", "not a start time");
  EXPECT_EQ(SweepStaleTempFiles(target), 1);
  EXPECT_TRUE(FileExists(d.File("s.csv.tmp." + parent + "-" + start)));
  EXPECT_FALSE(FileExists(d.File("s.csv.tmp." + parent + "-" + other)));
  EXPECT_TRUE(FileExists(d.File("s.csv.tmp." + parent + "-x")));
  // This process's own name carries its start time.
  EXPECT_EQ(TempNameFor(target),
            target + ".tmp." + std::to_string(::getpid()) + "-" + StartTimeOf(::getpid()));
}

TEST(TempFiles, TheSweepRemovesOnlyADeadWritersFile) {
  ScratchDir d;
  const std::string target = d.File("s.csv");
  const std::string dead = std::to_string(DeadPid());
  d.Write("s.csv.tmp." + dead, "stale");
  d.Write("s.csv.tmp." + std::to_string(::getpid()), "mine");  // this process: alive
  d.Write("s.csv.tmp.1", "init's");                            // alive (EPERM counts as alive)
  d.Write("s.csv.tmp.x1", "not a PID");
  d.Write("s.csv.tmp.", "no PID");
  d.Write("t.csv.tmp." + dead, "another target");
  EXPECT_EQ(SweepStaleTempFiles(target), 1);
  EXPECT_FALSE(FileExists(d.File("s.csv.tmp." + dead)));
  for (const std::string& kept :
       {"s.csv.tmp." + std::to_string(::getpid()), std::string("s.csv.tmp.1"),
        std::string("s.csv.tmp.x1"), std::string("s.csv.tmp."), "t.csv.tmp." + dead})
    EXPECT_TRUE(FileExists(d.File(kept))) << kept;
}

TEST(TempFiles, SigtermUnlinksTheRegisteredFilesAndTheProcessStillDiesOfIt) {
  ScratchDir d;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGTERM, SIG_DFL);
    OutputSet set;
    set.Add(d.File("a.txt"), "staged");
    set.Open(d.File("b.txt")).Write("half");
    ::raise(SIGTERM);
    ::_exit(0);  // not reached: the signal ends the process
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_TRUE(NoTemporaries(d));
  EXPECT_FALSE(FileExists(d.File("a.txt")));
  EXPECT_FALSE(FileExists(d.File("b.txt")));
}

TEST(TempFiles, AnIgnoredSignalStaysIgnored) {
  ScratchDir d;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_IGN);
    OutputSet set;
    set.Add(d.File("a.txt"), "staged");
    ::raise(SIGINT);  // ignored, as before there were outputs
    set.Commit();
    ::_exit(FileExists(d.File("a.txt")) ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_EQ(ReadFile(d.File("a.txt")), "staged");
}

TEST(TempFiles, TheHandlerIsRemovedWithTheLastTemporary) {
  struct sigaction before {};
  ::sigaction(SIGTERM, nullptr, &before);
  ScratchDir d;
  {
    OutputSet set;
    set.Add(d.File("a.txt"), "x");
    struct sigaction during {};
    ::sigaction(SIGTERM, nullptr, &during);
    if (before.sa_handler == SIG_DFL) {
      EXPECT_NE(during.sa_handler, SIG_DFL);
    }
    set.Commit();
  }
  struct sigaction after {};
  ::sigaction(SIGTERM, nullptr, &after);
  EXPECT_EQ(after.sa_handler, before.sa_handler);
}

}  // namespace
}  // namespace dtg
