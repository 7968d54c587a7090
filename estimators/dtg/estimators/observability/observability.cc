#include "dtg/estimators/observability/observability.h"

#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dtg/estimators/observability/thresholds.h"
#include "dtg/request_checks.h"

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

// One eliminated block of columns ("own", n of them) against the columns of the levels above it
// ("rest"): with its rows M = [A B], Q^T M = [[R11 R12], [0 R22]] and R11 = U S V^T,
//   X  = V_r S_r^-1 U_r^T R12            (A^+ B over the observable directions of A)
//   up = [U_null^T R12; R22]             (what B leaves over for the levels above)
// so that Cov_own = V_r S_r^-2 V_r^T + X Cov_rest X^T and Cov_own,rest = -X Cov_rest.
struct Factor {
  int n = 0;
  VectorXd s;  // singular values, padded with zeros to n
  MatrixXd V;  // n x n
  MatrixXd X;  // n x n_rest
  int rank = 0;
};

// M is taken (and let go once its QR holds a copy): a gyro's core rows are a large matrix.
Factor Eliminate(MatrixXd M, int n, double s_ref, double null_threshold, MatrixXd* up) {
  Factor f;
  f.n = n;
  const int n_rest = static_cast<int>(M.cols()) - n;
  f.s = VectorXd::Zero(n);
  f.V = MatrixXd::Identity(n, n);
  f.X = MatrixXd::Zero(n, n_rest);
  const int m = static_cast<int>(M.rows());
  if (m == 0) {
    up->resize(0, n_rest);
    return f;
  }
  const int k = std::min(m, static_cast<int>(M.cols()));
  const int k1 = std::min(k, n);
  Eigen::HouseholderQR<MatrixXd> qr(M);
  M = MatrixXd();
  const MatrixXd R = qr.matrixQR().topRows(k).triangularView<Eigen::Upper>();
  MatrixXd U = MatrixXd::Identity(k1, k1);
  if (k1 > 0) {
    // Small blocks (a start's w0, a gyro's K and Wn) get the one-sided Jacobi SVD, accurate to
    // the round-off of the block itself; large ones (a generic caller) the divide-and-conquer one.
    auto take = [&](const auto& svd) {
      f.s.head(svd.singularValues().size()) = svd.singularValues();
      f.V = svd.matrixV();
      U = svd.matrixU();
    };
    if (n <= 16)
      take(Eigen::JacobiSVD<MatrixXd>(R.topLeftCorner(k1, n),
                                      Eigen::ComputeFullU | Eigen::ComputeFullV));
    else
      take(Eigen::BDCSVD<MatrixXd>(R.topLeftCorner(k1, n),
                                   Eigen::ComputeFullU | Eigen::ComputeFullV));
  }
  while (f.rank < n && f.s(f.rank) / s_ref >= null_threshold) ++f.rank;
  const int r = std::min(f.rank, k1);
  const MatrixXd R12 = R.topRightCorner(k1, n_rest);
  if (n_rest > 0 && r > 0)
    f.X = f.V.leftCols(r) * f.s.head(r).cwiseInverse().asDiagonal() *
          (U.leftCols(r).transpose() * R12);
  up->resize((k1 - r) + (k - k1), n_rest);
  if (k1 - r > 0) up->topRows(k1 - r) = U.rightCols(k1 - r).transpose() * R12;
  if (k - k1 > 0) up->bottomRows(k - k1) = R.bottomRightCorner(k - k1, n_rest);
  return f;
}

// Cov_own of a factor given the covariance of its rest.
MatrixXd OwnCovariance(const Factor& f, const MatrixXd& cov_rest) {
  const MatrixXd Vr_s = f.V.leftCols(f.rank) * f.s.head(f.rank).cwiseInverse().asDiagonal();
  MatrixXd c = Vr_s * Vr_s.transpose();
  if (cov_rest.size() > 0) c.noalias() += f.X * cov_rest * f.X.transpose();
  return c;
}

