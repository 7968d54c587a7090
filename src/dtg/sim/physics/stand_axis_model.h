// One axis of the stand (docs/physics.md section 13): a DC motor with a 250:1 gearbox turns the
// crank of an 8-slot Geneva drive (src/dtg/sim/physics/geneva_drive.h); the cross carries the frame
// (xi) or the platform (z). Between strokes the locking disc holds the cross; a microswitch cam
// every 45 deg reports the index as a code while the cross is locked.
//
// Motor: first order, crank rate r with r' = (dir r_nominal - r) / tau_motor when powered
// (dir = +1 / -1) and r' = -r / tau_brake when switched off (windings shorted), integrated
// exactly over each step. r_nominal = 22 deg/s at the crank (seed), i.e. 5500 deg/s at the motor.
//
// The stand's controller (its firmware) moves to an index by running the motor towards it and
// switching it off when the microswitch code shows the target; the crank then coasts a fraction
// of a degree into the 225 deg dwell, where the cross stays locked.
#pragma once

#include "dtg/sim/physics/geneva_drive.h"
#include "dtg/sim/physics/physics_constants.h"

namespace dtg::sim::physics {

class StandAxisModel {
 public:
  static constexpr int kNoCode = -1;  // microswitch reading between positions

  StandAxisModel(const StandConstants& c, int initial_index);

  // Raw motor command: +1, -1 or 0 (off). Cancels a MoveToIndex in progress.
  void SetMotor(int direction);
  // Runs towards `index` and stops there, locked.
  void MoveToIndex(int index);
  // A jammed gearbox (fault injection): the motor turns nothing.
  void SetJammed(bool jammed) { jammed_ = jammed; }

  void Step(double dt_s);

  double Angle_rad() const { return angle_rad_; }             // 45 deg x index when locked
  double MeanRate_rad_s() const { return mean_rate_rad_s_; }  // over the last step
  bool Locked() const { return geneva_.Locked(crank_rad_); }
  // Index of the nearest position (exact while locked).
  int Index() const;
  // Microswitch code: index modulo the slot count while locked, kNoCode otherwise.
  int PositionCode() const;
  bool MotorOn() const { return direction_ != 0; }
  bool Moving() const { return MotorOn() || crank_rate_rad_s_ != 0.0; }
  bool MoveDone() const { return !target_active_ && !Moving(); }
  int LockEvents() const { return lock_events_; }
  double crank_rad() const { return crank_rad_; }
  const GenevaDrive& geneva() const { return geneva_; }

 private:
  StandConstants c_;
  GenevaDrive geneva_;
  double crank_rad_;
  double crank_rate_rad_s_ = 0.0;
  double angle_rad_;
  double mean_rate_rad_s_ = 0.0;
  int direction_ = 0;
  bool target_active_ = false;
  int target_index_ = 0;
  bool jammed_ = false;
  int lock_events_ = 0;
};

}  // namespace dtg::sim::physics
