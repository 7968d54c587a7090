// Observability and covariance of a least-squares problem from its Jacobian at the solution,
// exploiting the joint fit's nested block-arrow structure: columns split into "local" groups (one
// gyro) that never share a row with another local group, and one "shared" group (the passport
// angles) that any row may touch; inside a local group, optional "sub-blocks" (one start's w0)
// that never share a row with another sub-block, around the group's "core" (K, Wn, wh).
//
// With the columns scaled to unit norm (Js = J D^-1), the blocks are eliminated bottom-up, each
// by a QR of its rows and an SVD of its own R11 = U S V^T (see Eliminate in the .cc):
//   sub-block s of group g:  rows R_s over [w0_s | core_g | shared]  -> X_s, rows left over
//   core of group g:         those rows + rows with no sub-block over [core_g | shared] -> X_g
//   shared:                  everything left over, Z = U_p S_p V_p^T
// rank(J) = sum of the block ranks, and the covariance follows exactly (Schur complements):
//   Cov_shared = V_p S_p^-2 V_p^T,  Cov_core = V_g S_g^-2 V_g^T + X_g Cov_shared X_g^T, ...
// Cost is linear in the number of sub-blocks and groups, and every SVD is of a small block.
// The singular values of a level are those of its Schur complement (its columns' information
// once the levels below are free); they come from the Jacobian itself (not J^T J), so a relative
// threshold of 1e-8 stays far above the round-off floor (~1e-15). The reference is the largest
// singular value of the whole scaled Jacobian (power iteration).
//
// A direction is unobservable when its singular value relative to the reference is below
// `null_threshold`, near-unobservable below `near_threshold`. A direction of a level also moves
// the levels below it (-X v, reported with it). The pseudo-inverse leaves out only the null
// directions; columns with weight in a null direction get no sigma, and each is named in one.
#pragma once

#include <ceres/crs_matrix.h>

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

namespace dtg {

struct ArrowPartition {
  std::vector<std::pair<int, int>> local_columns;  // [begin, end) of each local group
  int shared_begin = 0, shared_end = 0;            // [begin, end) of the shared group
  // Empty, or per local group the [begin, end) of its sub-blocks (inside the group's range).
  std::vector<std::vector<std::pair<int, int>>> sub_blocks;
};

struct JacobianDirection {
  std::vector<int> columns;     // significant columns, largest weight first
  std::vector<double> weights;  // their components in the unit (scaled) direction vector
  double relative_singular_value = 0.0;
  bool null = false;  // below null_threshold (unobservable), else near-unobservable
};

struct JacobianAnalysis {
  int rank = 0;
  int columns = 0;
  double largest_singular_value = 0.0;        // of the column-scaled Jacobian
  std::vector<std::optional<double>> sigma;   // per column, unscaled; nullopt in null space
  std::vector<JacobianDirection> directions;  // null first, then near, smallest first
  // Full covariance of the shared columns, unscaled (pseudo-inverse: zero along null
  // directions), in the partition's order.
  Eigen::MatrixXd shared_covariance;
};

struct ArrowAnalysisOptions {
  double null_threshold = 1e-8;  // relative singular value: unobservable below this
  double near_threshold = 1e-5;  // near-unobservable below this
  // A column is named in a near-unobservable direction when |w| >= this * max|w|; a null
  // direction names every column with weight in it (above round-off), as those get no sigma.
  double significant_weight = 0.1;
  // Threads for the per-group eliminations and the power iteration; the result does not depend
  // on it (fixed work split, results combined in a fixed order).
  int num_threads = 1;

  // Throws dtg::Error (bad input, request.<field>): thresholds in (0, 1) with null_threshold <=
  // near_threshold, significant_weight in [0, 1] (0: name every column), num_threads >= 1.
  void Validate() const;
};

// `constraint_rows` (rows that touch only the shared group, e.g. a gauge fixed by a soft
// constraint of large weight) take part in the factorization but not in the column norms nor in
// the reference singular value, so that their weight does not make every other direction look
// relatively small.
// Throws std::logic_error when a row touches two local groups or two sub-blocks (a bug in the
// caller's layout).
JacobianAnalysis AnalyzeArrowJacobian(const ceres::CRSMatrix& jacobian,
                                      const ArrowPartition& partition,
                                      const ArrowAnalysisOptions& options,
                                      const std::vector<int>& constraint_rows = {});

}  // namespace dtg
