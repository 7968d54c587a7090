// The Jacobian of a ceres::Problem at its current values, as a CRS matrix without explicit
// zeros, for the observability analysis and the sigmas.
//
// Why not ceres::Problem::Evaluate: it stores every (residual block, parameter block) pair
// densely, so a gyro's block (gyro_block_residual.h) brings a zero for every other start's w0
// into each row, and its CRS writer was, after the solve itself, the largest cost of a fit over
// thousands of gyros (docs/benchmarks.md). Here each residual block is evaluated once and only its
// non-zero derivatives are written.
#pragma once

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include <vector>

namespace dtg {

// Rows in the order of `residual_blocks`, columns in the order of `variable_blocks` (each
// contributes its size; blocks not listed are held and get no columns); *cost = 1/2 |r|^2.
// Returns false, computing nothing, when a residual block has a loss function or a parameter
// block a manifold (the caller then uses Problem::Evaluate, which applies them).
bool EvaluateSparseJacobian(const ceres::Problem& problem,
                            const std::vector<ceres::ResidualBlockId>& residual_blocks,
                            const std::vector<double*>& variable_blocks, double* cost,
                            ceres::CRSMatrix* jacobian);

}  // namespace dtg
