// How a drift of w0 inside a start biases the gyro parameters of a plan (issue 15, item 3), from
// the estimate's gain with respect to each visit's mean currents (information.h): a drift b(t)
// of the start shifts a visit's mean currents by -K^-1 mean(b over its dwell) (the model is
// linear in the drift), and the estimate by gain x that shift. A constant b is absorbed by the
// start's w0; what is left depends on the order of the visits.
//   linear drift b = r t (r in deg/h per hour): bias = M r, M = sum_v gain_v (-K^-1) t_mid_v;
//     score: max_p factor_p |M_p| (the worst scaled bias per deg/h/h of drift rate, worst
//     direction of r)
//   random walk, E b(t)^2 = q^2 t (the drift-walk model of the consistency gate,
//     estimators/dtg/estimators/consistency/drift_walk.h): the dwell means of one start have
//     cov = q^2 (a_i + T_i/2) for visit i before j and q^2 (a_i + T_i/3) on the diagonal
//     (a_i: start of the dwell since turn-on, T_i: the dwell), so the bias has covariance
//     sum_s sum_ij cov_ij gain_i K^-1 K^-T gain_j^T; score: max_p factor_p sigma_p of it.
// Times follow the simulator's time line of a start (settle, then dwell, per position).
#pragma once

#include <Eigen/Core>

#include "dtg/plan_optimize/information.h"

namespace dtg::plan_opt {

struct DriftScore {
  Eigen::MatrixXd linear_bias;  // M, gyro x 2, per deg/h/h
  Eigen::VectorXd walk_sigma;   // per gyro parameter, in its unit
  double linear = 0.0;          // worst scaled |M_p|
  double walk = 0.0;            // worst scaled walk sigma
};

DriftScore DriftOf(const Evaluation& e, const Eigen::Matrix2d& K, double q_deg_h_per_rth,
                   const Eigen::VectorXd& factor);

}  // namespace dtg::plan_opt
