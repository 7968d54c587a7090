#include "joint/arrow_analysis.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace dtg {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Keeps the row space of a tall matrix that arrives in pieces: whenever the buffer grows past a
// few times its width it is replaced by the R of its QR (same Gram matrix, so the same singular
// values and right singular vectors), which bounds memory for any number of gyros.
class RowCompressor {
 public:
  explicit RowCompressor(int cols) : cols_(cols), buffer_(0, cols) {}
  void Append(const MatrixXd& rows) {
    if (cols_ == 0 || rows.rows() == 0) return;
    const Eigen::Index old = buffer_.rows();
    buffer_.conservativeResize(old + rows.rows(), Eigen::NoChange);
    buffer_.bottomRows(rows.rows()) = rows;
    if (buffer_.rows() > 4 * cols_ + 64) Compress();
  }
  const MatrixXd& Result() {
    if (buffer_.rows() > cols_) Compress();
    return buffer_;
  }

 private:
  void Compress() {
    Eigen::HouseholderQR<MatrixXd> qr(buffer_);
    buffer_ = qr.matrixQR().topRows(cols_).triangularView<Eigen::Upper>();
  }
  int cols_;
  MatrixXd buffer_;
};

struct LocalFactor {
  int begin = 0, n = 0;
  VectorXd s;      // singular values, padded with zeros to n
  MatrixXd V;      // n x n right singular vectors
  MatrixXd X;      // n x n_shared: A^+ B (only the observable part of A)
  int rank = 0;
};

}  // namespace

namespace {

// SVD of a square, well-conditioned R = U S V^T through the eigen-decomposition of R^T R, about 3
// times faster than BDCSVD at the sizes of one gyro's block (136 columns: 5 ms against 15 ms).
// Squaring the matrix costs accuracy only for small singular values: an eigenvalue carries an
// absolute error of about eps lambda_max, so sigma_i / sigma_max >= 1e-5 keeps a relative error
// below 1e-6. Anything less well conditioned (the near- and unobservable cases whose thresholds
// are 1e-3 and 1e-8) returns false and gets the exact SVD.
bool SvdByGramEigen(const MatrixXd& R, VectorXd* s, MatrixXd* V, MatrixXd* U) {
  if (R.rows() != R.cols()) return false;
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(R.transpose() * R);
  if (es.info() != Eigen::Success) return false;
  const VectorXd& ev = es.eigenvalues();  // ascending
  if (!(ev(0) > 1e-10 * ev(ev.size() - 1))) return false;
  *s = ev.reverse().cwiseSqrt();
  *V = es.eigenvectors().rowwise().reverse();
  *U = R * (*V) * s->cwiseInverse().asDiagonal();
  return true;
}

}  // namespace

