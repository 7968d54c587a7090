// The two-axis stand as the sequencer sees it (docs/physics.md section 2 and 6): a frame turning
// about the horizontal axis xi (angle theta) and a platform turning about its own axis z (angle
// phi), each indexed and locked by a Geneva drive in steps of 45 deg and read back by microswitches
// as a position code.
//
// The indices and the position code are the core's (dtg/stand_geometry.h), shared with plans and
// plan search.
//
// Moving is protected: only SafetyGuard (hw/safety_guard.h) may command a motion, so the
// safety rule (no xi motion with the loop closed or the drive on) has one place that no code path
// can bypass; the compiler enforces it.
#pragma once

#include <string>

#include "dtg/stand_geometry.h"  // indices, PositionCode: the geometry plans share

namespace dtg::hw {

enum class StandAxis { kXi, kZ };      // xi: frame (theta); z: platform (phi)
const char* AxisName(StandAxis axis);  // "XI", "Z"

enum class MotorState { kIdle, kMoving, kStalled };
const char* MotorStateName(MotorState state);

class Stand {
 public:
  virtual ~Stand() = default;
  // Microswitch code of both axes as read now.
  virtual PositionCode ReadPositionCode() = 0;
  // True when both Geneva drives are locked (no motion possible under load).
  virtual bool Locked() = 0;
  virtual MotorState Motor(StandAxis axis) = 0;

 protected:
  friend class SafetyGuard;
  // Moves `axis` to `index` and returns once the motion has ended and the drive is locked, or
  // throws dtg::Error (hardware) when the motor stalls or the device reports a fault. Does not
  // check the position code: the guard does, independently.
  virtual void Move(StandAxis axis, int index) = 0;
};

}  // namespace dtg::hw
