// A simple physical model for the sim backend, used while src/dtg/sim/physics offers no dynamic
// model: the static model of seed eq. 2 (PredictCurrents_mA, the one every estimator uses) with
//  - a Geneva stand that moves one 45 deg step in IndexStep_s (one crank turn at 22 deg/s),
//    angle linear in time inside a step, position code = the last index passed, locked at rest;
//  - a drive that spins the rotor up linearly in spin_up_s and down in 2 spin_up_s;
//  - a closed loop whose currents follow the steady state J_ss(theta, phi) with a first-order lag
//    (time constant loop_tau_s), zero currents with the loop open;
//  - per turn-on drift w0 = w0_mean + N(0, turn_on_spread^2), white current noise and the ADC of
//    the gyro description (src/dtg/sim/gyro_description.h), all from one explicit seed;
//  - the rotor hits its stop when the frame turns about xi with the loop closed or the drive on
//    (docs/physics.md section 13), which is recorded in XiMotionUnsafeSteps.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <utility>

#include "dtg/hw/sim_backend/sim_world.h"
#include "dtg/request_checks.h"
#include "dtg/sim/current_adc.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/random_normal.h"
#include "dtg/site.h"

namespace dtg::hw {

// A time constant of the model (spin-up, loop lag), s: (0, 1 h].
inline constexpr Range kModelTimeRange_s{0.0, 3600.0, true, false};
// The Geneva drive's crank rate, deg/s: (0, 3600].
inline constexpr Range kCrankRateRange_deg_s{0.0, 3600.0, true, false};

struct FirstOrderWorldOptions {
  double spin_up_s = 20.0;
  double loop_tau_s = 1.5;  // first-order lag of the closed loop
  double crank_rate_deg_s = 22.0;
  std::uint64_t seed = 1;
  // Throws dtg::Error (bad input, request.<field>) for a field outside its range; the world's
  // constructor calls it.
  void Validate() const;
};

class FirstOrderWorld : public SimWorld {
 public:
  // Orientation errors (alpha, beta, gamma), rad, of the stand at each position code
  // (xi_index, z_index); codes not listed are ideal.
  using StandAngles = std::map<std::pair<int, int>, std::array<double, 3>>;
  FirstOrderWorld(const sim::GyroDescription& gyro, const Site& site, StandAngles angles_rad,
                  const FirstOrderWorldOptions& options);

  std::string Description() const override;
  void Step(double dt_s) override;
  double Time_s() const override { return t_s_; }
  void CommandMove(StandAxis axis, int index) override;
  PositionCode Code() const override { return code_; }
  bool Locked() const override { return !moving_[0] && !moving_[1]; }
  MotorState Motor(StandAxis axis) const override;
  void SetBaseAzimuth(double azimuth_deg) override;
  void SetDrive(bool on) override;
  void SetLoop(bool closed) override;
  GyroStatus Status() const override;
  Eigen::Vector2d Currents_mA() override { return J_mA_; }
  long XiMotionUnsafeSteps() const override { return unsafe_steps_; }
  double IndexStep_s() const override { return 360.0 / options_.crank_rate_deg_s; }
  double SpinUp_s() const override { return options_.spin_up_s; }

 private:
  Eigen::Vector2d SteadyCurrents_mA() const;

  sim::GyroDescription gyro_;
  Site site_;
  StandAngles angles_rad_;
  FirstOrderWorldOptions options_;
  sim::NormalSource rng_;
  sim::CurrentAdc adc_;
  double t_s_ = 0.0;
  // Angles in index units (45 deg); [0] xi, [1] z.
  double angle_idx_[2] = {0.0, 0.0};
  int target_[2] = {0, 0};
  bool moving_[2] = {false, false};
  PositionCode code_;
  double base_azimuth_deg_ = 0.0;
  bool drive_on_ = false;
  bool loop_closed_ = false;
  bool rotor_at_stop_ = false;
  double speed_ = 0.0;  // rotor speed, fraction of nominal
  Eigen::Vector2d w0_deg_h_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d J_true_mA_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d J_mA_ = Eigen::Vector2d::Zero();
  long unsafe_steps_ = 0;
};

}  // namespace dtg::hw
