// Compensation: the rates a calibrated gyro senses, from its raw torquer currents and the specific
// force on its case (docs/physics.md section 7a). Seed eq. 2 solved for the rate instead of the
// currents:
//
//   w = K J + w0 + Wn n + wh nz n        deg/h, case x and y
//
//   K  [[Kx, Kxy], [Kyx, Ky]]   deg/h/mA   J  (Jx, Jy)     mA, the torquer currents
//   Wn [[wgx, -wkvx], [wkvy, wgy]] deg/h/g n  (nx, ny, nz) g, the specific force in the case
//   wh                          deg/h/g^2  w0 (w0x, w0y)   deg/h, the turn-on drift
//
// with the parameters of one gyro of a calibration result (dtg-calibration/1). The model is the
// one of dtg/dtg_model.h (RateResidual_deg_h with no Earth rate), so the compensation cannot
// disagree with the fit that produced the parameters.
//
// Turn-on drift. w0 changes at every turn-on. Data of a start the result was fitted on are
// compensated with that start's w0; data of a new turn-on with the mean over the result's starts,
// whose uncertainty adds the starts' scatter (sample covariance, n - 1) to the mean's own: the
// scatter of the estimated w0 holds their estimation noise as well as the turn-on spread, so the
// prediction errs on the side of a larger sigma.
//
// Uncertainty. w is linear in the parameters p (K, Wn, wh when fitted, each start's w0), so its
// covariance is exactly G C G^T, G = dw/dp (2 x P, each column the model evaluated with that one
// parameter at 1 and the others at 0) and C the result's covariance of p (its gyro's
// `covariance`; where the result has none but every fitted parameter has a sigma, their squares
// on the diagonal: correlations not recorded). This is the calibration's uncertainty, common to
// every sample compensated with the same start; the currents' own noise is not in it (it is the
// scatter of the compensated samples).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"

namespace dtg {

// How the result's uncertainty of the parameters enters the rates.
enum class ParameterCovarianceSource {
  kFull,      // the gyro's covariance as the result states it
  kDiagonal,  // the sigmas squared: the result has no covariance
  kNone,      // the result has no sigmas: rates without uncertainty
};
const char* ParameterCovarianceSourceName(ParameterCovarianceSource s);  // "full", ...

// One rate, deg/h (case x, y), with its covariance from the calibration, (deg/h)^2.
struct CompensatedRate {
  Eigen::Vector2d w_deg_h = Eigen::Vector2d::Zero();
  std::optional<Eigen::Matrix2d> cov_deg2_h2;
};

// The specific force on the case at rest in a stand position, g: n = At (0, 0, 1) with
// At = E(alpha, beta, gamma) A(theta, phi) R3(psi) (docs/physics.md section 5); the base
// azimuth psi turns about the vertical and leaves n unchanged, so it is not an argument.
Eigen::Vector3d SpecificForceAtPosition_g(double theta_rad, double phi_rad,
                                          const std::array<double, 3>& angles_rad);

class Compensator {
 public:
  // The turn-on drift a rate is compensated with, resolved once (Drift() below).
  struct DriftChoice {
    std::string start;                 // empty: the turn-on mean
    std::vector<double> start_weight;  // per start of starts(): the w0 combination
  };

  // `gyro_id` picks a gyro of `result` ("" or absent: the result must hold exactly one). Throws
  // dtg::Error (bad input, naming `source`): calibration.gyro, calibration.parameter (K missing or
  // singular, no start drift).
  Compensator(const CalibrationResult& result, const std::string& source,
              const std::string& gyro_id = "");

  // The drift of `start` (one of starts()); throws dtg::Error (bad input, apply.start) naming the
  // result's starts and the turn-on mean as the remedy.
  DriftChoice StartDrift(const std::string& start) const;
  DriftChoice MeanDrift() const;

  // w = K J + w0 + Wn n + wh nz n with its covariance (absent with ParameterCovarianceSource
  // kNone).
  CompensatedRate Rate(const Eigen::Vector2d& J_mA, const Eigen::Vector3d& n_c_g,
                       const DriftChoice& drift) const;

  const GyroCalibration& gyro() const { return gyro_; }
  const GyroParameters& parameters() const { return values_; }
  const std::vector<std::string>& starts() const { return starts_; }
  Eigen::Vector2d W0_deg_h(const DriftChoice& drift) const;
  // The sample covariance of the starts' w0 (n - 1), (deg/h)^2; absent with fewer than 2 starts.
  const std::optional<Eigen::Matrix2d>& TurnOnScatter_deg2_h2() const { return scatter_; }

  // The parameter vector p the covariance is over: labels as the result's ("Kx", "w0x[s1]"), in
  // the result's order, and C, in unit_i x unit_j. Empty with kNone.
  const std::vector<std::string>& covariance_labels() const { return labels_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  ParameterCovarianceSource covariance_source() const { return covariance_source_; }
  // dw/dp for these currents and this specific force (2 x P, the labels' order).
  Eigen::MatrixXd RateJacobian(const Eigen::Vector2d& J_mA, const Eigen::Vector3d& n_c_g,
                               const DriftChoice& drift) const;

 private:
  // One entry of p: a gyro parameter (its model matrices with it at 1, the others at 0), or the
  // w0 component `axis` of start `start_index`.
  struct Column {
    bool is_drift = false;
    Eigen::Matrix2d K = Eigen::Matrix2d::Zero(), Wn = Eigen::Matrix2d::Zero();
    double wh = 0.0;
    int axis = 0, start_index = 0;
  };

  GyroCalibration gyro_;
  GyroParameters values_;
  Eigen::Matrix2d K_, Wn_;
  std::vector<std::string> starts_;
  std::vector<Eigen::Vector2d> w0_;
  std::optional<Eigen::Matrix2d> scatter_;
  std::vector<std::string> labels_;
  std::vector<Column> columns_;
  Eigen::MatrixXd covariance_;
  ParameterCovarianceSource covariance_source_ = ParameterCovarianceSource::kNone;
  std::string source_;
};

}  // namespace dtg
