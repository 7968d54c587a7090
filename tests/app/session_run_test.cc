// Session runs in process (dtg/app/session_run.h): the hooks are called, a stop request leaves
// the session resumable, and the resume completes it.
#include "dtg/app/session_run.h"

#include <gtest/gtest.h>

#include <atomic>

#include "dtg/hw/archive/archive.h"
#include "support/test_support.h"

namespace dtg::app {
namespace {

RunOptions FirstOrderRun(const test::ScratchDir& dir) {
  RunOptions o;
  o.sim_model = "first-order";
  o.archive = dir.File("archive.db");
  o.session = "s1";
  return o;
}

TEST(SessionRun, HooksAreCalledAroundTheSequence) {
  test::ScratchDir dir;
  int begun = 0, ended = 0, progress = 0;
  RunHooks hooks;
  hooks.progress = [&](const hw::SequencerProgress&) { ++progress; };
  hooks.begin_sequence = [&]() -> const std::atomic<bool>* {
    ++begun;
    return nullptr;
  };
  hooks.end_sequence = [&] { ++ended; };
  const RunStatus s = RunSession(FirstOrderRun(dir), hooks);
  EXPECT_EQ(s.outcome, RunOutcome::kComplete);
  EXPECT_EQ(s.session_name, "s1");
  EXPECT_EQ(begun, 1);
  EXPECT_EQ(ended, 1);
  EXPECT_GT(progress, 0);
  EXPECT_EQ(s.report.skipped, 0);
  EXPECT_GT(s.report.measured, 0);
}

TEST(SessionRun, AStopRequestLeavesTheSessionResumableAndTheResumeCompletesIt) {
  test::ScratchDir dir;
  const RunOptions o = FirstOrderRun(dir);
  std::atomic<bool> stop{false};
  int positions_started = 0;
  RunHooks hooks;
  hooks.begin_sequence = [&] { return &stop; };
  // Stop once the second position starts moving.
  hooks.progress = [&](const hw::SequencerProgress& p) {
    if (p.phase == "moving" && p.fraction == 0.0 && ++positions_started == 2) stop.store(true);
  };
  const RunStatus interrupted = RunSession(o, hooks);
  EXPECT_EQ(interrupted.outcome, RunOutcome::kInterrupted);
  {
    hw::Archive archive(o.archive, false);
    EXPECT_EQ(archive.FindSession("s1")->state, "interrupted");
  }

  RunOptions resume;
  resume.archive = o.archive;
  resume.resume = "s1";
  const RunStatus resumed = RunSession(resume);
  EXPECT_EQ(resumed.outcome, RunOutcome::kComplete);
  EXPECT_GT(resumed.report.measured, 0);
  hw::Archive archive(o.archive, false);
  EXPECT_EQ(archive.FindSession("s1")->state, "complete");
  EXPECT_EQ(RunSession(resume).outcome, RunOutcome::kAlreadyComplete);
}

}  // namespace
}  // namespace dtg::app
