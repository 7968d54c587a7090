// A session whose process is gone reads `interrupted`, not `running` (issue 14): the archive
// records the owning process (pid, boot id, host, start time) and readers check it. Checked in
// process against processes whose fate the test controls, and through dtgcal: a run killed with
// SIGKILL mid-session is listed as interrupted, and any mix of SIGINT/SIGTERM ends a run with
// state interrupted, exit 130 and the resume message.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <sstream>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/process_identity.h"
#include "fake_rig.h"
#include "support/child_process.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

using dtg::test::RunDtgcal;
using dtg::test::ScratchDir;
using test::ChildProcess;

void SetOwner(Archive& archive, std::int64_t session, const ProcessIdentity& p) {
  SqliteStatement(archive.sqlite_db(),
                  "UPDATE session_owners SET pid = ?2, host = ?3, start_ticks = ?4 "
                  "WHERE session_id = ?1")
      .Bind(1, session)
      .Bind(2, p.pid)
      .Bind(3, p.host)
      .Bind(4, p.start_ticks)
      .Run();
}

// A process that has exited and been reaped: its pid names nobody now.
std::int64_t DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

TEST(SessionOwner, LiveOwnerKeepsRunningDeadOrReusedPidReadsInterrupted) {
  ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("s"), fake::OnePosition());
  archive.SetSessionState(id, "running");
  // Owned by this (live) process since CreateSession.
  EXPECT_EQ(archive.FindSession("s")->state, "running");
  EXPECT_FALSE(archive.FindSession("s")->orphaned);

  ProcessIdentity dead = CurrentProcess();
  dead.pid = DeadPid();
  SetOwner(archive, id, dead);
  EXPECT_EQ(archive.FindSession("s")->state, "interrupted");
  EXPECT_TRUE(archive.FindSession("s")->orphaned);
  EXPECT_EQ(archive.Sessions()[0].state, "interrupted");

  // Our own pid, but another start time: the pid was reused by an unrelated process.
  ProcessIdentity reused = CurrentProcess();
  reused.start_ticks -= 1;
  SetOwner(archive, id, reused);
  EXPECT_EQ(archive.FindSession("s")->state, "interrupted");

  // Another machine's process cannot be checked from here: the stored state stands.
  ProcessIdentity remote = CurrentProcess();
  remote.host = "another-host.invalid";
  SetOwner(archive, id, remote);
  EXPECT_EQ(archive.FindSession("s")->state, "running");

  // A finished session is never rewritten, whoever owned it.
  SetOwner(archive, id, dead);
  archive.SetSessionState(id, "complete");
  EXPECT_EQ(archive.FindSession("s")->state, "complete");
}

TEST(SessionOwner, ClaimRefusesASessionALiveProcessRuns) {
  ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("s"), fake::OnePosition());
  const pid_t other = fork();
  if (other == 0) {
    pause();
    _exit(0);
  }
  SetOwner(archive, id, ProcessOf(other));
  try {
    archive.ClaimSession(id);
    ADD_FAILURE() << "a session owned by a live process was claimed";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.id(), "archive.session-busy");
    EXPECT_NE(std::string(e.what()).find(std::to_string(other)), std::string::npos);
  }
  kill(other, SIGKILL);
  waitpid(other, nullptr, 0);
  archive.ClaimSession(id);  // its owner is gone now
  EXPECT_EQ(archive.Owner(id)->pid, static_cast<std::int64_t>(getpid()));
}

// Waits (bounded) until session `name` of `db` is running, reading as `dtgcal sessions` does.
bool WaitRunning(const std::string& db, const std::string& name) {
  for (int i = 0; i < 1000; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!dtg::test::FileExists(db)) continue;
    try {
      Archive archive(db, OpenMode::kReadOnly);
      const auto s = archive.FindSession(name);
      if (s && s->state == "running" && !archive.Events(s->id).empty()) return true;
    } catch (const dtg::Error&) {
      // the schema is being created
    }
  }
  return false;
}

