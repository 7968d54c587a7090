// The sequencer on a scripted rig: order, one turn-on per start, every planned sample stored
// exactly once, resume after an interruption, faults stop it with the gyro safe.
#include <gtest/gtest.h>

#include <atomic>

#include "commit_counter.h"
#include "dtg/error.h"
#include "dtg/execution_plan.h"
#include "dtg/hw/sequencer/sequencer.h"
#include "dtg/hw/sequencer/session_setup.h"
#include "fake_rig.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

TestPlan EightPositionPlan(double dwell_s = 2.0, double settle_s = 1.0) {
  return test::EightPositionTestPlan(10.0, dwell_s, settle_s);
}

long StoredCompleteSamples(Archive& archive, std::int64_t session) {
  long n = 0;
  for (const PositionRecord& p : archive.Positions(session)) {
    const auto m = archive.CompleteMeasurementOf(p.id);
    if (m) n += m->samples;
  }
  return n;
}

TEST(ExecutionPlan, NearestNeighbourInsideStartsAndStartsByXiTravel) {
  TestPlan plan = EightPositionPlan();
  // Visit 2x first in the file, platform order scrambled: the planner starts from xi = 0.
  std::swap(plan.starts[0], plan.starts[1]);
  std::swap(plan.starts[1].positions[1], plan.starts[1].positions[3]);
  const std::vector<ExecutionStep> steps = OrderPlan(plan, {0, 0}, 0.0);
  ASSERT_EQ(steps.size(), 8u);
  std::string order;
  for (const ExecutionStep& s : steps) order += s.label + " ";
  // Ties go to the plan's order (1D before 1B); the second start begins where the first ended.
  EXPECT_EQ(order, "1A 1D 1C 1B 2B 2A 2D 2C ");
  // 6 platform steps of 2 slots and one xi step of 2 slots: 14 index steps, 2 spin-ups.
  const RigTiming timing{1.0, 10.0};
  EXPECT_DOUBLE_EQ(PlannedDuration_s(steps, {0, 0}, timing), 14 * 1.0 + 2 * 10.0 + 8 * 3.0);
  EXPECT_EQ(ZSteps(7, 1), 2);
  EXPECT_THROW(XiIndexOfTheta(30.0), dtg::Error);
  EXPECT_THROW(XiIndexOfTheta(180.0), dtg::Error);
}

TEST(Sequencer, CompletesWithEverySampleOnceAndOneTurnOnPerStart) {
  dtg::test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  fake::FakeRig rig({});
  const std::int64_t id =
      CreatePlannedSession(archive, fake::TestSession("s"), EightPositionPlan(), rig);
  Sequencer seq(rig, archive, id);
  const SequencerReport r = seq.Run();
  EXPECT_EQ(r.outcome, SequencerOutcome::kComplete);
  EXPECT_EQ(r.measured, 8);
  EXPECT_EQ(StoredCompleteSamples(archive, id), 8 * 20);
  EXPECT_EQ(rig.spin_ups(), 2);
  ASSERT_EQ(rig.xi_motions().size(), 1u);
  EXPECT_FALSE(rig.xi_motions()[0].drive_on);
  EXPECT_FALSE(rig.xi_motions()[0].loop_closed);
  EXPECT_FALSE(rig.drive_on());
  EXPECT_FALSE(rig.loop_closed());
  EXPECT_EQ(archive.FindSession("s")->state, "complete");
  EXPECT_GT(r.actual_s, 0.0);
}

struct BacklogRun {
  int commits = 0, rows = 0;
  long samples = 0;
  bool contiguous = true;  // every complete measurement holds seq first..first+N-1, once each
};

// The eight-position plan at 10 Hz, dwell 2 s: 20 samples (two 1 s chunks of 10) per position.
BacklogRun RunWithBacklog(std::size_t backlog, std::size_t max_chunks_per_commit) {
  dtg::test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  fake::FakeRig rig({});
  rig.backlog = backlog;
  const std::int64_t id =
      CreatePlannedSession(archive, fake::TestSession("s"), EightPositionPlan(), rig);
  SequencerOptions options;
  options.max_chunks_per_commit = max_chunks_per_commit;
  probe::ChunkCommitCounter counter(archive.sqlite_db());
  Sequencer seq(rig, archive, id, options);
  EXPECT_EQ(seq.Run().outcome, SequencerOutcome::kComplete);
  BacklogRun r{counter.commits(), counter.rows(), StoredCompleteSamples(archive, id)};
  for (const PositionRecord& p : archive.Positions(id)) {
    const std::vector<CurrentSample> s = archive.Samples(archive.CompleteMeasurementOf(p.id)->id);
    for (std::size_t i = 1; i < s.size(); ++i) r.contiguous &= s[i].seq == s[0].seq + i;
  }
  return r;
}

