// The turn-on drift's random walk inside a start as a covariance of the rows' mean currents
// (docs/physics.md, "Honest uncertainty"). With b(t) the walk (E b(t)^2 = q^2 t) and row i
// averaging over its dwell [a_i, a_i + T_i] (a from the start's first sample):
//   cov(mean_i b, mean_j b) = q^2 (a_i + T_i / 2)   row i before row j
//   var(mean_i b)           = q^2 (a_i + T_i / 3)
// per axis in rate, deg^2/h^2; in current space times K^-1 K^-T. A constant added to every entry
// of one start (the choice of origin) is absorbed by its w0, so only the differences matter.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "dtg/estimators/seed/eight_position.h"
#include "dtg/measurements.h"

namespace dtg {

// n x n, deg^2/h^2, for dwells starting at t_start_s (any origin) lasting duration_s.
Eigen::MatrixXd DriftWalkCovariance(const std::vector<double>& t_start_s,
                                    const std::vector<double>& duration_s, double walk_deg_h_rth);

// The longest start whose rows get a dense covariance (the gate's projection and the joint fit's
// generalised least squares are O(n^2) to O(n^3) per start); longer starts keep the diagonal.
constexpr int kMaxWalkBlockRows = 512;

// The walk's covariance of the mean currents of one start's rows in current space, c_ij K^-1 K^-T,
// 2n x 2n mA^2 ordered (row 0 x, row 0 y, row 1 x, ...); the caller adds the rows' own variances.
// Every row must have its dwell times (HasDwellTimes).
Eigen::MatrixXd StartWalkCovariance_mA2(const MeasurementSet& set, const std::vector<int>& rows,
                                        const Eigen::Matrix2d& K_deg_h_mA, double walk_deg_h_rth);

// Whether every row of the set has the times the walk needs.
bool HasDwellTimes(const MeasurementSet& set);

// The seed problem's input covariance per start (EightPositionProblem::start_covariance_mA2),
// mA^2: the observations' own variances on the diagonal plus the walk between the observations
// of the start, from the rows each observation averaged (EightPositionProblem::set_rows); a start
// of more than kMaxWalkBlockRows rows keeps the diagonal, as in the gate and the joint fit.
std::vector<Eigen::MatrixXd> SeedInputCovariance(const EightPositionProblem& problem,
                                                 const MeasurementSet& set,
                                                 const Eigen::Matrix2d& K_deg_h_mA,
                                                 double walk_deg_h_rth);

}  // namespace dtg
