#include "dtg/sim/physics/gyro_on_stand.h"

#include <cmath>

#include "dtg/dtg_model.h"
#include "dtg/error.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::sim::physics {

namespace {

constexpr double kDegHToRadS = 1.0 / kRadPerSToDegPerH;
// The reading noise has its own stream; a fixed odd constant keeps it apart from the physics'.
constexpr std::uint64_t kReadingStream = 0x9E3779B97F4A7C15ULL;

int IndexOf(double angle_deg, const std::string& what) {
  const double k = angle_deg / 45.0;
  if (std::fabs(k - std::nearbyint(k)) > 1e-9)
    ThrowBadInput("physics.angle", what + " = " + FormatDouble(angle_deg) +
                                       " deg is not a stand position (multiples of 45 deg)");
  return static_cast<int>(std::nearbyint(k));
}

}  // namespace

PassportByIndex MakePassportByIndex(const TestPlan& plan, const StandPassport& passport) {
  PassportByIndex out;
  for (const StandVisit& v : VisitsOf(plan)) {
    const int xi = IndexOf(v.theta_deg, "theta of " + v.label);
    const int z = ((IndexOf(v.phi_deg, "phi of " + v.label) % 8) + 8) % 8;
    out[{xi, z}] = passport.AnglesRad(v.label);
  }
  return out;
}

void GyroOnStandConfig::Validate() const {
  constants.Validate();
  sim::ValidateGyroDescription(gyro, "gyro '" + gyro.id + "'");
  if (!kPlanAngleRange_deg.Contains(base_azimuth_deg))
    ThrowBadInput("physics.azimuth", "base_azimuth_deg = " + ValueText(base_azimuth_deg) +
                                         " is outside " + kPlanAngleRange_deg.Text() + " deg");
}

GyroOnStand::GyroOnStand(const GyroOnStandConfig& config)
    : config_(config),
      dt_s_(1.0 / config.constants.loop_rate_hz),
      xi_(config.constants.stand, config.initial_xi_index),
      z_(config.constants.stand, config.initial_z_index),
      drive_(config.constants.drive),
      loop_(config.constants.loop, config.gyro.parameters, 1.0 / config.constants.loop_rate_hz),
      adc_(config.gyro.noise.adc_bits, config.gyro.noise.adc_range_mA),
      physics_rng_(config.seed),
      reading_rng_(config.seed ^ kReadingStream),
      psi_rad_(config.base_azimuth_deg * kDegToRad),
      w_earth_g_rad_s_(config.site.EarthRate_g_deg_h() * kDegHToRadS) {
  config.Validate();
  walk_step_deg_h_ = config.gyro.noise.drift_random_walk_deg_h_per_rth * std::sqrt(dt_s_ / 3600.0);
  RenewOrientationError();
  xi_locks_ = xi_.LockEvents();
  z_locks_ = z_.LockEvents();
  UpdateAttitude();
}

void GyroOnStand::SetDrive(bool on) {
  if (on && !drive_.on()) {
    // A turn-on: the drift of this start, and the walk starts again from it.
    ++starts_;
    w0_deg_h_ = config_.gyro.w0_mean_deg_h;
    w0_deg_h_(0) += physics_rng_.Gaussian(config_.gyro.noise.turn_on_spread_deg_h);
    w0_deg_h_(1) += physics_rng_.Gaussian(config_.gyro.noise.turn_on_spread_deg_h);
    walk_deg_h_.setZero();
  }
  drive_.SetOn(on);
}

void GyroOnStand::SetBaseAzimuth(double azimuth_deg) {
  psi_rad_ = azimuth_deg * kDegToRad;
  attitude_dirty_ = true;
}

void GyroOnStand::RenewOrientationError() {
  const int z = ((z_.Index() % 8) + 8) % 8;
  const auto it = config_.passport.find({xi_.Index(), z});
  const double sigma = config_.gyro.noise.lock_repeatability_arcsec * kArcsecToRad;
  for (int k = 0; k < 3; ++k) {
    lock_extra_rad_[k] = physics_rng_.Gaussian(sigma);
    angles_rad_[k] = (it != config_.passport.end() ? it->second[k] : 0.0) + lock_extra_rad_[k];
  }
  E_ = OrientationError(angles_rad_[0], angles_rad_[1], angles_rad_[2]);
  attitude_dirty_ = true;
}

void GyroOnStand::UpdateAttitude() {
  const double theta = xi_.Angle_rad(), phi = z_.Angle_rad();
  if (attitude_dirty_ || theta != attitude_theta_ || phi != attitude_phi_) {
    At_ = E_ * SetPosition(theta, phi) * R3(psi_rad_);
    const Eigen::Vector3d n = At_.col(2);
    const GyroParameters& p = config_.gyro.parameters;
    gdrift_deg_h_ = GDependentDrift(p.gdrift_deg_h_g.data(), p.wh_deg_h_g2, n);
    attitude_theta_ = theta;
    attitude_phi_ = phi;
    attitude_dirty_ = false;
  }
  // The frame turns about its own x (xi), the platform about its z; seen in the case through E
  // and, for the frame, through the platform's turn R3(phi).
  const Eigen::Vector3d motion_p(xi_.MeanRate_rad_s() * std::cos(phi),
                                 -xi_.MeanRate_rad_s() * std::sin(phi), z_.MeanRate_rad_s());
  w_case_rad_s_ = At_ * w_earth_g_rad_s_ + E_ * motion_p;
}

void GyroOnStand::Step() {
  xi_.Step(dt_s_);
  z_.Step(dt_s_);
  if (xi_.LockEvents() != xi_locks_ || z_.LockEvents() != z_locks_) {
    xi_locks_ = xi_.LockEvents();
    z_locks_ = z_.LockEvents();
    RenewOrientationError();
  }
  UpdateAttitude();
  drive_.Step(dt_s_);
  if (drive_.on() && walk_step_deg_h_ > 0) {
    walk_deg_h_(0) += physics_rng_.Gaussian(walk_step_deg_h_);
    walk_deg_h_(1) += physics_rng_.Gaussian(walk_step_deg_h_);
  }
  const Eigen::Vector2d drift = w0_deg_h_ + walk_deg_h_ + gdrift_deg_h_;
  loop_.Step(w_case_rad_s_.head<2>(), drift, drive_.fraction(), drive_.Caged());
  time_s_ += dt_s_;
}

void GyroOnStand::Advance(double duration_s) {
  const long n = std::lround(duration_s / dt_s_);
  for (long i = 0; i < n; ++i) Step();
}

Eigen::Vector2d GyroOnStand::ReadCurrents_mA() {
  const double sigma = config_.gyro.noise.noise_current_sigma_mA;
  const Eigen::Vector2d J = loop_.Current_mA();
  return {adc_.Convert(J(0) + reading_rng_.Gaussian(sigma)),
          adc_.Convert(J(1) + reading_rng_.Gaussian(sigma))};
}

Eigen::Vector2d GyroOnStand::SteadyStateCurrents_mA() const {
  const GyroParameters& p = config_.gyro.parameters;
  const Eigen::Vector2d w0 = w0_deg_h_ + walk_deg_h_;
  const CaseInputs<double> in = CaseInputsOf<double>(At_, config_.site.EarthRate_g_deg_h());
  return PredictCurrents_mA(p.scale_deg_h_mA.data(), p.gdrift_deg_h_g.data(), p.wh_deg_h_g2,
                            w0.data(), in);
}

}  // namespace dtg::sim::physics
