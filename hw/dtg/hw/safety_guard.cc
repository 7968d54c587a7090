#include "dtg/hw/safety_guard.h"

#include <exception>

#include "dtg/hw/hw_error.h"

namespace dtg::hw {

SafetyGuard::SafetyGuard(Stand& stand, GyroElectronics& gyro, EventSink events)
    : stand_(stand), gyro_(gyro), events_(std::move(events)) {}

void SafetyGuard::Event(const std::string& kind, const std::string& message) {
  if (events_) events_(kind, message);
}

void SafetyGuard::MakeSafe() {
  gyro_.SetLoop(false);
  gyro_.SetDrive(false);
  const GyroStatus s = gyro_.Status();
  if (s.loop_closed || s.drive_on)
    ThrowHardware("hw.not-safe", std::string("the electronics do not confirm the safe state: ") +
                                     (s.loop_closed ? "loop still closed" : "drive still on"));
}

bool SafetyGuard::TryMakeSafe() noexcept {
  try {
    MakeSafe();
    return true;
  } catch (const std::exception& e) {
    try {
      Event("fault",
            std::string("could not confirm the gyro safe (loop open, drive off): ") + e.what());
    } catch (...) {
    }
    return false;
  }
}

// Read back, never trust the commanded state: this is the last check before the frame turns.
void SafetyGuard::RequireXiSafe() {
  const GyroStatus s = gyro_.Status();
  if (s.loop_closed || s.drive_on) {
    Event("guard", "refused an xi motion: the electronics report " +
                       std::string(s.loop_closed ? "the loop closed" : "the drive on"));
    ThrowHardware("hw.guard-refused",
                  "refused to turn the frame (xi): the electronics report " +
                      std::string(s.loop_closed ? "the loop closed" : "the drive on") +
                      " after the command to open the loop and switch the drive off");
  }
}

void SafetyGuard::MoveTo(const PositionCode& target) {
  const PositionCode now = stand_.ReadPositionCode();
  if (now.xi_index != target.xi_index) {
    gyro_.SetLoop(false);
    gyro_.SetDrive(false);
    RequireXiSafe();
    stand_.Move(StandAxis::kXi, target.xi_index);
  }
  if (now.z_index != target.z_index) stand_.Move(StandAxis::kZ, target.z_index);
  const PositionCode after = stand_.ReadPositionCode();
  if (after != target) {
    Event("fault", "position code " + ToString(after) + " after moving to " + ToString(target));
    ThrowHardware("hw.position-code", "the stand reports position code " + ToString(after) +
                                          " after a move to " + ToString(target) +
                                          ": wrong position or a faulty microswitch");
  }
  if (!stand_.Locked()) {
    Event("fault", "stand not locked at " + ToString(target));
    ThrowHardware("hw.not-locked", "the stand is not locked at " + ToString(target));
  }
}

void SafetyGuard::SpinUp() {
  if (stand_.Motor(StandAxis::kXi) != MotorState::kIdle || !stand_.Locked())
    ThrowHardware("hw.guard-refused", "refused to switch the drive on: the frame is not locked");
  gyro_.SetDrive(true);
  gyro_.WaitSpunUp();
}

void SafetyGuard::CloseLoop() {
  const GyroStatus s = gyro_.Status();
  if (!s.drive_on || !s.spun_up)
    ThrowHardware("hw.guard-refused", "refused to close the loop: the rotor is not spun up");
  if (stand_.Motor(StandAxis::kXi) != MotorState::kIdle || !stand_.Locked())
    ThrowHardware("hw.guard-refused", "refused to close the loop: the frame is not locked");
  gyro_.SetLoop(true);
  if (gyro_.Status().rotor_at_stop) ThrowHardware("hw.rotor-at-stop", "the rotor is at its stop");
}

}  // namespace dtg::hw