struct Group {
  std::vector<int> core;                      // global column of each core slot
  std::vector<std::pair<int, int>> sub;       // global [begin, end) of each sub-block
  std::vector<std::vector<int>> rows_of_sub;  // rows touching each sub-block
  std::vector<int> core_rows;                 // rows touching the group but no sub-block
  std::vector<Factor> sub_factor;
  Factor core_factor;
};

// The Jacobian as the levels see it: each column's group (-1: shared), sub-block (-1: core) and
// slot within its block; the rows of each block; the column scales.
struct ArrowStructure {
  int n_cols = 0;
  int n_p = 0;  // shared columns
  int shared_begin = 0;
  std::vector<int> group_of, sub_of, slot_of;
  std::vector<Group> groups;
  std::vector<char> is_constraint;
  std::vector<int> shared_rows, shared_constraint_rows;  // rows touching only the shared group
  VectorXd scale;                                        // column norms (constraint rows left out)
};

// Gives every column its group, sub-block and slot; a partition that leaves a column out, or puts
// a sub-block outside its group or over another, is the caller's bug (std::logic_error).
void IndexColumns(const ArrowPartition& part, ArrowStructure* S) {
  const int n_groups = static_cast<int>(part.local_columns.size());
  if (!part.sub_blocks.empty() && static_cast<int>(part.sub_blocks.size()) != n_groups)
    throw std::logic_error("AnalyzeArrowJacobian: sub_blocks must be empty or one list per group");
  S->group_of.assign(S->n_cols, -2);
  S->sub_of.assign(S->n_cols, -1);
  S->slot_of.assign(S->n_cols, -1);
  S->groups.resize(n_groups);
  for (int g = 0; g < n_groups; ++g) {
    Group& G = S->groups[g];
    const auto [b, e] = part.local_columns[g];
    for (int c = b; c < e; ++c) S->group_of[c] = g;
    if (!part.sub_blocks.empty()) {
      for (const auto& [sb, se] : part.sub_blocks[g]) {
        if (sb < b || se > e || sb >= se)
          throw std::logic_error("AnalyzeArrowJacobian: a sub-block outside its group");
        const int s = static_cast<int>(G.sub.size());
        for (int c = sb; c < se; ++c) {
          if (S->sub_of[c] >= 0)
            throw std::logic_error("AnalyzeArrowJacobian: overlapping sub-blocks");
          S->sub_of[c] = s;
          S->slot_of[c] = c - sb;
        }
        G.sub.push_back({sb, se});
      }
    }
    for (int c = b; c < e; ++c)
      if (S->sub_of[c] < 0) {
        S->slot_of[c] = static_cast<int>(G.core.size());
        G.core.push_back(c);
      }
    G.rows_of_sub.resize(G.sub.size());
  }
  for (int c = part.shared_begin; c < part.shared_end; ++c) {
    S->group_of[c] = -1;
    S->slot_of[c] = c - part.shared_begin;
  }
  for (int c = 0; c < S->n_cols; ++c)
    if (S->group_of[c] == -2) throw std::logic_error("AnalyzeArrowJacobian: column in no group");
}

// Unit column norms make the thresholds relative to each parameter's own information, whatever
// its unit; the constraint rows are left out so that their large weight does not set the scale.
void ScaleColumns(const ceres::CRSMatrix& J, ArrowStructure* S) {
  VectorXd norm = VectorXd::Zero(S->n_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    if (S->is_constraint[r]) continue;
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) norm(J.cols[k]) += J.values[k] * J.values[k];
  }
  S->scale.resize(S->n_cols);
  for (int c = 0; c < S->n_cols; ++c) S->scale(c) = norm(c) > 0 ? std::sqrt(norm(c)) : 1.0;
}

