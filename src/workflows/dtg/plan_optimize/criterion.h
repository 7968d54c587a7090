// Optimality criteria of plan search on the gyro parameters' covariance C, scaled per parameter:
// S = D C D, D = diag(w_p / s_p) (s_p: a gyro specification's tolerance or the reference plan's
// sigma; w_p a user weight; w_p = 0 leaves the parameter out):
//   A        the mean of diag(S), the mean scaled variance
//   D        det(S_scored)^(1/n), the geometric mean of the scaled variances' eigenvalues
//   minimax  max diag(S): the worst scaled variance (its square root: the worst scaled sigma)
// Smaller is better for all three.
#pragma once

#include <Eigen/Core>
#include <string>

namespace dtg::plan_opt {

enum class Criterion { kA, kD, kMinimax };

// "A", "D", "minimax"; anything else throws dtg::Error (bad input, `request.criterion`, naming
// the request field `criterion`).
Criterion ParseCriterion(const std::string& text);
const char* CriterionName(Criterion c);

double CriterionValue(Criterion c, const Eigen::MatrixXd& cov, const Eigen::VectorXd& factor);

// max_p factor_p sigma_p.
double WorstScaledSigma(const Eigen::MatrixXd& cov, const Eigen::VectorXd& factor);

}  // namespace dtg::plan_opt
