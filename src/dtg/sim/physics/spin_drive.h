// The rotor's drive: a hysteresis synchronous motor. Switched on it runs the rotor up with a
// nearly constant torque, so the speed rises linearly and locks at synchronous speed after
// spin_up_s; switched off, the electronics brake it and the speed decays as exp(-t / tau).
// The state is the spin fraction s = speed / nominal speed in [0, 1]; H = s H_nominal.
#pragma once

#include <cmath>

#include "dtg/sim/physics/physics_constants.h"

namespace dtg::sim::physics {

class SpinDrive {
 public:
  explicit SpinDrive(const DriveConstants& c) : c_(c) {}

  void SetOn(bool on) { on_ = on; }
  bool on() const { return on_; }
  void Step(double dt_s) {
    if (on_)
      fraction_ = std::fmin(1.0, fraction_ + dt_s / c_.spin_up_s);
    else
      fraction_ *= std::exp(-dt_s / c_.run_down_time_constant_s);
  }
  double fraction() const { return fraction_; }
  // At synchronous speed: the scale factors are the calibrated ones only here.
  bool SpunUp() const { return on_ && fraction_ >= 1.0; }
  // The flexure's stiffness dominates the gyroscopic terms: the rotor moves with the case.
  bool Caged() const { return fraction_ < c_.caged_spin_fraction; }

 private:
  DriveConstants c_;
  bool on_ = false;
  double fraction_ = 0.0;
};

}  // namespace dtg::sim::physics