// Hands every row to the one block it touches (a sub-block, else its group's core, else the
// shared group); a row over two local groups or two sub-blocks breaks the arrow (logic_error).
void AssignRows(const ceres::CRSMatrix& J, ArrowStructure* S) {
  for (int r = 0; r < J.num_rows; ++r) {
    int g_row = -1, s_row = -1;
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) {
      const int c = J.cols[k];
      const int g = S->group_of[c];
      if (g < 0) continue;
      if (g_row >= 0 && g_row != g)
        throw std::logic_error("AnalyzeArrowJacobian: a row touches two local groups");
      g_row = g;
      if (S->sub_of[c] >= 0) {
        if (s_row >= 0 && s_row != S->sub_of[c])
          throw std::logic_error("AnalyzeArrowJacobian: a row touches two sub-blocks");
        s_row = S->sub_of[c];
      }
    }
    if (S->is_constraint[r] && g_row >= 0)
      throw std::logic_error("AnalyzeArrowJacobian: a constraint row touches a local group");
    if (g_row < 0)
      (S->is_constraint[r] ? S->shared_constraint_rows : S->shared_rows).push_back(r);
    else if (s_row < 0)
      S->groups[g_row].core_rows.push_back(r);
    else
      S->groups[g_row].rows_of_sub[s_row].push_back(r);
  }
}

ArrowStructure MakeStructure(const ceres::CRSMatrix& J, const ArrowPartition& part,
                             const std::vector<int>& constraint_rows) {
  ArrowStructure S;
  S.n_cols = J.num_cols;
  S.n_p = part.shared_end - part.shared_begin;
  S.shared_begin = part.shared_begin;
  IndexColumns(part, &S);
  S.is_constraint.assign(J.num_rows, 0);
  for (int r : constraint_rows) S.is_constraint.at(r) = 1;
  ScaleColumns(J, &S);
  AssignRows(J, &S);
  return S;
}

// The reference: the largest singular value of the scaled Jacobian (constraint rows left out),
// by power iteration on Js^T Js, stopped when a step changes it by less than 1e-4 relative
// (the thresholds need it to a few percent at most). The rows are split into a fixed number of
// chunks whose partial products are summed in order, so the threads do not change the result.
double ReferenceSingularValue(const ceres::CRSMatrix& J, const ArrowStructure& S,
                              oneapi::tbb::task_arena& arena) {
  constexpr int kChunks = 8;
  const int n_cols = S.n_cols;
  double s_ref = 0.0;
  VectorXd x = VectorXd::Constant(n_cols, 1.0 / std::sqrt(std::max(1, n_cols)));
  VectorXd xs(n_cols), y(n_cols);
  std::vector<VectorXd> partial(kChunks, VectorXd(n_cols));
  const VectorXd inv_scale = S.scale.cwiseInverse();
  for (int it = 0; it < 100 && n_cols > 0; ++it) {
    xs = x.cwiseProduct(inv_scale);
    arena.execute([&] {
      oneapi::tbb::parallel_for(0, kChunks, [&](int chunk) {
        VectorXd& yc = partial[chunk];
        yc.setZero();
        const int r_begin = static_cast<int>(static_cast<long>(J.num_rows) * chunk / kChunks);
        const int r_end = static_cast<int>(static_cast<long>(J.num_rows) * (chunk + 1) / kChunks);
        for (int r = r_begin; r < r_end; ++r) {
          if (S.is_constraint[r]) continue;
          double row_dot = 0.0;
          for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) row_dot += J.values[k] * xs(J.cols[k]);
          for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) yc(J.cols[k]) += J.values[k] * row_dot;
        }
      });
    });
    y = partial[0];
    for (int chunk = 1; chunk < kChunks; ++chunk) y += partial[chunk];
    y = y.cwiseProduct(inv_scale);
    const double lambda = y.norm();
    if (!(lambda > 0.0)) break;
    const double previous = s_ref;
    s_ref = std::sqrt(lambda);
    x = y / lambda;
    if (std::abs(s_ref - previous) < 1e-4 * s_ref) break;
  }
  return s_ref <= 0.0 ? 1.0 : s_ref;
}

