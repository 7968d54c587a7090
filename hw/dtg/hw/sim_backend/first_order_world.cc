#include "dtg/hw/sim_backend/first_order_world.h"

#include <cmath>

#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg::hw {

void FirstOrderWorldOptions::Validate() const {
  CheckInRange("request.spin_up_s", "spin_up_s", spin_up_s, kModelTimeRange_s, "s");
  CheckInRange("request.loop_tau_s", "loop_tau_s", loop_tau_s, kModelTimeRange_s, "s");
  CheckInRange("request.crank_rate_deg_s", "crank_rate_deg_s", crank_rate_deg_s,
               kCrankRateRange_deg_s, "deg/s");
}

FirstOrderWorld::FirstOrderWorld(const sim::GyroDescription& gyro, const Site& site,
                                 StandAngles angles_rad, const FirstOrderWorldOptions& options)
    : gyro_(gyro),
      site_(site),
      angles_rad_(std::move(angles_rad)),
      options_((options.Validate(), options)),
      rng_(options.seed),
      adc_(gyro.noise.adc_bits, gyro.noise.adc_range_mA) {}

std::string FirstOrderWorld::Description() const {
  return "first-order sim (static model + first-order loop), gyro " + gyro_.id;
}

MotorState FirstOrderWorld::Motor(StandAxis axis) const {
  return moving_[axis == StandAxis::kXi ? 0 : 1] ? MotorState::kMoving : MotorState::kIdle;
}

void FirstOrderWorld::CommandMove(StandAxis axis, int index) {
  const int a = axis == StandAxis::kXi ? 0 : 1;
  // The platform turns the short way round its 8-slot circle.
  int target = index;
  if (a == 1) {
    const int now = static_cast<int>(std::lround(angle_idx_[1]));
    int d = ((index - now) % kZIndexCount + kZIndexCount) % kZIndexCount;
    if (d > kZIndexCount / 2) d -= kZIndexCount;
    target = now + d;
  }
  target_[a] = target;
  moving_[a] = std::lround(angle_idx_[a]) != target || std::abs(angle_idx_[a] - target) > 1e-12;
}

void FirstOrderWorld::SetBaseAzimuth(double azimuth_deg) { base_azimuth_deg_ = azimuth_deg; }

void FirstOrderWorld::SetDrive(bool on) {
  if (on && !drive_on_) {
    // A new turn-on: a new drift (docs/physics.md section 7, one w0 per start).
    w0_deg_h_ =
        gyro_.w0_mean_deg_h + Eigen::Vector2d(rng_.Gaussian(gyro_.noise.turn_on_spread_deg_h),
                                              rng_.Gaussian(gyro_.noise.turn_on_spread_deg_h));
  }
  drive_on_ = on;
}

void FirstOrderWorld::SetLoop(bool closed) {
  // The loop can only capture a spinning rotor.
  loop_closed_ = closed && speed_ >= 0.99;
}

GyroStatus FirstOrderWorld::Status() const {
  GyroStatus s;
  s.drive_on = drive_on_;
  s.spun_up = speed_ >= 0.99;
  s.loop_closed = loop_closed_;
  s.rotor_at_stop = rotor_at_stop_;
  s.loop_saturated = false;
  return s;
}

Eigen::Vector2d FirstOrderWorld::SteadyCurrents_mA() const {
  const double theta_rad = angle_idx_[0] * kIndexStep_deg * kDegToRad;
  const double phi_rad = angle_idx_[1] * kIndexStep_deg * kDegToRad;
  std::array<double, 3> e{};
  if (Locked()) {
    const auto it = angles_rad_.find({code_.xi_index, code_.z_index});
    if (it != angles_rad_.end()) e = it->second;
  }
  const Mat3<double> At =
      CaseFromGeo(theta_rad, phi_rad, base_azimuth_deg_ * kDegToRad, e[0], e[1], e[2]);
  const CaseInputs<double> in = CaseInputsOf<double>(At, site_.EarthRate_g_deg_h());
  const GyroParameters& p = gyro_.parameters;
  return PredictCurrents_mA<double>(p.scale_deg_h_mA.data(), p.gdrift_deg_h_g.data(), p.wh_deg_h_g2,
                                    w0_deg_h_.data(), in);
}

void FirstOrderWorld::Step(double dt_s) {
  t_s_ += dt_s;
  const double rate_idx_s = 1.0 / IndexStep_s();
  for (int a = 0; a < 2; ++a) {
    if (!moving_[a]) continue;
    // The safety rule's physical consequence: precession faster than the torquer can follow.
    if (a == 0 && (loop_closed_ || drive_on_ || speed_ > 0.0)) {
      if (loop_closed_ || drive_on_) ++unsafe_steps_;
      if (loop_closed_) rotor_at_stop_ = true;
    }
    const double d = target_[a] - angle_idx_[a];
    const double step = std::copysign(std::min(std::abs(d), rate_idx_s * dt_s), d);
    angle_idx_[a] += step;
    // Microswitches every 45 deg: the code is the last index passed.
    const int passed = static_cast<int>(std::lround(angle_idx_[a]));
    if (std::abs(angle_idx_[a] - passed) < 1e-9) {
      if (a == 0)
        code_.xi_index = passed;
      else
        code_.z_index = ((passed % kZIndexCount) + kZIndexCount) % kZIndexCount;
    }
    if (std::abs(target_[a] - angle_idx_[a]) < 1e-12) {
      angle_idx_[a] = target_[a];
      moving_[a] = false;
    }
  }
  const double spin_rate = 1.0 / options_.spin_up_s;
  speed_ = drive_on_ ? std::min(1.0, speed_ + spin_rate * dt_s)
                     : std::max(0.0, speed_ - 0.5 * spin_rate * dt_s);
  if (speed_ < 0.99) loop_closed_ = false;
  if (rotor_at_stop_) loop_closed_ = false;
  const Eigen::Vector2d target = loop_closed_ ? SteadyCurrents_mA() : Eigen::Vector2d::Zero();
  J_true_mA_ += (target - J_true_mA_) * (1.0 - std::exp(-dt_s / options_.loop_tau_s));
  const double sigma = loop_closed_ ? gyro_.noise.noise_current_sigma_mA : 0.0;
  J_mA_ = Eigen::Vector2d(adc_.Convert(J_true_mA_(0) + rng_.Gaussian(sigma)),
                          adc_.Convert(J_true_mA_(1) + rng_.Gaussian(sigma)));
}

}  // namespace dtg::hw
