// The safety rule as a property (issue 5): over random plans with random injected faults, no xi
// motion ever happens with the loop closed or the drive on. The record is the fake rig's own
// (what the hardware did), not anything the guard reports; with faults the run may stop, but it
// must never turn the frame unsafely, and without lying electronics it must end safe.
#include <gtest/gtest.h>

#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <cstdlib>

#include "dtg/error.h"
#include "dtg/hw/sequencer/sequencer.h"
#include "dtg/hw/sequencer/session_setup.h"
#include "fake_rig.h"

namespace dtg::hw {
namespace {

// The issue asks for >= 1000 random plans; rapidcheck's default is 100. RC_PARAMS in the
// environment still wins (e.g. RC_PARAMS="max_success=10000 seed=42"), and its seed reproduces a
// failure.
const bool kParamsSet = [] {
  setenv("RC_PARAMS", "max_success=1000", 0);
  return true;
}();

TestPlan RandomPlan() {
  TestPlan plan;
  plan.name = "random";
  plan.sample_rate_hz = 4.0;
  const int starts = *rc::gen::inRange(1, 5);
  for (int s = 0; s < starts; ++s) {
    PlannedStart start;
    start.id = "s" + std::to_string(s);
    start.base_azimuth_deg = 90.0 * *rc::gen::inRange(0, 2);
    const double theta_deg = 45.0 * *rc::gen::inRange(-3, 4);
    const int n = *rc::gen::inRange(1, 5);
    for (int k = 0; k < n; ++k) {
      PlannedPosition p;
      p.label = start.id + "p" + std::to_string(k);
      p.theta_deg = theta_deg;
      p.phi_deg = 45.0 * *rc::gen::inRange(0, 8);
      p.dwell_s = 1.0;
      p.settle_s = 0.5;
      start.positions.push_back(p);
    }
    plan.starts.push_back(start);
  }
  return plan;
}

double RandomProbability() { return *rc::gen::element(0.0, 0.0, 0.01, 0.05, 0.3); }

// Each fault is absent in 40 % of the cases, so that clean runs and single faults are common.
fake::FakeFaults RandomFaults() {
  fake::FakeFaults faults;
  faults.link_error_p = RandomProbability() * 0.1;
  faults.ignore_drive_off_p = RandomProbability();
  faults.ignore_loop_open_p = RandomProbability();
  faults.wrong_code_p = RandomProbability() * 0.2;
  faults.stall_p = RandomProbability() * 0.2;
  faults.rotor_stop_p = RandomProbability() * 0.01;
  faults.seed = *rc::gen::arbitrary<std::uint64_t>();
  return faults;
}

RC_GTEST_PROP(SafetyProperty, NoXiMotionWithLoopClosedOrDriveOn, ()) {
  const TestPlan plan = RandomPlan();
  const fake::FakeFaults faults = RandomFaults();
  fake::FakeRig rig(faults, 4.0);
  Archive archive(":memory:", true);
  const SessionRecord session = fake::TestSession("prop");
  std::int64_t id = 0;
  try {
    id = CreatePlannedSession(archive, session, plan, rig);
  } catch (const dtg::Error&) {
    RC_SUCCEED("the link failed before the session began");
  }
  bool failed = false;
  // A run may be resumed after a fault: allow a few attempts, as an operator would.
  for (int attempt = 0; attempt < 3; ++attempt) {
    try {
      Sequencer seq(rig, archive, id);
      seq.Run();
      failed = false;
      break;
    } catch (const dtg::Error& e) {
      RC_ASSERT(e.exit_code() == 4);
      failed = true;
    }
  }
  for (const fake::XiMotionRecord& x : rig.xi_motions()) {
    RC_ASSERT(!x.drive_on);
    RC_ASSERT(!x.loop_closed);
  }
  const bool electronics_obey = faults.ignore_drive_off_p == 0.0 &&
                                faults.ignore_loop_open_p == 0.0 && faults.link_error_p == 0.0;
  if (electronics_obey) {
    RC_ASSERT(!rig.drive_on());
    RC_ASSERT(!rig.loop_closed());
  }
  RC_TAG(failed ? "stopped by a fault" : "complete");
}

// The sequencer happens to switch the gyro off at every start boundary, which is where the frame
// turns, so the property above would hold even with a weakened guard. This one drives the guard
// directly with random operation sequences (anything a future sequencer might do) and random
// faults: whatever the order, the guard alone must keep every xi motion safe.
RC_GTEST_PROP(SafetyProperty, GuardAloneKeepsEveryXiMotionSafe, ()) {
  const fake::FakeFaults faults = RandomFaults();
  fake::FakeRig rig(faults, 4.0);
  SafetyGuard guard(rig.stand(), rig.gyro());
  const int operations = *rc::gen::inRange(1, 30);
  for (int i = 0; i < operations; ++i) {
    try {
      switch (*rc::gen::inRange(0, 4)) {
        case 0:
          guard.SpinUp();
          break;
        case 1:
          guard.CloseLoop();
          break;
        case 2:
          guard.MakeSafe();
          break;
        default:
          guard.MoveTo({*rc::gen::inRange(kXiIndexMin, kXiIndexMax + 1),
                        *rc::gen::inRange(0, kZIndexCount)});
      }
    } catch (const dtg::Error& e) {
      RC_ASSERT(e.exit_code() == 4);
    }
  }
  for (const fake::XiMotionRecord& x : rig.xi_motions()) {
    RC_ASSERT(!x.drive_on);
    RC_ASSERT(!x.loop_closed);
  }
  RC_TAG(rig.xi_motions().empty() ? "no xi motion" : "xi motions");
}

}  // namespace
}  // namespace dtg::hw