// Dense scaled rows over [own slots | core slots | shared slots] of group g (-1: the shared
// group alone); `sub` >= 0 puts that sub-block's n_own slots first.
MatrixXd ScaledRows(const ceres::CRSMatrix& J, const ArrowStructure& S,
                    const std::vector<int>& rows, int g, int n_own, int sub) {
  const int n_core = g >= 0 ? static_cast<int>(S.groups[g].core.size()) : 0;
  const int core_at = sub >= 0 ? n_own : 0;
  const int shared_at = core_at + n_core;
  MatrixXd M = MatrixXd::Zero(rows.size(), shared_at + S.n_p);
  for (size_t i = 0; i < rows.size(); ++i)
    for (int k = J.rows[rows[i]]; k < J.rows[rows[i] + 1]; ++k) {
      const int c = J.cols[k];
      const double v = J.values[k] / S.scale(c);
      if (S.group_of[c] < 0)
        M(i, shared_at + S.slot_of[c]) = v;
      else if (S.sub_of[c] >= 0)
        M(i, S.slot_of[c]) = v;
      else
        M(i, core_at + S.slot_of[c]) = v;
    }
  return M;
}

// Levels 1 and 2 of one group: each sub-block eliminated from its rows, then the core from what
// they leave with the group's other rows; returns the group's rank, *up the rows left for the
// shared level.
int EliminateGroup(const ceres::CRSMatrix& J, int g, double s_ref, double null_threshold,
                   ArrowStructure* S, MatrixXd* up) {
  Group& G = S->groups[g];
  const int n_core = static_cast<int>(G.core.size());
  int rank = 0;
  std::vector<MatrixXd> pieces;
  pieces.reserve(G.sub.size() + 1);
  G.sub_factor.reserve(G.sub.size());
  int up_rows = 0;
  for (size_t s = 0; s < G.sub.size(); ++s) {
    const int n_own = G.sub[s].second - G.sub[s].first;
    MatrixXd sub_up;
    G.sub_factor.push_back(
        Eliminate(ScaledRows(J, *S, G.rows_of_sub[s], g, n_own, static_cast<int>(s)), n_own, s_ref,
                  null_threshold, &sub_up));
    rank += G.sub_factor.back().rank;
    up_rows += static_cast<int>(sub_up.rows());
    pieces.push_back(std::move(sub_up));
  }
  pieces.push_back(ScaledRows(J, *S, G.core_rows, g, 0, -1));
  up_rows += static_cast<int>(pieces.back().rows());
  // Each piece goes once it is copied: the pieces and their stack are not held twice over.
  MatrixXd core_rows(up_rows, n_core + S->n_p);
  int at = 0;
  for (MatrixXd& p : pieces) {
    core_rows.middleRows(at, p.rows()) = p;
    at += static_cast<int>(p.rows());
    p = MatrixXd();
  }
  std::vector<MatrixXd>().swap(pieces);
  G.core_factor = Eliminate(std::move(core_rows), n_core, s_ref, null_threshold, up);
  return rank + G.core_factor.rank;
}

// Every group eliminated, their rests and the shared rows compressed into the shared level's
// rows Z; returns the groups' total rank. Groups are independent: a batch is eliminated in
// parallel, then its rests are appended in group order (the same compressed matrix for any
// number of threads; a batch bounds the rests held at once).
int EliminateGroups(const ceres::CRSMatrix& J, double s_ref, double null_threshold,
                    oneapi::tbb::task_arena& arena, ArrowStructure* S, RowCompressor* Z) {
  const int n_groups = static_cast<int>(S->groups.size());
  std::vector<int> group_rank(n_groups, 0);
  constexpr int kBatch = 256;
  std::vector<MatrixXd> ups(kBatch);
  int rank = 0;
  for (int batch = 0; batch < n_groups; batch += kBatch) {
    const int batch_end = std::min(n_groups, batch + kBatch);
    arena.execute([&] {
      oneapi::tbb::parallel_for(batch, batch_end, [&](int g) {
        group_rank[g] = EliminateGroup(J, g, s_ref, null_threshold, S, &ups[g - batch]);
      });
    });
    for (int g = batch; g < batch_end; ++g) {
      rank += group_rank[g];
      Z->Append(ups[g - batch]);
      ups[g - batch].resize(0, 0);
    }
  }
  Z->Append(ScaledRows(J, *S, S->shared_rows, -1, 0, -1));
  Z->Append(ScaledRows(J, *S, S->shared_constraint_rows, -1, 0, -1));
  return rank;
}

