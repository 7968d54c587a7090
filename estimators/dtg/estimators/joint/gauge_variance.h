// What the stand's passport cannot know from the data: the directions its fit held by inner
// constraints (FitDetails::inner_constraints: the common rotation about case z, tilts common to
// the positions of a start). A later gyro certified on the passport inherits the stand's true
// error along them (a common rotation about z is the same as turning the gyro in its mount: its
// cross terms Kxy, Kyx move by K times the angle), so the passport states them at 0 with a
// variance (docs/uncertainty.md, "What the passport cannot know"):
//   given      the lab's 1-sigma of the stand along them (gauge_prior_arcsec): physics;
//   scatter    otherwise, the positions' own scatter: if the positions' errors are draws of one
//              kind, s_k^2 per component k (alpha, beta, gamma) is their spread about the mean
//              (the estimates' own noise left in: on the safe side), and a unit combination u
//              of them has variance sum_p,k u_pk^2 s_k^2.
// The passport's covariance gets sigma_u^2 u u^T per direction (u unit over the labels' angles).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"

namespace dtg {

struct GaugeVariance {
  std::vector<double> sigma_rad;        // per inner constraint, in their order
  std::array<double, 3> scatter_rad{};  // s_k (scatter only)
  bool given = false;                   // sigma from the lab's value
};

// `angles_rad` and `covariance_rad2`: per label of `labels` its (alpha, beta, gamma), the fit's
// estimate and covariance (3 rows per label). Adds the directions' variances to *covariance_rad2.
GaugeVariance AddGaugeVariance(const std::vector<InnerConstraint>& constraints,
                               const std::vector<std::string>& labels,
                               const std::vector<std::array<double, 3>>& angles_rad,
                               std::optional<double> given_sigma_rad,
                               Eigen::MatrixXd* covariance_rad2);

}  // namespace dtg
