#include "dtg/sim/physics/rate_sensor_loop.h"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

#include "dtg/error.h"
#include "dtg/units.h"

namespace dtg::sim::physics {

namespace {
constexpr double kDegHToRadS = 1.0 / kRadPerSToDegPerH;
}

RateSensorLoop::RateSensorLoop(const LoopConstants& c, const GyroParameters& gyro, double dt_s)
    : c_(c), dt_s_(dt_s) {
  c.Validate();
  K_rad_s_mA_ = gyro.K() * kDegHToRadS;
  Kc_mA_rad_ = c.loop_gain_per_s / (c.design_scale_deg_h_mA * kDegHToRadS);
  const double max_rate_deg_h = c.max_precession_rate_deg_s * 3600.0;
  J_max_mA_ = {max_rate_deg_h / gyro.K()(0, 0), max_rate_deg_h / gyro.K()(1, 1)};
  theta_stop_rad_ = c.rotor_stop_deg * kDegToRad;

  // W(s)/K realised as xi' = e / T1, y1' = (e + xi - y1) / T2, y2' = (y1 - y2) / T2, output y2:
  // (1 + 1/(T1 s)) / (1 + T2 s)^2 = (1 + T1 s) / (T1 s (1 + T2 s)^2). Exact ZOH discretisation
  // from the exponential of the augmented matrix [[A, B], [0, 0]] dt.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M(1, 0) = 1.0 / c.T2_s;
  M(1, 1) = -1.0 / c.T2_s;
  M(2, 1) = 1.0 / c.T2_s;
  M(2, 2) = -1.0 / c.T2_s;
  M(0, 3) = 1.0 / c.T1_s;
  M(1, 3) = 1.0 / c.T2_s;
  const Eigen::Matrix4d E = (M * dt_s).exp();
  Phi_ = E.topLeftCorner<3, 3>();
  Gamma_ = E.topRightCorner<3, 1>();
}

void RateSensorLoop::SetClosed(bool closed) {
  if (closed && !closed_) x_ = {};
  closed_ = closed;
  if (!closed) J_mA_.setZero();
}

void RateSensorLoop::UpdateRotorFactors(double s) {
  if (s == factors_spin_) return;
  factors_spin_ = s;
  const std::complex<double> lambda(-1.0 / c_.nutation_damping_time_s,
                                    2.0 * kPi * c_.nutation_frequency_hz * s);
  e1_ = std::exp(lambda * dt_s_);
  e2_ = (e1_ - 1.0) / lambda;
}

void RateSensorLoop::Step(const Eigen::Vector2d& w_case_rad_s, const Eigen::Vector2d& drift_deg_h,
                          double spin_fraction, bool caged) {
  const std::complex<double> w(w_case_rad_s(0), w_case_rad_s(1));
  // Electronics: sample theta, output the current held over this period.
  saturated_ = false;
  if (closed_) {
    std::array<std::complex<double>, 3> next;
    for (int i = 0; i < 3; ++i)
      next[i] = Phi_(i, 0) * x_[0] + Phi_(i, 1) * x_[1] + Phi_(i, 2) * x_[2] + Gamma_(i) * theta_;
    const std::complex<double> J = -Kc_mA_rad_ * x_[2];
    J_mA_ = {J.real(), J.imag()};
    for (int a = 0; a < 2; ++a)
      if (std::fabs(J_mA_(a)) > J_max_mA_(a)) {
        J_mA_(a) = std::copysign(J_max_mA_(a), J_mA_(a));
        saturated_ = true;
      }
    if (saturated_) next[0] = x_[0];  // anti-windup: hold the integrator at the limit
    x_ = next;
  }
  if (caged) {
    theta_ = 0.0;
    u_ = w;
    at_stop_ = false;
    return;
  }
  UpdateRotorFactors(spin_fraction);
  const Eigen::Vector2d r_vec = (K_rad_s_mA_ * J_mA_ + drift_deg_h * kDegHToRadS) / spin_fraction;
  const std::complex<double> r(r_vec(0), r_vec(1));
  const std::complex<double> u0 = u_;
  u_ = r + (u0 - r) * e1_;
  theta_ += (r - w) * dt_s_ + (u0 - r) * e2_;
  const double mag = std::abs(theta_);
  const bool was_at_stop = at_stop_;
  at_stop_ = mag >= theta_stop_rad_;
  if (at_stop_) {
    theta_ *= theta_stop_rad_ / mag;
    u_ = w;
    if (!was_at_stop) ++stop_hits_;
  }
}

}  // namespace dtg::sim::physics