// Level 3: the SVD of everything the groups left over.
struct SharedLevel {
  VectorXd s;  // singular values, padded with zeros to n_p
  MatrixXd V;  // n_p x n_p
  int rank = 0;
};

SharedLevel EliminateShared(RowCompressor* Z, int n_p, double s_ref, double null_threshold) {
  SharedLevel p;
  p.s = VectorXd::Zero(n_p);
  p.V = MatrixXd::Identity(n_p, n_p);
  if (n_p == 0) return p;
  const MatrixXd& Zm = Z->Result();
  if (Zm.rows() > 0) {
    Eigen::BDCSVD<MatrixXd> svd(Zm, Eigen::ComputeFullV);
    p.s.head(svd.singularValues().size()) = svd.singularValues();
    p.V = svd.matrixV();
  }
  while (p.rank < n_p && p.s(p.rank) / s_ref >= null_threshold) ++p.rank;
  return p;
}

// Weight (relative to a direction's largest) below which a column's part in a null direction is
// round-off of the factorisations (~1e-15 relative), not a dependence on the column.
constexpr double kNullWeightFloor = 1e-6;

// Gathers the weak directions of every level. Null directions are gathered first and reported
// in one readable basis (ReadableNullBasis): any basis of the null space is as true as another.
// Near directions keep their own singular values.
class DirectionCollector {
 public:
  DirectionCollector(int n_cols, const ArrowAnalysisOptions& opt, JacobianAnalysis* out)
      : n_cols_(n_cols), opt_(opt), out_(out), in_null_(n_cols, 0) {}

  // A direction of the scaled columns (any norm) with its relative singular value.
  void Collect(const VectorXd& full, double rel) {
    if (rel < opt_.null_threshold) {
      null_vectors_.push_back(full / full.norm());
      null_rel_max_ = std::max(null_rel_max_, rel);
    } else {
      Add(full, rel);
    }
  }

  // The readable basis of the null space (reduced echelon form): a column-pivoted QR of N^T
  // picks k parameters that the null space moves most independently; B = N N[pivots]^-1 then
  // has, in direction j, weight 1 on pivot j and 0 on every other pivot: "moving parameter j (the
  // others held) drags exactly these along". Typically much sparser than the SVD's rotated basis.
  void AddNullBasis() {
    if (null_vectors_.empty()) return;
    const int k = static_cast<int>(null_vectors_.size());
    MatrixXd N(n_cols_, k);
    for (int j = 0; j < k; ++j) N.col(j) = null_vectors_[j];
    const Eigen::ColPivHouseholderQR<MatrixXd> qr(N.transpose());
    MatrixXd P(k, k);
    for (int j = 0; j < k; ++j) P.row(j) = N.row(qr.colsPermutation().indices()(j));
    const Eigen::FullPivLU<MatrixXd> lu(P);
    const MatrixXd B = lu.isInvertible() ? MatrixXd(N * lu.inverse()) : N;
    for (int j = 0; j < k; ++j) Add(B.col(j), null_rel_max_);
  }

  // Columns with weight in a null direction: they get no sigma.
  const std::vector<char>& InNull() const { return in_null_; }

