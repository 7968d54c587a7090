// What the sim backend needs from a physical model of the stand and the gyro: a stepping API in
// device time. SimRig (hw/dtg/hw/sim_backend/sim_rig.h) turns it into the Stand and GyroElectronics
// interfaces, adds the time scale, the sample buffer and the injected faults; the model behind it
// is either the dynamic simulator of src/dtg/sim/physics (PhysicsWorld) or the first-order one
// (FirstOrderWorld).
#pragma once

#include <Eigen/Core>
#include <string>

#include "dtg/hw/gyro_electronics.h"
#include "dtg/hw/stand.h"

namespace dtg::hw {

class SimWorld {
 public:
  virtual ~SimWorld() = default;
  virtual std::string Description() const = 0;
  // Advances the model by dt_s, s of device time.
  virtual void Step(double dt_s) = 0;
  virtual double Time_s() const = 0;

  // Stand.
  virtual void CommandMove(StandAxis axis, int index) = 0;
  virtual PositionCode Code() const = 0;
  virtual bool Locked() const = 0;
  virtual MotorState Motor(StandAxis axis) const = 0;
  virtual void SetBaseAzimuth(double azimuth_deg) = 0;

  // Gyro electronics.
  virtual void SetDrive(bool on) = 0;
  virtual void SetLoop(bool closed) = 0;
  virtual GyroStatus Status() const = 0;
  // Torquer currents as the ADC reads them now, mA.
  virtual Eigen::Vector2d Currents_mA() = 0;  // may draw reading noise

  // Physical record of the safety rule, kept by the model itself and independent of every check
  // in the sequencer: how many model steps the frame turned (xi) with the loop closed or the
  // drive on.
  virtual long XiMotionUnsafeSteps() const = 0;
  // Device seconds for one 45 deg step and for a spin-up (the planner's estimates).
  virtual double IndexStep_s() const = 0;
  virtual double SpinUp_s() const = 0;
};

}  // namespace dtg::hw
