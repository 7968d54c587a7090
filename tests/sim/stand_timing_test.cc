// The stand-time model's defaults (dtg/stand_time.h, in the core so that plan search need not link
// the hardware module) are the simulated stand's: one 45 deg Geneva step is one crank turn at the
// dynamic model's crank rate, and the spin-up is its drive's. Written twice by design (the core
// cannot depend on the simulator), so checked here against the physics constants.
#include <gtest/gtest.h>

#include "dtg/sim/physics/physics_constants.h"
#include "dtg/stand_time.h"

namespace dtg {
namespace {

TEST(StandTiming, DefaultsAreTheSimulatedStands) {
  const StandTiming t;
  EXPECT_DOUBLE_EQ(t.index_step_s, 360.0 / sim::physics::StandConstants{}.crank_rate_deg_s);
  EXPECT_DOUBLE_EQ(t.spin_up_s, sim::physics::DriveConstants{}.spin_up_s);
  EXPECT_EQ(t.base_turn_s, 0.0);
}

}  // namespace
}  // namespace dtg
