// Observability and covariance of a least-squares problem from its Jacobian at the solution,
// exploiting the joint fit's block-arrow structure: columns split into "local" groups (one gyro:
// its K, Wn, wh and every w0 of its starts) that never share a row with another local group, and
// one "shared" group (the passport angles) that any row may touch.
//
// With the columns scaled to unit norm (D = diag of column norms, Js = J D^-1), for each local
// group g (rows R_g that touch it):
//   Js[R_g, g] = U_g S_g V_g^T                                    (thin SVD, rank r_g)
//   Z_g = U_perp^T Js[R_g, shared]                                 rows the group leaves over
// and the shared part is the SVD of Z = [Z_1; ...; Z_G; Js[rows touching no local group, shared]]
// = U_p S_p V_p^T. Then rank(J) = sum r_g + rank(Z) and the normal-equation blocks follow:
//   Cov_shared = V_p S_p^-2 V_p^T,   X_g = Js[R_g,g]^+ Js[R_g,shared],
//   Cov_g      = V_g S_g^-2 V_g^T + X_g Cov_shared X_g^T          (Schur complement, exact).
// Cost is linear in the number of groups; singular values come from the Jacobian itself (not
// from J^T J), so a relative threshold of 1e-8 stays far above the round-off floor (~1e-15).
//
// A direction is unobservable when its singular value relative to the largest one found is below
// `null_threshold`, near-unobservable below `near_threshold`. A null direction of the shared part
// also moves the local parameters by -X_g v (reported with it). The pseudo-inverse leaves out
// only the null directions; columns with weight in a null direction get no sigma.
#pragma once

#include <ceres/crs_matrix.h>

#include <optional>
#include <utility>
#include <vector>

namespace dtg {

struct ArrowPartition {
  std::vector<std::pair<int, int>> local_columns;  // [begin, end) of each local group
  int shared_begin = 0, shared_end = 0;            // [begin, end) of the shared group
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
  double largest_singular_value = 0.0;  // of the column-scaled Jacobian
  std::vector<std::optional<double>> sigma;      // per column, unscaled; nullopt in null space
  std::vector<JacobianDirection> directions;     // null first, then near, smallest first
};

struct ArrowAnalysisOptions {
  double null_threshold = 1e-8;   // relative singular value: unobservable below this
  double near_threshold = 1e-5;   // near-unobservable below this
  double significant_weight = 0.1;  // a column is named in a direction when |w| >= this * max|w|
};

// `constraint_rows` (rows that touch only the shared group, e.g. a gauge fixed by a soft
// constraint of large weight) take part in the factorization but not in the column norms nor in
// the reference singular value, so that their weight does not make every other direction look
// relatively small.
// Throws std::logic_error when a row touches two local groups (a bug in the caller's layout).
JacobianAnalysis AnalyzeArrowJacobian(const ceres::CRSMatrix& jacobian,
                                      const ArrowPartition& partition,
                                      const ArrowAnalysisOptions& options,
                                      const std::vector<int>& constraint_rows = {});

}  // namespace dtg
