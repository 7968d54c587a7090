// The one place where the stand moves and the gyro's drive and loop are switched.
//
// The safety rule (docs/physics.md section 13): the GVK-6 precesses at most 6 deg/s, the Geneva
// drive turns the frame at up to 13.6 deg/s, so a rotation about xi with the loop closed drives the
// rotor onto its stop and loses the gyro. Before any xi motion the loop must be open and the
// drive off; rotations about z (the spin axis) need no such step.
//
// Stand::Move, GyroElectronics::SetDrive/SetLoop/WaitSpunUp are protected and befriend only this
// class, so no code path can move the stand or switch the gyro without passing the checks here.
// The check reads the state back from the electronics immediately before commanding an xi motion
// (it does not trust what it commanded: a command may have been lost or ignored), and the guard
// refuses, with dtg::Error (hardware, "hw.guard-refused"), rather than move unsafely.
#pragma once

#include <functional>
#include <string>

#include "dtg/hw/gyro_electronics.h"
#include "dtg/hw/stand.h"

namespace dtg::hw {

// kind: "guard", "fault", "operator"...; message: human-readable.
using EventSink = std::function<void(const std::string& kind, const std::string& message)>;

class SafetyGuard {
 public:
  SafetyGuard(Stand& stand, GyroElectronics& gyro, EventSink events = nullptr);

  // Moves both axes to `target` (xi first when both move, so that the gyro is restarted once).
  // An xi motion first opens the loop and switches the drive off and checks both by read-back.
  // Afterwards reads the position code back and checks it against the target and the lock;
  // throws dtg::Error (hardware, "hw.position-code" / "hw.not-locked") on a mismatch.
  void MoveTo(const PositionCode& target);

  // Drive on and wait for the spin-up; refused while an xi motion could be under way (motor not
  // idle) or the stand not locked.
  void SpinUp();
  // Closes the loop; requires the drive on and spun up, the stand locked.
  void CloseLoop();
  // Opens the loop and switches the drive off, then checks both by read-back. Throws when the
  // electronics do not confirm.
  void MakeSafe();
  // MakeSafe that never throws: for shutdown paths (Ctrl-C, after a fault). Returns false and
  // reports an event when the gyro could not be confirmed safe.
  bool TryMakeSafe() noexcept;

 private:
  void Event(const std::string& kind, const std::string& message);
  void RequireXiSafe();

  Stand& stand_;
  GyroElectronics& gyro_;
  EventSink events_;
};

}  // namespace dtg::hw
