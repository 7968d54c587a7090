// The stand time of a plan, computed once (issue 15, item 2): `dtgcal plan`, `plan optimize`,
// the sequencer's planned duration (session set-up, progress) and `certify` all call this.
//
// A plan is executed in the order of OrderPlan (dtg/execution_plan.h). Walking those steps from the
// stand's position code `from`:
//   travel   = index_step_s x (xi steps + platform steps), one 45 deg Geneva step per slot; the
//              platform takes the shorter way round its 8-slot circle (ZSteps)
//   spin_up  = spin_up_s per start (a turn-on: the gyro is off for every frame move)
//   settle   = the plan's settle_s per position (the sequencer waits at least that long for
//              steady state, longer when the data are not yet steady)
//   dwell    = the plan's dwell_s per position
//   operator = base_turn_s per change of the base azimuth (the first azimuth is where the
//              session begins, so it costs nothing)
// The sum is the device time the sequencer spends, up to the steady-state detector's extra wait
// and the motors' run-up inside each step (tests/hw/stand_time_test.cc bounds the difference on
// the simulated stand).
#pragma once

#include <vector>

#include "dtg/execution_plan.h"
#include "dtg/plan.h"
#include "dtg/stand_geometry.h"
#include "dtg/stand_timing.h"

namespace dtg {

struct StandTimeSplit {
  double travel_s = 0.0, spin_up_s = 0.0, settle_s = 0.0, dwell_s = 0.0, operator_s = 0.0;
  int index_steps = 0, starts = 0, base_turns = 0;
  double Total_s() const { return travel_s + spin_up_s + settle_s + dwell_s + operator_s; }
};

// One phase of the time line: what the stand does from t0_s for duration_s.
struct TimeSegment {
  enum class Kind { kOperator, kTravel, kSpinUp, kSettle, kDwell } kind;
  double t0_s = 0.0, duration_s = 0.0;
  std::size_t step = 0;  // index into the steps
};

// The time of executing `steps` (in that order) from `from` with base azimuth `from_azimuth_deg`;
// with `segments`, also its time line (base turn, travel, spin-up, settle, dwell per step).
StandTimeSplit StandTimeOfSteps(const std::vector<ExecutionStep>& steps, const PositionCode& from,
                                double from_azimuth_deg, const StandTiming& timing,
                                std::vector<TimeSegment>* segments = nullptr);

// A whole plan as the sequencer orders it, from the home position (xi = 0, z = 0) at the plan's
// first base azimuth. Throws dtg::Error (bad input) for angles off the 45 deg grid or theta out
// of the frame's travel, as OrderPlan does.
StandTimeSplit PlanStandTime(const TestPlan& plan, const StandTiming& timing = StandTiming{});

}  // namespace dtg
