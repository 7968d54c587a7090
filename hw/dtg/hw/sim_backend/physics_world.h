// The sim backend's default model: the dynamic simulator of src/dtg/sim/physics (GyroOnStand:
// rate-sensor loop after seed eq. 1, drive spin-up and run-down, Geneva-drive axes with microswitch
// codes, rotor stop), adapted to the SimWorld stepping API. The physics steps at its loop rate (1
// kHz); Step(dt) runs whole loop periods and counts, period by period, every moment the frame turns
// about xi with the loop closed or the drive on (the physical record of the safety rule).
#pragma once

#include "dtg/hw/sim_backend/sim_world.h"
#include "dtg/sim/physics/gyro_on_stand.h"

namespace dtg::hw {

class PhysicsWorld : public SimWorld {
 public:
  explicit PhysicsWorld(const sim::physics::GyroOnStandConfig& config);

  std::string Description() const override;
  void Step(double dt_s) override;
  double Time_s() const override { return model_.time_s(); }
  void CommandMove(StandAxis axis, int index) override;
  PositionCode Code() const override;
  bool Locked() const override;
  MotorState Motor(StandAxis axis) const override;
  void SetBaseAzimuth(double azimuth_deg) override { model_.SetBaseAzimuth(azimuth_deg); }
  void SetDrive(bool on) override { model_.SetDrive(on); }
  void SetLoop(bool closed) override { model_.SetLoopClosed(closed); }
  GyroStatus Status() const override;
  Eigen::Vector2d Currents_mA() override { return model_.ReadCurrents_mA(); }
  long XiMotionUnsafeSteps() const override { return unsafe_steps_; }
  double IndexStep_s() const override;
  double SpinUp_s() const override;

  const sim::physics::GyroOnStand& model() const { return model_; }

 private:
  sim::physics::GyroOnStand model_;
  long unsafe_steps_ = 0;
};

}  // namespace dtg::hw
