// The dynamic model of one gyro on the two-axis stand: the stepping API that the `sim` hardware
// backend wraps. One Step() is one period of the loop rate (1 kHz by default).
//
// What it joins:
//   stand    two StandAxisModel: xi (frame, theta = 45 deg x index) and z (platform, phi)
//   attitude At = E A(theta, phi) R3(psi), E = OrientationError(passport(index pair) + lock),
//            E renewed at every lock of an axis, with fresh lock extras N(0, lock_repeatability)
//   case rate w_c = At w_earth + E (theta_dot R3(phi) e_x + phi_dot e_z)
//            (the frame turns about its x axis xi, the platform about its z; passive matrices)
//   drift    d = w0_start + b(t) + Wn n + wh nz n, n = At (0, 0, 1) (docs/physics.md section 7);
//            w0_start = w0_mean + N(0, turn_on_spread^2) drawn at each turn-on of the drive,
//            b a random walk from 0 at turn-on (q in deg/h per root hour)
//   gyro     SpinDrive + RateSensorLoop (src/dtg/sim/physics/rate_sensor_loop.h)
//   readings ReadCurrents_mA(): applied current + white noise, through the ADC (sim/current_adc.h)
//
// The physics draws (w0, walk, lock) and the reading noise come from two generators seeded from
// `seed`, so that how often the backend reads does not change the physics.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <utility>

#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/rotations.h"
#include "dtg/sim/current_adc.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/physics/physics_constants.h"
#include "dtg/sim/physics/rate_sensor_loop.h"
#include "dtg/sim/physics/spin_drive.h"
#include "dtg/sim/physics/stand_axis_model.h"
#include "dtg/sim/random_normal.h"
#include "dtg/site.h"

namespace dtg::sim::physics {

enum class Axis { kXi = 0, kZ = 1 };

// Passport angles (alpha, beta, gamma; rad) by (xi index, z index modulo 8).
using PassportByIndex = std::map<std::pair<int, int>, std::array<double, 3>>;
// The passport entries of a plan's labels, keyed by their stand indices (theta/45, phi/45 mod 8).
// Throws dtg::Error (bad input) for an angle that is not a multiple of 45 deg.
PassportByIndex MakePassportByIndex(const TestPlan& plan, const StandPassport& passport);

struct GyroOnStandConfig {
  sim::GyroDescription gyro;
  PhysicsConstants constants;
  Site site;
  double base_azimuth_deg = 0.0;
  PassportByIndex passport;
  std::uint64_t seed = 1;
  int initial_xi_index = 0, initial_z_index = 0;
  // Throws dtg::Error (bad input): the constants' (PhysicsConstants::Validate), the gyro's
  // (sim::ValidateGyroDescription), a base azimuth outside kPlanAngleRange_deg (physics.azimuth).
  void Validate() const;
};

class GyroOnStand {
 public:
  explicit GyroOnStand(const GyroOnStandConfig& config);

  // --- time
  void Step();                      // one loop period
  void Advance(double duration_s);  // whole periods covering duration_s
  double time_s() const { return time_s_; }
  double dt_s() const { return dt_s_; }

  // --- commands
  void SetDrive(bool on);  // on from off: a new start (new w0, walk restarts)
  void SetLoopClosed(bool closed) { loop_.SetClosed(closed); }
  void MoveAxisToIndex(Axis axis, int index) { AxisModel(axis).MoveToIndex(index); }
  void SetAxisMotor(Axis axis, int direction) { AxisModel(axis).SetMotor(direction); }
  void SetAxisJammed(Axis axis, bool jammed) { AxisModel(axis).SetJammed(jammed); }
  void SetBaseAzimuth(double azimuth_deg);

  // --- readings
  Eigen::Vector2d ReadCurrents_mA();  // one ADC sample (draws reading noise)
  Eigen::Vector2d TorquerCurrents_mA() const { return loop_.Current_mA(); }  // noise-free
  Eigen::Vector2d RotorDeflection_rad() const { return loop_.Deflection_rad(); }
  bool RotorAtStop() const { return loop_.AtStop(); }
  int RotorStopHits() const { return loop_.StopHits(); }
  bool LoopSaturated() const { return loop_.Saturated(); }
  bool LoopClosed() const { return loop_.closed(); }
  bool DriveOn() const { return drive_.on(); }
  bool SpunUp() const { return drive_.SpunUp(); }
  double SpinFraction() const { return drive_.fraction(); }
  int PositionCode(Axis axis) const { return Axis_(axis).PositionCode(); }
  bool Locked(Axis axis) const { return Axis_(axis).Locked(); }
  bool AxisMoving(Axis axis) const { return Axis_(axis).Moving(); }
  bool AxisMoveDone(Axis axis) const { return Axis_(axis).MoveDone(); }
  double AxisAngle_rad(Axis axis) const { return Axis_(axis).Angle_rad(); }
  int AxisIndex(Axis axis) const { return Axis_(axis).Index(); }

  // --- truth
  const Mat3<double>& CaseFromGeo() const { return At_; }
  Eigen::Vector3d CaseRate_rad_s() const { return w_case_rad_s_; }
  const std::array<double, 3>& OrientationAngles_rad() const { return angles_rad_; }
  const std::array<double, 3>& LockExtra_rad() const { return lock_extra_rad_; }
  Eigen::Vector2d StartDrift_deg_h() const { return w0_deg_h_; }
  Eigen::Vector2d DriftWalk_deg_h() const { return walk_deg_h_; }
  int Starts() const { return starts_; }
  // The shared model's currents (PredictCurrents_mA) for the present attitude and drift: what the
  // loop settles to when the stand is still and the rotor spun up.
  Eigen::Vector2d SteadyStateCurrents_mA() const;
  const GyroOnStandConfig& config() const { return config_; }

 private:
  StandAxisModel& AxisModel(Axis a) { return a == Axis::kXi ? xi_ : z_; }
  const StandAxisModel& Axis_(Axis a) const { return a == Axis::kXi ? xi_ : z_; }
  void RenewOrientationError();
  void UpdateAttitude();

  GyroOnStandConfig config_;
  double dt_s_;
  double time_s_ = 0.0;
  StandAxisModel xi_, z_;
  SpinDrive drive_;
  RateSensorLoop loop_;
  sim::CurrentAdc adc_;
  sim::NormalSource physics_rng_, reading_rng_;
  double psi_rad_;
  Eigen::Vector3d w_earth_g_rad_s_;
  double walk_step_deg_h_;  // walk increment sigma per step

  std::array<double, 3> angles_rad_{}, lock_extra_rad_{};
  Mat3<double> E_ = Mat3<double>::Identity();
  Mat3<double> At_ = Mat3<double>::Identity();
  Eigen::Vector3d w_case_rad_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d gdrift_deg_h_ = Eigen::Vector2d::Zero();  // Wn n + wh nz n for At_
  double attitude_theta_ = 1e300, attitude_phi_ = 1e300;    // angles At_ was built for
  bool attitude_dirty_ = true;
  Eigen::Vector2d w0_deg_h_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d walk_deg_h_ = Eigen::Vector2d::Zero();
  int starts_ = 0;
  int xi_locks_ = 0, z_locks_ = 0;
};

}  // namespace dtg::sim::physics
