// A command with several outputs, interrupted while it writes them (issue 29, item 9): a SIGTERM
// or SIGINT leaves all its targets complete or none of them changed, and no temporary file; a
// kill -9 leaves temporary files that the next run sweeps, sparing a live process's. And `-` as
// an output is standard output, carrying that output's bytes and nothing else (item 2).
//
// Before: `simulate --csv m.csv --truth-json t.json --samples-out s.csv` killed while it wrote the
// samples left m.csv and t.json new beside the old s.csv, and s.csv.tmp.PID (up to 73 MB here)
// that no later run removed; `--json -` wrote a file named `-`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "shipped_paths.h"
#include "support/child_process.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using test::FileExists;
using test::ReadFile;
using test::RunDtgcal;
using test::ScratchDir;

// The shipped eight-position plan at 1 kHz for 250 s a position: 2,000,000 samples, a 73 MB
// samples file, so that the write of the outputs lasts long enough to be interrupted.
std::string BigPlan(const ScratchDir& d) {
  std::string plan = ReadFile(test::kShippedPlan);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"sample_rate_hz: 100 ", "sample_rate_hz: 1000"},
        {"dwell_s: 60 ", "dwell_s: 250"}}) {
    const std::size_t at = plan.find(from);
    if (at == std::string::npos) throw std::runtime_error("shipped plan changed: no " + from);
    plan.replace(at, from.size(), to);
  }
  d.Write("big.yaml", plan);
  return d.File("big.yaml");
}

const std::vector<std::string> kTargets = {"m.csv", "t.json", "s.csv"};

std::vector<std::string> SimulateArgs(const std::string& plan, const ScratchDir& out) {
  return {"simulate",
          "--plan",
          plan,
          "--gyro",
          test::kShippedGyro,
          "--lat",
          "55.75",
          "--seed",
          "7",
          "--csv",
          out.File("m.csv"),
          "--truth-json",
          out.File("t.json"),
          "--samples-out",
          out.File("s.csv")};
}

// The temporary files in `d` (NAME.tmp.PID and the like).
std::vector<std::string> TempFiles(const ScratchDir& d) {
  std::vector<std::string> temps;
  for (const std::string& name : d.Files())
    if (name.find(".tmp.") != std::string::npos) temps.push_back(name);
  return temps;
}

std::string Joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += n + " ";
  return s;
}

// dtgcal ARGS in a child whose SIGINT and SIGTERM have their default actions (a child of a
// non-interactive shell would ignore SIGINT), its output to files in `d`.
pid_t Spawn(const std::vector<std::string>& args, const ScratchDir& d,
            const std::string& pause_ms = "") {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork");
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (!pause_ms.empty()) ::setenv("DTGCAL_TEST_OUTPUT_PAUSE_MS", pause_ms.c_str(), 1);
    const int out = ::open(d.File("child.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(d.File("child.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(err, STDERR_FILENO);
    hw::test::ExecDtgcal(args);
  }
  return pid;
}

// Polls (every millisecond, for at most `timeout_s`) until `ready` or the child has exited.
// True when `ready` held while the child was still running.
bool WaitUntil(pid_t pid, const std::function<bool()>& ready, double timeout_s = 120.0) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    siginfo_t info{};
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        info.si_pid == pid)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// Waits for the child (bounded; SIGKILL after the bound) and returns its raw wait status.
int Reap(pid_t pid, double timeout_s = 120.0) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status;
}

bool HasTemp(const ScratchDir& d, const std::string& target) {
  for (const std::string& t : TempFiles(d))
    if (t.rfind(target + ".tmp.", 0) == 0) return true;
  return false;
}

// The outputs of an uninterrupted run, to compare with.
struct Reference {
  ScratchDir dir;
  std::vector<std::string> contents;
};

const Reference& CompleteRun() {
  static const std::unique_ptr<Reference> r = [] {
    auto ref = std::make_unique<Reference>();
    const test::CommandResult run = RunDtgcal(SimulateArgs(BigPlan(ref->dir), ref->dir));
    if (run.exit_code != 0) throw std::runtime_error("reference simulate failed: " + run.err);
    for (const std::string& t : kTargets) ref->contents.push_back(ReadFile(ref->dir.File(t)));
    return ref;
  }();
  return *r;
}