TEST(Sequencer, ABacklogIsCommittedTogetherWithEverySampleOnce) {
  // Device not ahead: one commit per chunk, 8 positions x 2 chunks.
  const BacklogRun none = RunWithBacklog(0, 60);
  EXPECT_EQ(none.commits, 16);
  EXPECT_EQ(none.rows, 16);
  // Device far ahead: both chunks of a position in one commit, still one row per chunk.
  const BacklogRun far = RunWithBacklog(1000, 60);
  EXPECT_EQ(far.commits, 8);
  EXPECT_EQ(far.rows, 16);
  // 7 samples ahead: 17 arrive, one whole chunk is stored and the other 7 are fetched again.
  const BacklogRun partial = RunWithBacklog(7, 60);
  EXPECT_EQ(partial.commits, 16);
  EXPECT_EQ(partial.rows, 16);
  // A batch is bounded: one chunk per commit when so configured.
  const BacklogRun bounded = RunWithBacklog(1000, 1);
  EXPECT_EQ(bounded.commits, 16);
  for (const BacklogRun& r : {none, far, partial, bounded}) {
    EXPECT_EQ(r.samples, 8 * 20);
    EXPECT_TRUE(r.contiguous);
  }
}

TEST(Sequencer, StopLeavesGyroSafeAndResumeCompletesWithoutNeedlessRepeats) {
  dtg::test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  fake::FakeRig rig({});
  const std::int64_t id =
      CreatePlannedSession(archive, fake::TestSession("s"), EightPositionPlan(), rig);
  std::atomic<bool> stop{false};
  // Stop while sampling the 6th position (2B: 2A complete, its partner 2C not).
  Sequencer first(
      rig, archive, id, {},
      [&stop](const SequencerProgress& p) {
        if (p.position == 6 && p.phase == "sampling") stop = true;
      },
      &stop);
  EXPECT_EQ(first.Run().outcome, SequencerOutcome::kInterrupted);
  EXPECT_FALSE(rig.drive_on());
  EXPECT_FALSE(rig.loop_closed());
  EXPECT_EQ(archive.FindSession("s")->state, "interrupted");

  Sequencer second(rig, archive, id);
  const SequencerReport r = second.Run();
  EXPECT_EQ(r.outcome, SequencerOutcome::kComplete);
  // 1A..1D stay; 2B..2D are new; 2A is measured again to share a turn-on with 2C.
  EXPECT_EQ(r.skipped, 4);
  EXPECT_EQ(r.measured, 4);
  EXPECT_EQ(r.remeasured, 1);
  EXPECT_EQ(StoredCompleteSamples(archive, id), 8 * 20);
  for (const PositionRecord& p : archive.Positions(id)) {
    const auto m = archive.CompleteMeasurementOf(p.id);
    ASSERT_TRUE(m) << p.label;
    EXPECT_EQ(m->samples, p.planned_samples) << p.label;
    EXPECT_EQ(m->turn_on, p.label[0] == '1' ? "s1" : "s2.2") << p.label;
  }
  for (const fake::XiMotionRecord& x : rig.xi_motions()) EXPECT_FALSE(x.drive_on || x.loop_closed);
}

TEST(Sequencer, WrongPositionCodeStopsWithGyroSafeAndEvent) {
  dtg::test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  fake::FakeFaults faults;
  faults.wrong_code_p = 1.0;
  fake::FakeRig rig(faults);
  const std::int64_t id =
      CreatePlannedSession(archive, fake::TestSession("s"), EightPositionPlan(), rig);
  Sequencer seq(rig, archive, id);
  try {
    seq.Run();
    FAIL() << "a wrong position code was accepted";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.exit_code(), 4);
    EXPECT_EQ(e.id(), "hw.position-code");
  }
  EXPECT_FALSE(rig.drive_on());
  EXPECT_FALSE(rig.loop_closed());
  EXPECT_EQ(archive.FindSession("s")->state, "failed");
  bool logged = false;
  for (const EventRecord& e : archive.Events(id))
    logged |= e.kind == "fault" && e.message.find("position code") != std::string::npos;
  EXPECT_TRUE(logged);
}

TEST(Sequencer, IgnoredDriveOffMakesTheGuardRefuse) {
  dtg::test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  fake::FakeFaults faults;
  faults.ignore_drive_off_p = 1.0;
  fake::FakeRig rig(faults);
  const std::int64_t id =
      CreatePlannedSession(archive, fake::TestSession("s"), EightPositionPlan(), rig);
  Sequencer seq(rig, archive, id);
  EXPECT_THROW(seq.Run(), dtg::Error);
  for (const fake::XiMotionRecord& x : rig.xi_motions()) EXPECT_FALSE(x.drive_on || x.loop_closed);
}

}  // namespace
}  // namespace dtg::hw
