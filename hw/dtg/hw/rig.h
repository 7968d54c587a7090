// A backend: one stand with one gyro and its electronics, as `dtgcal run --backend` names them
// (sim, serial:DEV, tcp:HOST:PORT).
#pragma once

#include <memory>
#include <string>

#include "dtg/hw/gyro_electronics.h"
#include "dtg/hw/safety_guard.h"
#include "dtg/hw/stand.h"
#include "dtg/stand_timing.h"

namespace dtg::hw {

struct RigIdentity {
  std::string stand_serial = "stand";
  std::string gyro_serial = "gyro";
  std::string description;  // *IDN? reply or the sim's description
};

// The durations the planner uses (the one stand-time model, dtg/stand_time.h).
using RigTiming = StandTiming;

class Rig {
 public:
  virtual ~Rig() = default;
  virtual RigIdentity Identity() = 0;
  virtual Stand& stand() = 0;
  virtual GyroElectronics& gyro() = 0;
  virtual RigTiming Timing() = 0;
  // Device clock, s: the time base of the samples.
  virtual double DeviceTime_s() = 0;
  // The stand's base must be turned about the vertical to `azimuth_deg` (an operator action on
  // a real stand; the simulator and the emulator do it themselves). Throws dtg::Error (hardware)
  // with id "hw.base-manual" when the base is turned by hand (the sequencer then asks the
  // operator), other ids when the backend fails.
  virtual void SetBaseAzimuth(double azimuth_deg) = 0;
  // Where the backend reports retries, reconnections and faults it handled itself.
  virtual void SetEventSink(EventSink events) { (void)events; }
};

}  // namespace dtg::hw