 private:
  void Add(const VectorXd& full_scaled, double rel) {
    const VectorXd v = full_scaled / full_scaled.norm();
    const double vmax = v.cwiseAbs().maxCoeff();
    JacobianDirection d;
    d.relative_singular_value = rel;
    d.null = rel < opt_.null_threshold;
    std::vector<int> idx;
    // A column with weight in a null direction gets no sigma, so a null direction names every
    // such column, however small its weight (a plan report must not call a parameter
    // unobservable that no direction names); a near one only its significant columns.
    for (int c = 0; c < n_cols_; ++c) {
      const bool in_null = d.null && std::abs(v(c)) > kNullWeightFloor * vmax;
      if (in_null || std::abs(v(c)) >= opt_.significant_weight * vmax) idx.push_back(c);
      if (in_null) in_null_[c] = 1;
    }
    std::sort(idx.begin(), idx.end(),
              [&](int a, int b) { return std::abs(v(a)) > std::abs(v(b)); });
    for (int c : idx) {
      d.columns.push_back(c);
      d.weights.push_back(v(c));
    }
    out_->directions.push_back(std::move(d));
  }
  int n_cols_;
  const ArrowAnalysisOptions& opt_;
  JacobianAnalysis* out_;
  std::vector<char> in_null_;
  std::vector<VectorXd> null_vectors_;
  double null_rel_max_ = 0.0;
};

// Fills group G's core and sub-blocks of `full` from a move `shared` of the shared columns and
// `core` of its core columns (already including the core's response to `shared`): a direction
// of a level moves the levels below it.
void BackSubstitute(const Group& G, const VectorXd& core, const VectorXd& shared, VectorXd* full) {
  for (size_t i = 0; i < G.core.size(); ++i) (*full)(G.core[i]) = core(i);
  VectorXd rest(core.size() + shared.size());
  rest << core, shared;
  for (size_t s = 0; s < G.sub.size(); ++s)
    full->segment(G.sub[s].first, G.sub[s].second - G.sub[s].first) = -G.sub_factor[s].X * rest;
}

// Every direction below near_threshold, level by level, then sorted smallest first; returns
// which columns take part in a null direction.
std::vector<char> CollectDirections(const ArrowStructure& S, const SharedLevel& shared,
                                    double s_ref, const ArrowAnalysisOptions& opt,
                                    JacobianAnalysis* out) {
  DirectionCollector dirs(S.n_cols, opt, out);
  for (const Group& G : S.groups) {
    for (size_t s = 0; s < G.sub.size(); ++s) {
      const Factor& f = G.sub_factor[s];
      for (int i = 0; i < f.n; ++i) {
        const double rel = f.s(i) / s_ref;
        if (rel >= opt.near_threshold) continue;
        VectorXd full = VectorXd::Zero(S.n_cols);
        full.segment(G.sub[s].first, f.n) = f.V.col(i);
        dirs.Collect(full, rel);
      }
    }
    const Factor& f = G.core_factor;
    for (int i = 0; i < f.n; ++i) {
      const double rel = f.s(i) / s_ref;
      if (rel >= opt.near_threshold) continue;
      VectorXd full = VectorXd::Zero(S.n_cols);
      BackSubstitute(G, f.V.col(i), VectorXd::Zero(S.n_p), &full);
      dirs.Collect(full, rel);
    }
  }
  for (int i = 0; i < S.n_p; ++i) {
    const double rel = shared.s(i) / s_ref;
    if (rel >= opt.near_threshold) continue;
    VectorXd full = VectorXd::Zero(S.n_cols);
    full.segment(S.shared_begin, S.n_p) = shared.V.col(i);
    for (const Group& G : S.groups)
      BackSubstitute(G, -G.core_factor.X * shared.V.col(i), shared.V.col(i), &full);
    dirs.Collect(full, rel);
  }
  dirs.AddNullBasis();
  std::stable_sort(out->directions.begin(), out->directions.end(),
                   [](const JacobianDirection& a, const JacobianDirection& b) {
                     return a.relative_singular_value < b.relative_singular_value;
                   });
  return dirs.InNull();
}

