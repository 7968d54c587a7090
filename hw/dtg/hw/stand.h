// The two-axis stand as the sequencer sees it (docs/physics.md section 2 and 6): a frame turning
// about the horizontal axis xi (angle theta) and a platform turning about its own axis z (angle
// phi), each indexed and locked by a Geneva drive in steps of 45 deg and read back by microswitches
// as a position code.
//
// Index convention: angle_deg = 45 * index. The frame index lies in [-3, 3] (range +-165 deg);
// the platform index in [0, 7] (phi = 0, 45, ..., 315 deg; the platform turns without a stop).
//
// Moving is protected: only SafetyGuard (hw/safety_guard.h) may command a motion, so the
// safety rule (no xi motion with the loop closed or the drive on) has one place that no code path
// can bypass; the compiler enforces it.
#pragma once

#include <string>

namespace dtg::hw {

enum class StandAxis { kXi, kZ };      // xi: frame (theta); z: platform (phi)
const char* AxisName(StandAxis axis);  // "XI", "Z"

constexpr double kIndexStep_deg = 45.0;
constexpr int kXiIndexMin = -3, kXiIndexMax = 3;
constexpr int kZIndexCount = 8;

// Microswitch reading of both axes.
struct PositionCode {
  int xi_index = 0;
  int z_index = 0;
  bool operator==(const PositionCode& o) const {
    return xi_index == o.xi_index && z_index == o.z_index;
  }
  bool operator!=(const PositionCode& o) const { return !(*this == o); }
};
std::string ToString(const PositionCode& code);  // "xi=2 z=4"

enum class MotorState { kIdle, kMoving, kStalled };
const char* MotorStateName(MotorState state);

// Index of a plan angle; throws dtg::Error (bad input) when the angle is not a multiple of 45 deg
// or lies outside the axis range.
int XiIndexOfTheta(double theta_deg);
int ZIndexOfPhi(double phi_deg);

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
