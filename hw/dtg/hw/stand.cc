#include "dtg/hw/stand.h"

namespace dtg::hw {

const char* AxisName(StandAxis axis) { return axis == StandAxis::kXi ? "XI" : "Z"; }

const char* MotorStateName(MotorState state) {
  switch (state) {
    case MotorState::kIdle:
      return "IDLE";
    case MotorState::kMoving:
      return "MOVING";
    case MotorState::kStalled:
      return "STALLED";
  }
  return "?";
}

}  // namespace dtg::hw
