// The firmware's stand control (hw/firmware/core/fw_stand.h) driving the physics model's Geneva
// axis (src/dtg/sim/physics/stand_axis_model.h) as the board would: the lock sensor and the
// microswitch code read from the model every 10 ms (the sampling interrupt), the motor switched
// by the direction the control step leaves. Every move ends locked at its target, and the move is
// reported done only once the braked motor has come to rest (what the safety rule needs: nothing
// may see the frame still while it turns). A jammed gearbox is a stall.
#include <gtest/gtest.h>

#include <cmath>

#include "dtg/sim/physics/physics_constants.h"
#include "dtg/sim/physics/stand_axis_model.h"

extern "C" {
#include "fw_stand.h"
}

namespace dtg::firmware {
namespace {

using sim::physics::StandAxisModel;
using sim::physics::StandConstants;

constexpr double kTick_s = 0.01;  // 100 Hz
constexpr int kPhysicsStepsPerTick = 10;

struct Rig {
  explicit Rig(int xi_index, int z_index)
      : axes{StandAxisModel(StandConstants{}, xi_index),
             StandAxisModel(StandConstants{}, z_index)} {
    fw_stand_inputs in = Inputs();
    fw_stand_init(&stand, 20000000ul, &in);
  }
  fw_stand_inputs Inputs() const {
    fw_stand_inputs in;
    for (int a = 0; a < 2; ++a) {
      in.locked[a] = axes[a].Locked();
      in.code[a] = static_cast<std::uint8_t>(axes[a].Locked() ? axes[a].PositionCode() : 0);
    }
    return in;
  }
  // One interrupt: read the sensors, the control step, the motors, 10 ms of physics. Returns
  // whether the frame (xi) turned in a step while the move was already reported done.
  bool Tick() {
    const fw_stand_inputs in = Inputs();
    fw_stand_tick(&stand, &in, 10000, 1);
    bool turned_while_done = false;
    for (int a = 0; a < 2; ++a) axes[a].SetMotor(stand.axis[a].direction);
    for (int k = 0; k < kPhysicsStepsPerTick; ++k) {
      for (int a = 0; a < 2; ++a) {
        axes[a].Step(kTick_s / kPhysicsStepsPerTick);
        if (stand.axis[a].phase == FW_AXIS_IDLE && axes[a].Moving()) turned_while_done = true;
      }
    }
    return turned_while_done;
  }
  // Moves one axis; the time until the control reports it done, s (-1: not within 200 s).
  double Move(int axis, int target, bool* turned_while_done) {
    fw_stand_move(&stand, static_cast<std::uint8_t>(axis), static_cast<std::int8_t>(target));
    for (int n = 1; n <= 20000; ++n) {
      if (Tick()) *turned_while_done = true;
      if (stand.axis[axis].phase != FW_AXIS_RUNNING && stand.axis[axis].phase != FW_AXIS_SETTLING)
        return n * kTick_s;
    }
    return -1.0;
  }
  StandAxisModel axes[2];
  fw_stand stand;
};

TEST(FirmwareStand, EveryMoveOfThePhysicalStandEndsLockedAtItsTarget) {
  const double step_s = 360.0 / StandConstants{}.crank_rate_deg_s;
  Rig rig(0, 0);
  bool turned_while_done = false;
  for (int from = -3; from <= 3; ++from)
    for (int to = -3; to <= 3; ++to) {
      ASSERT_GT(rig.Move(FW_XI, from, &turned_while_done), 0.0);
      const double t = rig.Move(FW_XI, to, &turned_while_done);
      EXPECT_EQ(rig.stand.axis[FW_XI].phase, FW_AXIS_IDLE);
      EXPECT_TRUE(rig.axes[FW_XI].Locked());
      EXPECT_EQ(rig.axes[FW_XI].Index(), to) << from << "->" << to;
      EXPECT_FALSE(rig.axes[FW_XI].Moving());
      // a crank turn per step, less the dwell's 225 deg of crank when it turns back from the
      // edge of the dwell where the last move stopped; the settling second; the motor's start
      if (to != from) {
        const double steps = std::abs(to - from);
        EXPECT_GE(t, (steps - 0.625) * step_s + 1.0) << from << "->" << to;
        EXPECT_LE(t, steps * step_s + 1.2) << from << "->" << to;
      }
    }
  for (int from = 0; from < 8; ++from)
    for (int to = 0; to < 8; ++to) {
      ASSERT_GT(rig.Move(FW_Z, from, &turned_while_done), 0.0);
      const int index0 = rig.axes[FW_Z].Index();
      ASSERT_GT(rig.Move(FW_Z, to, &turned_while_done), 0.0);
      EXPECT_EQ(rig.axes[FW_Z].PositionCode(), to);
      const int d = ((to - from) % 8 + 8) % 8;  // the short way round, +4 on a tie
      EXPECT_EQ(rig.axes[FW_Z].Index() - index0, d > 4 ? d - 8 : d) << from << "->" << to;
    }
  EXPECT_FALSE(turned_while_done);
}

TEST(FirmwareStand, AJammedGearboxStallsAfterTheStallTime) {
  Rig rig(0, 0);
  rig.axes[FW_Z].SetJammed(true);
  bool turned = false;
  const double t = rig.Move(FW_Z, 2, &turned);
  EXPECT_NEAR(t, 20.0, 0.02);
  EXPECT_EQ(rig.stand.axis[FW_Z].phase, FW_AXIS_STALLED);
  EXPECT_EQ(fw_stand_take_fault(&rig.stand, FW_Z), FW_FAULT_STALL);
  EXPECT_EQ(fw_stand_take_fault(&rig.stand, FW_Z), FW_FAULT_NONE);
  EXPECT_EQ(rig.stand.axis[FW_Z].direction, 0);
}

TEST(FirmwareStand, TheInterlockStopsTheFrameAtTheMotor) {
  Rig rig(0, 0);
  fw_stand_move(&rig.stand, FW_XI, 2);
  rig.Tick();
  ASSERT_NE(rig.stand.axis[FW_XI].direction, 0);
  const fw_stand_inputs in = rig.Inputs();
  fw_stand_tick(&rig.stand, &in, 10000, 0);  // the drive came on: the board says so
  EXPECT_EQ(rig.stand.axis[FW_XI].direction, 0);
  EXPECT_EQ(fw_stand_take_fault(&rig.stand, FW_XI), FW_FAULT_INTERLOCK);
}

}  // namespace
}  // namespace dtg::firmware
