// The order in which a test plan is executed (issue 5: "orders the plan to minimise gyro restarts
// and travel").
//
// Restarts: every plan start is one turn-on of the gyro and the safety rule forces one more
// wherever the frame turns (xi), so the plan's starts fix the number of restarts; the ordering
// keeps the positions of a start together (never splitting one start over two turn-ons) and
// visits starts of the same base azimuth together (a base turn is an operator action).
// Travel: starts are chained greedily by (base turns, xi steps) from the current position, and
// inside a start the platform visits its positions by nearest neighbour on the 8-slot circle.
// A plan with `order: as-written` (TestPlan::keep_order, e.g. an optimised plan whose order within
// a start is chosen against drift) is executed exactly as written.
#pragma once

#include <string>
#include <vector>

#include "dtg/plan.h"
#include "dtg/stand_geometry.h"
#include "dtg/stand_timing.h"
#include "dtg/stand_visit.h"

namespace dtg {

// A visit as the sequencer executes it: with the position code it must read and the samples it
// plans there (dwell x the plan's rate).
struct ExecutionStep : StandVisit {
  PositionCode code;  // target position code
  long planned_samples = 0;
};

// The step of a visit: its target position code from its angles (throws dtg::Error, bad input,
// when an angle is off the 45 deg grid or out of range) and the samples planned there.
ExecutionStep ExecutionStepAt(const StandVisit& visit, long planned_samples);

// Throws dtg::Error (bad input) when an angle is off the 45 deg grid or out of range.
std::vector<ExecutionStep> OrderPlan(const TestPlan& plan, const PositionCode& from,
                                     double from_base_azimuth_deg);

// Predicted device time of executing `steps` from `from`, s: StandTimeOfSteps (stand_time.h) from
// the first step's base azimuth.
double PlannedDuration_s(const std::vector<ExecutionStep>& steps, const PositionCode& from,
                         const StandTiming& timing);

}  // namespace dtg