// A slow run: at 4 device s per wall s the first spin-up (20 device s) alone takes 5 wall s, and
// the sequencer, waiting for it, cannot act on a stop before it ends.
std::vector<std::string> SlowRun(const std::string& db, const std::string& name) {
  return {"run",       "--seed", "1",         "--backend", "sim",         "--time-scale", "4",
          "--archive", db,       "--session", name,        "--sim-model", "first-order"};
}

std::string SessionsLine(const std::string& db, const std::string& name) {
  const dtg::test::CommandResult r = RunDtgcal({"sessions", db});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind(name + " ", 0) == 0) return line;
  return "";
}

TEST(SessionOwner, RunKilledWithSigkillIsListedInterruptedAndResumes) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  {
    ChildProcess run(SlowRun(db, "k"));
    ASSERT_TRUE(WaitRunning(db, "k"));
    run.Signal(SIGKILL);
    EXPECT_EQ(run.Wait(10), 128 + SIGKILL);
  }
  const std::string line = SessionsLine(db, "k");
  EXPECT_NE(line.find(" interrupted "), std::string::npos) << line;
  EXPECT_EQ(line.find(" running "), std::string::npos) << line;
  // The stored row still says running (the reader wrote nothing); a resume takes it over.
  const dtg::test::CommandResult r = RunDtgcal({"run", "--resume", "k", "--archive", db});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(SessionsLine(db, "k").find(" complete "), std::string::npos);
}

// Sends `signals` 100 ms apart (so that the kernel delivers each: two pending SIGINTs would merge
// into one) to a slow run inside its first spin-up, where the sequencer cannot act on them yet;
// returns the run's exit status (128 + signal when killed) and its stderr.
struct SignalledRun {
  int status = -1;
  std::string err;
};
SignalledRun SignalDuringSpinUp(const ScratchDir& dir, const std::string& name,
                                std::initializer_list<int> signals) {
  const std::string err = dir.File(name + ".err");
  ChildProcess run(SlowRun(dir.File("a.db"), name), err);
  EXPECT_TRUE(WaitRunning(dir.File("a.db"), name));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (int signal : signals) {
    run.Signal(signal);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  SignalledRun out;
  out.status = run.Wait(60);
  out.err = dtg::test::ReadFile(err);
  return out;
}

// What an impatient operator and a supervisor do together. Before issue 14 the second SIGINT
// killed the run: state running, no message.
TEST(SessionOwner, AnyMixOfSigintAndSigtermEndsInterruptedWithTheMessage) {
  ScratchDir dir;
  const SignalledRun r = SignalDuringSpinUp(dir, "t", {SIGINT, SIGTERM, SIGINT});
  EXPECT_EQ(r.status, 130);
  Archive archive(dir.File("a.db"), OpenMode::kReadOnly);
  const auto s = archive.FindSession("t");
  EXPECT_EQ(s->state, "interrupted");
  EXPECT_FALSE(s->orphaned);  // stored by the run itself, not inferred
  EXPECT_NE(r.err.find("interrupted; the gyro is safe"), std::string::npos) << r.err;
}

// The escape from a wait the sequencer cannot leave: a third Ctrl-C kills at once; the session,
// with nobody left to record the stop, still reads interrupted (orphaned).
TEST(SessionOwner, AThirdCtrlCKillsAndTheSessionStillReadsInterrupted) {
  ScratchDir dir;
  const SignalledRun r = SignalDuringSpinUp(dir, "e", {SIGINT, SIGINT, SIGINT});
  EXPECT_EQ(r.status, 128 + SIGINT);
  EXPECT_EQ(r.err.find("interrupted; the gyro is safe"), std::string::npos) << r.err;
  Archive archive(dir.File("a.db"), OpenMode::kReadOnly);
  EXPECT_EQ(archive.FindSession("e")->state, "interrupted");
  EXPECT_TRUE(archive.FindSession("e")->orphaned);
}

}  // namespace
}  // namespace dtg::hw