// Covariance diagonal (scaled), pseudo-inverse over the observable directions, level by level:
// the shared covariance, then each group's [core; shared] from it, then each sub-block's from
// that. Groups are independent and write their own columns only.
void Sigmas(const ArrowStructure& S, const SharedLevel& shared, const std::vector<char>& in_null,
            oneapi::tbb::task_arena& arena, JacobianAnalysis* out) {
  const int n_p = S.n_p;
  MatrixXd cov_p = MatrixXd::Zero(n_p, n_p);
  if (shared.rank > 0)
    cov_p = shared.V.leftCols(shared.rank) *
            shared.s.head(shared.rank).cwiseAbs2().cwiseInverse().asDiagonal() *
            shared.V.leftCols(shared.rank).transpose();
  auto set_sigma = [&](int c, double var_scaled) {
    if (in_null[c]) return;
    out->sigma[c] = std::sqrt(std::max(0.0, var_scaled)) / S.scale(c);
  };
  for (int i = 0; i < n_p; ++i) set_sigma(S.shared_begin + i, cov_p(i, i));
  const VectorXd shared_scale = S.scale.segment(S.shared_begin, n_p).cwiseInverse();
  out->shared_covariance = shared_scale.asDiagonal() * cov_p * shared_scale.asDiagonal();
  arena.execute([&] {
    oneapi::tbb::parallel_for(0, static_cast<int>(S.groups.size()), [&](int g) {
      const Group& G = S.groups[g];
      const int n_core = static_cast<int>(G.core.size());
      MatrixXd cov_rest(n_core + n_p, n_core + n_p);
      cov_rest.topLeftCorner(n_core, n_core) = OwnCovariance(G.core_factor, cov_p);
      if (n_p > 0) {
        const MatrixXd cross = -G.core_factor.X * cov_p;
        cov_rest.topRightCorner(n_core, n_p) = cross;
        cov_rest.bottomLeftCorner(n_p, n_core) = cross.transpose();
        cov_rest.bottomRightCorner(n_p, n_p) = cov_p;
      }
      for (int i = 0; i < n_core; ++i) set_sigma(G.core[i], cov_rest(i, i));
      for (size_t s = 0; s < G.sub.size(); ++s) {
        const Factor& f = G.sub_factor[s];
        const VectorXd var =
            OwnCovariance(f, cov_rest).diagonal();  // 2 x 2: as cheap as the diagonal
        for (int i = 0; i < f.n; ++i) set_sigma(G.sub[s].first + i, var(i));
      }
    });
  });
}

}  // namespace

void ArrowAnalysisOptions::Validate() const {
  CheckInRange("request.null_threshold", "null_threshold", null_threshold, kThresholdRange, "");
  CheckInRange("request.near_threshold", "near_threshold", near_threshold,
               {null_threshold, 1.0, false, true}, "");
  CheckInRange("request.significant_weight", "significant_weight", significant_weight,
               {0.0, 1.0, false, false}, "");
  CheckInRange("request.num_threads", "num_threads", num_threads, kCountRange, "");
}

JacobianAnalysis AnalyzeArrowJacobian(const ceres::CRSMatrix& J, const ArrowPartition& part,
                                      const ArrowAnalysisOptions& opt,
                                      const std::vector<int>& constraint_rows) {
  opt.Validate();
  JacobianAnalysis out;
  out.columns = J.num_cols;
  out.sigma.assign(J.num_cols, std::nullopt);
  ArrowStructure S = MakeStructure(J, part, constraint_rows);
  // More slots than the machine has workers would only make oneTBB warn; the split of the work
  // does not depend on them.
  oneapi::tbb::task_arena arena(
      std::clamp(opt.num_threads, 1, std::max(1, oneapi::tbb::info::default_concurrency())));
  const double s_ref = ReferenceSingularValue(J, S, arena);
  RowCompressor Z(S.n_p);
  out.rank = EliminateGroups(J, s_ref, opt.null_threshold, arena, &S, &Z);
  const SharedLevel shared = EliminateShared(&Z, S.n_p, s_ref, opt.null_threshold);
  out.rank += shared.rank;
  out.largest_singular_value = s_ref;
  const std::vector<char> in_null = CollectDirections(S, shared, s_ref, opt, &out);
  Sigmas(S, shared, in_null, arena, &out);
  return out;
}

}  // namespace dtg
