// What the stand's passport cannot know from the data: the directions its fit held by inner
// constraints (FitDetails::inner_constraints: the common rotation about case z, tilts common to
// the positions of a start). A later gyro certified on the passport inherits the stand's true
// error along them (a common rotation about z is the same as turning the gyro in its mount: its
// cross terms Kxy, Kyx move by K times the angle), so the passport states them at 0 with a
// variance (docs/uncertainty.md, "What the passport cannot know").
//
// Each direction is a motion d of the angles (u, the constraint's unit weights, scaled so that
// the angles it moves most move by 1: a common rotation turns every gamma by its amount c). The
// passport's covariance gets sigma_c^2 d d^T, with sigma_c the 1-sigma of c:
//   given        the lab's 1-sigma of the stand along them (gauge_prior_arcsec): physics;
//   scatter      otherwise from the positions' own scatter s_k per component k (alpha, beta,
//                gamma: their spread about the mean, the estimates' own noise left in, on the
//                safe side), as the stand's kind says (HeldDirectionSize):
//     independent  the positions err independently, each by draws of spread s_k: c is a mean of
//                  such draws, sigma_c^2 = sum_pk u_pk^2 s_k^2 / |d|^2 (s / sqrt(n) for a
//                  common rotation of n positions);
//     common       the stand's errors come from sources shared by the positions (a mounting
//                  rotated about z, a tilted axis), one of which is as large as the scatter:
//                  sigma_c^2 = sum_pk d_pk^2 s_k^2 / |d|^2 (s for a common rotation).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"

namespace dtg {

enum class HeldDirectionSize { kIndependent, kCommon };

struct GaugeVariance {
  std::vector<double> sigma_rad;        // sigma_c per inner constraint, in their order
  std::array<double, 3> scatter_rad{};  // s_k (scatter only)
  bool given = false;                   // sigma from the lab's value
  HeldDirectionSize size = HeldDirectionSize::kIndependent;  // scatter only
};

// `angles_rad` and `covariance_rad2`: per label of `labels` its (alpha, beta, gamma), the fit's
// estimate and covariance (3 rows per label). Adds the directions' variances to *covariance_rad2.
GaugeVariance AddGaugeVariance(const std::vector<InnerConstraint>& constraints,
                               const std::vector<std::string>& labels,
                               const std::vector<std::array<double, 3>>& angles_rad,
                               std::optional<double> given_sigma_rad, HeldDirectionSize size,
                               Eigen::MatrixXd* covariance_rad2);

}  // namespace dtg