// The targets hold "old" contents; `signal` is sent once `ready` holds (the child still running).
// Afterwards: no temporary file, and every target either complete (the reference bytes) or, all of
// them, still old; the process ended by the signal (or, had it finished first, with 0).
void ExpectAllOrNone(int signal, const std::function<bool(const ScratchDir&)>& ready,
                     const std::string& pause_ms = "") {
  const Reference& ref = CompleteRun();
  ScratchDir d;
  const std::string plan = BigPlan(d);
  for (const std::string& t : kTargets) d.Write(t, "old " + t + "\n");
  const pid_t pid = Spawn(SimulateArgs(plan, d), d, pause_ms);
  const bool caught = WaitUntil(pid, [&] { return ready(d); });
  ::kill(pid, signal);
  const int status = Reap(pid);
  EXPECT_TRUE(caught) << "the command ended before it could be interrupted: "
                      << ReadFile(d.File("child.err"));
  if (caught) {
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal)
        << "status " << status << ": the process should still die of signal " << signal;
  }
  EXPECT_TRUE(TempFiles(d).empty()) << "left behind: " << Joined(TempFiles(d));
  int complete = 0, old = 0;
  for (std::size_t k = 0; k < kTargets.size(); ++k) {
    const std::string now = ReadFile(d.File(kTargets[k]));
    if (now == ref.contents[k]) ++complete;
    if (now == "old " + kTargets[k] + "\n") ++old;
  }
  EXPECT_TRUE(complete == 3 || old == 3)
      << complete << " target(s) complete and " << old << " unchanged of 3: a partial set";
}

TEST(InterruptedOutputs, SigtermWhileTheSamplesAreWrittenChangesNoTarget) {
  ExpectAllOrNone(SIGTERM, [](const ScratchDir& d) { return HasTemp(d, "s.csv"); });
}

TEST(InterruptedOutputs, SigintWhileTheSamplesAreWrittenChangesNoTarget) {
  ExpectAllOrNone(SIGINT, [](const ScratchDir& d) { return HasTemp(d, "s.csv"); });
}

// Every temporary file written and fsynced, the renames not begun (the test-only pause of
// dtg/output_set.cc): the one state in which all three temporary files exist at once.
TEST(InterruptedOutputs, SigtermBeforeTheRenamesChangesNoTarget) {
  ExpectAllOrNone(
      SIGTERM,
      [](const ScratchDir& d) {
        for (const std::string& t : kTargets)
          if (!HasTemp(d, t)) return false;
        return true;
      },
      "30000");
}

TEST(InterruptedOutputs, KillNineLeavesTemporariesTheNextRunSweepsSparingALiveProcess) {
  ScratchDir d;
  const std::string plan = BigPlan(d);
  const pid_t pid = Spawn(SimulateArgs(plan, d), d);
  ASSERT_TRUE(WaitUntil(pid, [&] { return HasTemp(d, "s.csv"); })) << ReadFile(d.File("child.err"));
  ::kill(pid, SIGKILL);
  Reap(pid);
  const std::string dead = std::to_string(pid);
  // The writer's name: TARGET.tmp.PID-START (its start time tells a reused PID).
  auto temps_of_dead = [&](const std::string& target) {
    std::vector<std::string> found;
    for (const std::string& name : TempFiles(d))
      if (name.rfind(target + ".tmp." + dead + "-", 0) == 0) found.push_back(name);
    return found;
  };
  ASSERT_EQ(temps_of_dead("s.csv").size(), 1u) << Joined(TempFiles(d));

  // A live process's temporary file of the same target, names not of the form, another target's.
  const pid_t alive = ::fork();
  if (alive == 0) {
    for (;;) ::pause();
  }
  const std::string live_temp = "s.csv.tmp." + std::to_string(alive);
  d.Write(live_temp, "a live writer's bytes\n");
  d.Write("s.csv.tmp.12ab", "not a PID\n");
  d.Write("other.csv.tmp." + dead, "not a target of the run\n");

  const test::CommandResult again =
      RunDtgcal({"simulate", "--plan", test::kShippedPlan, "--gyro", test::kShippedGyro, "--lat",
                 "55.75", "--csv", d.File("m.csv"), "--truth-json", d.File("t.json"),
                 "--samples-out", d.File("s.csv")});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  for (const std::string& t : kTargets) {
    EXPECT_TRUE(temps_of_dead(t).empty()) << t << ": the stale file stays";
    EXPECT_TRUE(FileExists(d.File(t)));
  }
  EXPECT_EQ(ReadFile(d.File(live_temp)), "a live writer's bytes\n");
  EXPECT_TRUE(FileExists(d.File("s.csv.tmp.12ab")));
  EXPECT_TRUE(FileExists(d.File("other.csv.tmp." + dead)));
  ::kill(alive, SIGKILL);
  ::waitpid(alive, nullptr, 0);
}

