// How the currents of one stand position respond to small extra orientation-error angles:
// G = dJ/d(alpha, beta, gamma), mA/rad, in closed form. With At = E(a) B (B = A(theta, phi)
// R3(psi)), dAt/da_k = (dE/da_k) B, dw = dAt w_g, dn = dAt e3, and from seed eq. 2
//   dJ = K^-1 (dw - Wn dn - wh (dnz n + nz dn))   on the x, y components.
// Used for the stand's locking repeatability (each lock adds random angles of 1-sigma s_lock):
// its variance in the mean currents of that visit is diag(G G^T) s_lock^2, both in the static
// simulator's exact sigmas and in the sigmas exported from a session archive.
#pragma once

#include <Eigen/Core>
#include <array>

#include "dtg/dtg_model.h"

namespace dtg {

Eigen::Matrix<double, 2, 3> CurrentSensitivityToAngles_mA_rad(
    const GyroParameters& gyro, double theta_rad, double phi_rad, double psi_rad,
    const std::array<double, 3>& passport_rad, const Eigen::Vector3d& w_g_deg_h);

// diag(G G^T) s_lock^2: the variance, mA^2, that the lock repeatability adds to each mean.
Eigen::Vector2d LockRepeatabilityVariance_mA2(const GyroParameters& gyro, double theta_rad,
                                              double phi_rad, double psi_rad,
                                              const std::array<double, 3>& passport_rad,
                                              const Eigen::Vector3d& w_g_deg_h,
                                              double lock_sigma_rad);

}  // namespace dtg
