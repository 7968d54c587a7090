// The seed's two solutions of the 8-position method (docs/physics.md section 10).
//
// Analytic (seed eq. 7): every opposite pair (a, c) of a start gives, without w0,
//   K (J(a) - J(c)) + Wn (n(a) - n(c)) = w(a) - w(c),
// a column of [K Wn] M = W with M = [[dJ ...], [dn ...]] (4 x m) and W = [dw ...] (2 x m).
// With the seed's plan m = 4 and the system is solved exactly; with more pairs (several runs or
// base azimuths) in the least-squares sense, [K Wn] = W M^T (M M^T)^-1. Then, per start,
//   w0 = mean over its positions of (w - K J - Wn n).
// The wh term is not part of the seed's model (held at 0).
//
// Iterative (successive approximations): Wn = 0, then repeat
//   K  <- (W_1 - Wn N_1) J_1^+        (group 1: spin axis vertical, n ~ 0)
//   Wn <- (W_2 - K J_2) N_2^+         (group 2: spin axis horizontal)
// It converges iff the spectral radius of T = N_1 J_1^+ J_2 N_2^+ (similar to docs/physics.md's
// J_2 N_2^-1 N_1 J_1^-1) is below 1; its fixed point is the analytic solution when m = 4.
//
// Uncertainties: first order through the solve. The sensitivity of every parameter to every input
// current is in closed form (both methods solve X A = B with pair columns, differentiated once;
// O(1) per input); with the covariance of the mean currents that gives the parameters'.
#pragma once

#include "dtg/request_checks.h"

#include <Eigen/Core>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/estimators/seed/eight_position.h"

namespace dtg {

struct SeedSolution {
  Eigen::Matrix2d K_deg_h_mA = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d Wn_deg_h_g = Eigen::Matrix2d::Zero();
  std::vector<Eigen::Vector2d> w0_deg_h;  // per start, order of EightPositionProblem::starts
  int iterations = 0;                     // iterative only
  double spectral_radius = 0.0;           // iterative only: rho(T)
  bool converged = true;
};

// Request fields: tolerance, max_iterations (dtg/error.h).
inline constexpr Range kIterativeToleranceRange{0.0, 1.0, true, true};

struct IterativeOptions {
  double tolerance = 1e-13;  // stop when max |change| / max |value| of K and Wn falls below
  int max_iterations = 1000;
  // Throws dtg::Error (bad input, request.tolerance, request.max_iterations).
  void Validate() const;
};

// Throws dtg::Error (unanswerable) when M is singular, naming the group's positions.
SeedSolution SolveAnalytic(const EightPositionProblem& problem);
// Does not throw on divergence: returns converged = false with the spectral radius.
SeedSolution SolveIterative(const EightPositionProblem& problem, const IterativeOptions& options);

// First-order standard deviations of the seed's parameters from the problem's sigma_J (which it
// must have): the lean path for studies, without building a CalibrationResult. `iterative`
// differentiates the iteration instead of the direct solve.
struct SeedSigmas {
  std::array<double, kSeedParameterCount> gyro{};       // by position in kGyroParameterTable
  std::vector<std::array<double, kStartDriftSize>> w0;  // per start (problem.starts)
};
SeedSigmas SeedParameterSigmas(const EightPositionProblem& problem, bool iterative,
                               const IterativeOptions& options = {});

// Spectral radius of the iteration matrix T for this problem.
double IterationSpectralRadius(const EightPositionProblem& problem);

// Solves and fills the contract result (sigmas when the problem has them, residual, dof, chi2).
// The iterative one throws dtg::Error (unanswerable) when it diverges or does not converge.
CalibrationResult AnalyticCalibration(const std::vector<EightPositionProblem>& gyros);
CalibrationResult IterativeCalibration(const std::vector<EightPositionProblem>& gyros,
                                       const IterativeOptions& options);
// The same, letting each problem's observations go once they are used, before its start drifts'
// estimates are made (for a file of 10^5 starts, tens of MB each): what Calibrate calls.
CalibrationResult AnalyticCalibration(std::vector<EightPositionProblem>&& gyros);
CalibrationResult IterativeCalibration(std::vector<EightPositionProblem>&& gyros,
                                       const IterativeOptions& options);

}  // namespace dtg
