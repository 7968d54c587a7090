// The DTG's rotor with its rate-sensor feedback loop (seed, after eq. 1), in complex notation
// x + j y about the case axes x, y:
//
//   A (s - j w_n)(theta_dot + w) = M + M_t                        rotor relative to the case
//   M_t = torque of the torquer currents J = -Kc W(s) theta (the seed's j K W(s) theta)
//   K W(s) = K (1 + T1 s) / (T1 s (1 + T2 s)^2)
//
// Every moment is written as the precession rate it produces, M = -j H r: with u = theta_dot + w
// (the spin axis' own rate) the equation is
//   u_dot = lambda (u - r),  lambda = j w_n - 1 / T_n,   theta_dot = u - w,
//   r = (K J + d) / s   (rad/s)
// where K (2 x 2, docs/physics.md section 7) turns currents into precession rates, d is the drift
// of seed eq. 2 (w0 + walk + Wn n + wh nz n) and s is the spin fraction (H = s H_nominal, and w_n =
// s w_n_nominal). T_n, the nutation damping of seed eq. 1, keeps the free nutation finite. In
// steady state theta = 0 and u = w, so K J + d = w: seed eq. 2 exactly.
//
// Integration: the rotor is integrated exactly over each loop period with the current and the
// case rate held (zero-order hold; e^{lambda dt} in closed form), the electronics are a sampled
// controller: theta is read at the start of each period and W(s) is discretised exactly (matrix
// exponential, zero-order hold). The current is limited to J_max = max precession rate / K_ii;
// while it is at the limit the integrator is frozen (anti-windup). When |theta| reaches the stop
// the rotor is held on it and dragged with the case (u = w): one stop hit, as the electronics
// report it. While the drive is below its caged speed the flexure holds the rotor to the case.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>

#include "dtg/dtg_model.h"
#include "dtg/sim/physics/physics_constants.h"

namespace dtg::sim::physics {

class RateSensorLoop {
 public:
  RateSensorLoop(const LoopConstants& c, const GyroParameters& gyro, double dt_s);

  // Closing starts the electronics from rest (integrator and lags at zero); opening switches the
  // torquer off (J = 0).
  void SetClosed(bool closed);
  bool closed() const { return closed_; }

  // One loop period. w_case_rad_s: case rate about case x, y; drift_deg_h: d of the header;
  // spin_fraction: s; caged: the rotor is held to the case.
  void Step(const Eigen::Vector2d& w_case_rad_s, const Eigen::Vector2d& drift_deg_h,
            double spin_fraction, bool caged);

  Eigen::Vector2d Current_mA() const { return J_mA_; }  // applied, noise-free
  Eigen::Vector2d Deflection_rad() const { return {theta_.real(), theta_.imag()}; }
  bool AtStop() const { return at_stop_; }
  int StopHits() const { return stop_hits_; }
  bool Saturated() const { return saturated_; }
  Eigen::Vector2d MaxCurrent_mA() const { return J_max_mA_; }

 private:
  void UpdateRotorFactors(double spin_fraction);

  LoopConstants c_;
  double dt_s_;
  Eigen::Matrix2d K_rad_s_mA_;  // precession rate per current at nominal H
  double Kc_mA_rad_;            // electronics gain: current per rad of deflection
  Eigen::Vector2d J_max_mA_;
  double theta_stop_rad_;
  Eigen::Matrix3d Phi_;    // controller transition over dt
  Eigen::Vector3d Gamma_;  // controller input over dt
  // Rotor factors for the current spin fraction: e^{lambda dt} and (e^{lambda dt} - 1) / lambda.
  double factors_spin_ = -1.0;
  std::complex<double> e1_, e2_;

  bool closed_ = false;
  std::array<std::complex<double>, 3> x_{};  // integrator, lag 1, lag 2 (per complex axis)
  std::complex<double> theta_{0.0, 0.0};     // rotor deflection, rad
  std::complex<double> u_{0.0, 0.0};         // spin-axis rate, rad/s
  Eigen::Vector2d J_mA_ = Eigen::Vector2d::Zero();
  bool at_stop_ = false, saturated_ = false;
  int stop_hits_ = 0;
};

}  // namespace dtg::sim::physics