// Expects no file named `-` in the working directory afterwards (and removes one the command
// made, so that a failing run does not spoil the next).
class NoDashFile {
 public:
  NoDashFile() : there_before_(FileExists("-")) {}
  ~NoDashFile() {
    if (there_before_) return;
    EXPECT_FALSE(FileExists("-")) << "a file named '-' was written";
    std::remove("-");
  }

 private:
  bool there_before_;
};

TEST(StandardOutput, DashCarriesTheJsonAndNothingElse) {
  const NoDashFile no_dash;
  ScratchDir d;
  const std::vector<std::string> solve = {"solve", test::kExampleCsv, "--lat", "55.75", "--json"};
  std::vector<std::string> to_file = solve, to_stdout = solve;
  to_file.push_back(d.File("r.json"));
  to_stdout.push_back("-");
  ASSERT_EQ(RunDtgcal(to_file).exit_code, 0);
  const test::CommandResult r = RunDtgcal(to_stdout);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, ReadFile(d.File("r.json")));
  EXPECT_NE(r.err.find("Kx"), std::string::npos) << "the table goes to standard error:\n" << r.err;
}

TEST(StandardOutput, DashForOneOfSeveralOutputs) {
  const NoDashFile no_dash;
  ScratchDir d;
  const std::vector<std::string> base = {
      "simulate", "--plan", test::kShippedPlan, "--gyro",         test::kShippedGyro,
      "--lat",    "55.75",  "--truth-json",     d.File("t.json"), "--csv"};
  std::vector<std::string> to_file = base, to_stdout = base;
  to_file.push_back(d.File("m.csv"));
  to_stdout.push_back("-");
  ASSERT_EQ(RunDtgcal(to_file).exit_code, 0);
  const test::CommandResult r = RunDtgcal(to_stdout);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, ReadFile(d.File("m.csv")));
}

void ExpectRefused(const std::vector<std::string>& args, const std::string& id) {
  const test::CommandResult r = RunDtgcal(args);
  std::string line;
  for (const std::string& a : args) line += a + " ";
  EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.err;
  EXPECT_NE(r.err.find("[" + id + "]"), std::string::npos) << line << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << line << "\n" << r.out;
}

TEST(StandardOutput, TwoOutputsOrADirectoryOrAnArchiveAreRefused) {
  const NoDashFile no_dash;
  ScratchDir d;
  ExpectRefused({"simulate", "--plan", test::kShippedPlan, "--gyro", test::kShippedGyro, "--lat",
                 "55.75", "--csv", "-", "--truth-json", "-"},
                "request.output-clash");
  ExpectRefused({"simulate", "--plan", test::kShippedPlan, "--gyro", test::kShippedGyro, "--lat",
                 "55.75", "--csv", "-", "--samples-out", "/dev/fd/1"},
                "request.output-clash");
  ExpectRefused({"report", d.File("a.db"), "--session", "s", "--out", "-"}, "request.out_dir");
  ExpectRefused({"certify", "--archive", d.File("a.db"), "--report", "-"}, "request.out_dir");
  ExpectRefused({"certify", "--archive", "-"}, "request.archive");
  ExpectRefused({"run", "--archive", "-"}, "request.archive");
  d.Write("study.yaml", "format: dtg-study/1\n");
  ExpectRefused({"study", "run", d.File("study.yaml"), "--out", "-"}, "request.out");
  ExpectRefused({"allan", d.File("raw.csv"), "--plot", "-"}, "request.plot");
  EXPECT_FALSE(FileExists(d.File("a.db")));
}

}  // namespace
}  // namespace dtg
