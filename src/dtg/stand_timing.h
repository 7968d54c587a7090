// The stand's durations that the one stand-time model (dtg/stand_time.h) and the sequencer's
// planned duration (dtg/execution_plan.h) take.
#pragma once

namespace dtg {

// Durations the planner uses to predict a session's length, device seconds. The defaults are the
// simulated stand's (the dynamic model's constants, sim/physics/physics_constants.h: one 45 deg
// Geneva step is one crank turn at the crank rate of 22 deg/s; the drive spins up in 20 s;
// tests/sim check that they agree), which `run` and `certify` use by default, so that `dtgcal
// plan` predicts the time they spend; a real stand reports its own (hw::Rig::Timing).
struct StandTiming {
  double index_step_s = 360.0 / 22.0;  // one 45 deg Geneva step
  double spin_up_s = 20.0;             // drive on -> spun up
  double base_turn_s = 0.0;  // one turn of the base about the vertical (an operator's step)
};

}  // namespace dtg