JacobianAnalysis AnalyzeArrowJacobian(const ceres::CRSMatrix& J, const ArrowPartition& part,
                                      const ArrowAnalysisOptions& opt,
                                      const std::vector<int>& constraint_rows) {
  const int n_cols = J.num_cols;
  const int n_p = part.shared_end - part.shared_begin;
  const int n_groups = static_cast<int>(part.local_columns.size());
  JacobianAnalysis out;
  out.columns = n_cols;
  out.sigma.assign(n_cols, std::nullopt);

  // Column -> group (-1: shared) and column norms.
  std::vector<int> group_of(n_cols, -2);
  for (int g = 0; g < n_groups; ++g)
    for (int c = part.local_columns[g].first; c < part.local_columns[g].second; ++c) group_of[c] = g;
  for (int c = part.shared_begin; c < part.shared_end; ++c) group_of[c] = -1;
  for (int c = 0; c < n_cols; ++c)
    if (group_of[c] == -2) throw std::logic_error("AnalyzeArrowJacobian: column in no group");
  std::vector<char> is_constraint(J.num_rows, 0);
  for (int r : constraint_rows) is_constraint.at(r) = 1;
  VectorXd norm = VectorXd::Zero(n_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    if (is_constraint[r]) continue;
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) norm(J.cols[k]) += J.values[k] * J.values[k];
  }
  VectorXd scale(n_cols);
  for (int c = 0; c < n_cols; ++c) scale(c) = norm(c) > 0 ? std::sqrt(norm(c)) : 1.0;

  // Rows of each local group; rows touching only the shared group.
  std::vector<std::vector<int>> rows_of(n_groups);
  std::vector<int> shared_rows, shared_constraint_rows;
  for (int r = 0; r < J.num_rows; ++r) {
    int g_row = -1;
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) {
      const int g = group_of[J.cols[k]];
      if (g < 0) continue;
      if (g_row >= 0 && g_row != g)
        throw std::logic_error("AnalyzeArrowJacobian: a row touches two local groups");
      g_row = g;
    }
    if (is_constraint[r] && g_row >= 0)
      throw std::logic_error("AnalyzeArrowJacobian: a constraint row touches a local group");
    (g_row >= 0 ? rows_of[g_row] : is_constraint[r] ? shared_constraint_rows : shared_rows)
        .push_back(r);
  }
  auto fill_rows = [&](const std::vector<int>& rows, int begin, int n, MatrixXd* A, MatrixXd* B) {
    A->setZero(rows.size(), n);
    B->setZero(rows.size(), n_p);
    for (size_t i = 0; i < rows.size(); ++i) {
      for (int k = J.rows[rows[i]]; k < J.rows[rows[i] + 1]; ++k) {
        const int c = J.cols[k];
        const double v = J.values[k] / scale(c);
        if (group_of[c] < 0)
          (*B)(i, c - part.shared_begin) = v;
        else
          (*A)(i, c - begin) = v;
      }
    }
  };

  // Pass 1: per group, a QR of [A B] (A: its own columns, B: the shared ones) reduces the rows to
  // at most n + n_p: Q^T [A B] = [[R11 R12], [0 R22]]; the SVD of the small R11 has A's singular
  // values. The Gram matrix of every shared column gives the reference value.
  std::vector<LocalFactor> local(n_groups);
  std::vector<MatrixXd> U_of(n_groups), R12_of(n_groups), R22_of(n_groups);
  double s_ref = 0.0;
  MatrixXd gram_shared = MatrixXd::Zero(n_p, n_p);
  for (int g = 0; g < n_groups; ++g) {
    LocalFactor& f = local[g];
    f.begin = part.local_columns[g].first;
    f.n = part.local_columns[g].second - f.begin;
    MatrixXd A, B;
    fill_rows(rows_of[g], f.begin, f.n, &A, &B);
    if (n_p > 0) gram_shared.noalias() += B.transpose() * B;
    const int m = static_cast<int>(A.rows());
    const int k = std::min(m, f.n + n_p);
    const int k1 = std::min(k, f.n);
    MatrixXd R(k, f.n + n_p);
    if (m > 0) {
      MatrixXd M(m, f.n + n_p);
      M << A, B;
      Eigen::HouseholderQR<MatrixXd> qr(M);
      R = qr.matrixQR().topRows(k).triangularView<Eigen::Upper>();
    }
    f.s = VectorXd::Zero(f.n);
    if (k1 > 0 && f.n > 0 && !SvdByGramEigen(R.topLeftCorner(k1, f.n), &f.s, &f.V, &U_of[g])) {
      Eigen::BDCSVD<MatrixXd> svd(R.topLeftCorner(k1, f.n), Eigen::ComputeFullU | Eigen::ComputeFullV);
      f.s.head(svd.singularValues().size()) = svd.singularValues();
      f.V = svd.matrixV();
      U_of[g] = svd.matrixU();
    } else if (!(k1 > 0 && f.n > 0)) {
      f.V = MatrixXd::Identity(f.n, f.n);
      U_of[g] = MatrixXd::Identity(k1, k1);
    }
    R12_of[g] = R.block(0, f.n, k1, n_p);
    R22_of[g] = R.bottomRightCorner(k - k1, n_p);
    if (f.n > 0) s_ref = std::max(s_ref, f.s(0));
  }
  MatrixXd A_shared, B_shared;
  fill_rows(shared_rows, 0, 0, &A_shared, &B_shared);
  if (n_p > 0) {
    gram_shared.noalias() += B_shared.transpose() * B_shared;
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(gram_shared, Eigen::EigenvaluesOnly);
    s_ref = std::max(s_ref, std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())));
  }
  if (s_ref <= 0.0) s_ref = 1.0;
  out.largest_singular_value = s_ref;

  // Pass 2: ranks, the part of the shared columns each group leaves over (R22, and R12 along
  // R11's null directions), X_g = A^+ B.
  RowCompressor Z(n_p);
  for (int g = 0; g < n_groups; ++g) {
    LocalFactor& f = local[g];
    while (f.rank < f.n && f.s(f.rank) / s_ref >= opt.null_threshold) ++f.rank;
    const MatrixXd& U = U_of[g];
    const MatrixXd& R12 = R12_of[g];
    const int k1 = static_cast<int>(U.rows());
    const int r = std::min(f.rank, k1);
    if (n_p > 0) {
      Z.Append(U.rightCols(k1 - r).transpose() * R12);
      Z.Append(R22_of[g]);
      const MatrixXd UtB = U.leftCols(r).transpose() * R12;
      f.X = f.V.leftCols(r) * f.s.head(r).cwiseInverse().asDiagonal() * UtB;
    } else {
      f.X.setZero(f.n, 0);
    }
    U_of[g].resize(0, 0);
    R12_of[g].resize(0, 0);
    R22_of[g].resize(0, 0);
    out.rank += f.rank;
  }
  Z.Append(B_shared);
  MatrixXd A_constraint, B_constraint;
  fill_rows(shared_constraint_rows, 0, 0, &A_constraint, &B_constraint);
  Z.Append(B_constraint);

  // The shared part.
  VectorXd s_p = VectorXd::Zero(n_p);
  MatrixXd V_p = MatrixXd::Identity(n_p, n_p);
  int rank_p = 0;
  if (n_p > 0) {
    const MatrixXd& Zm = Z.Result();
    if (Zm.rows() > 0) {
      Eigen::BDCSVD<MatrixXd> svd(Zm, Eigen::ComputeFullV);
      s_p.head(svd.singularValues().size()) = svd.singularValues();
      V_p = svd.matrixV();
    }
    while (rank_p < n_p && s_p(rank_p) / s_ref >= opt.null_threshold) ++rank_p;
  }
  out.rank += rank_p;

  // Directions.
  std::vector<char> in_null(n_cols, 0);
  auto add_direction = [&](const VectorXd& full_scaled, double rel) {
    const VectorXd v = full_scaled / full_scaled.norm();
    const double vmax = v.cwiseAbs().maxCoeff();
    JacobianDirection d;
    d.relative_singular_value = rel;
    d.null = rel < opt.null_threshold;
    std::vector<int> idx;
    for (int c = 0; c < n_cols; ++c) {
      if (std::abs(v(c)) >= opt.significant_weight * vmax) idx.push_back(c);
      if (d.null && std::abs(v(c)) > 1e-6 * vmax) in_null[c] = 1;
    }
    std::sort(idx.begin(), idx.end(),
              [&](int a, int b) { return std::abs(v(a)) > std::abs(v(b)); });
    for (int c : idx) {
      d.columns.push_back(c);
      d.weights.push_back(v(c));
    }
    out.directions.push_back(std::move(d));
  };
  for (const LocalFactor& f : local) {
    for (int i = 0; i < f.n; ++i) {
      const double rel = f.s(i) / s_ref;
      if (rel >= opt.near_threshold) continue;
      VectorXd full = VectorXd::Zero(n_cols);
      full.segment(f.begin, f.n) = f.V.col(i);
      add_direction(full, rel);
    }
  }
  for (int i = 0; i < n_p; ++i) {
    const double rel = s_p(i) / s_ref;
    if (rel >= opt.near_threshold) continue;
    VectorXd full = VectorXd::Zero(n_cols);
    full.segment(part.shared_begin, n_p) = V_p.col(i);
    for (const LocalFactor& f : local) full.segment(f.begin, f.n) = -f.X * V_p.col(i);
    add_direction(full, rel);
  }
  std::stable_sort(out.directions.begin(), out.directions.end(),
                   [](const JacobianDirection& a, const JacobianDirection& b) {
                     return a.relative_singular_value < b.relative_singular_value;
                   });

  // Covariance diagonal (scaled), pseudo-inverse over the observable directions.
  MatrixXd cov_p = MatrixXd::Zero(n_p, n_p);
  if (rank_p > 0)
    cov_p = V_p.leftCols(rank_p) * s_p.head(rank_p).cwiseAbs2().cwiseInverse().asDiagonal() *
            V_p.leftCols(rank_p).transpose();
  auto set_sigma = [&](int c, double var_scaled) {
    if (in_null[c]) return;
    out.sigma[c] = std::sqrt(std::max(0.0, var_scaled)) / scale(c);
  };
  for (int i = 0; i < n_p; ++i) set_sigma(part.shared_begin + i, cov_p(i, i));
  for (const LocalFactor& f : local) {
    const int r = f.rank;
    const MatrixXd Vr_s = f.V.leftCols(r) * f.s.head(r).cwiseInverse().asDiagonal();
    VectorXd var = Vr_s.cwiseAbs2().rowwise().sum();
    if (n_p > 0) var += ((f.X * cov_p).cwiseProduct(f.X)).rowwise().sum();
    for (int i = 0; i < f.n; ++i) set_sigma(f.begin + i, var(i));
  }
  return out;
}

}  // namespace dtg
