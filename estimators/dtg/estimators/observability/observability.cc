#include "dtg/estimators/observability/observability.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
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

Factor Eliminate(const MatrixXd& M, int n, double s_ref, double null_threshold, MatrixXd* up) {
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
  if (!part.sub_blocks.empty() && static_cast<int>(part.sub_blocks.size()) != n_groups)
    throw std::logic_error("AnalyzeArrowJacobian: sub_blocks must be empty or one list per group");

  // Column -> group (-1: shared), sub-block (-1: core) and slot within its block.
  std::vector<int> group_of(n_cols, -2), sub_of(n_cols, -1), slot_of(n_cols, -1);
  std::vector<Group> groups(n_groups);
  for (int g = 0; g < n_groups; ++g) {
    const auto [b, e] = part.local_columns[g];
    for (int c = b; c < e; ++c) group_of[c] = g;
    if (!part.sub_blocks.empty()) {
      for (const auto& [sb, se] : part.sub_blocks[g]) {
        if (sb < b || se > e || sb >= se)
          throw std::logic_error("AnalyzeArrowJacobian: a sub-block outside its group");
        const int s = static_cast<int>(groups[g].sub.size());
        for (int c = sb; c < se; ++c) {
          if (sub_of[c] >= 0)
            throw std::logic_error("AnalyzeArrowJacobian: overlapping sub-blocks");
          sub_of[c] = s;
          slot_of[c] = c - sb;
        }
        groups[g].sub.push_back({sb, se});
      }
    }
    for (int c = b; c < e; ++c)
      if (sub_of[c] < 0) {
        slot_of[c] = static_cast<int>(groups[g].core.size());
        groups[g].core.push_back(c);
      }
    groups[g].rows_of_sub.resize(groups[g].sub.size());
  }
  for (int c = part.shared_begin; c < part.shared_end; ++c) {
    group_of[c] = -1;
    slot_of[c] = c - part.shared_begin;
  }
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

  // Rows of each group and sub-block; rows touching only the shared group.
  std::vector<int> shared_rows, shared_constraint_rows;
  for (int r = 0; r < J.num_rows; ++r) {
    int g_row = -1, s_row = -1;
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) {
      const int c = J.cols[k];
      const int g = group_of[c];
      if (g < 0) continue;
      if (g_row >= 0 && g_row != g)
        throw std::logic_error("AnalyzeArrowJacobian: a row touches two local groups");
      g_row = g;
      if (sub_of[c] >= 0) {
        if (s_row >= 0 && s_row != sub_of[c])
          throw std::logic_error("AnalyzeArrowJacobian: a row touches two sub-blocks");
        s_row = sub_of[c];
      }
    }
    if (is_constraint[r] && g_row >= 0)
      throw std::logic_error("AnalyzeArrowJacobian: a constraint row touches a local group");
    if (g_row < 0)
      (is_constraint[r] ? shared_constraint_rows : shared_rows).push_back(r);
    else if (s_row < 0)
      groups[g_row].core_rows.push_back(r);
    else
      groups[g_row].rows_of_sub[s_row].push_back(r);
  }

  // The reference: the largest singular value of the scaled Jacobian (constraint rows left out),
  // by power iteration on Js^T Js, stopped when a step changes it by less than 1e-4 relative
  // (the thresholds need it to a few percent at most). The rows are split into a fixed number of
  // chunks whose partial products are summed in order, so the threads do not change the result.
  oneapi::tbb::task_arena arena(std::max(1, opt.num_threads));
  double s_ref = 0.0;
  {
    constexpr int kChunks = 8;
    VectorXd x = VectorXd::Constant(n_cols, 1.0 / std::sqrt(std::max(1, n_cols)));
    VectorXd xs(n_cols), y(n_cols);
    std::vector<VectorXd> partial(kChunks, VectorXd(n_cols));
    const VectorXd inv_scale = scale.cwiseInverse();
    for (int it = 0; it < 100 && n_cols > 0; ++it) {
      xs = x.cwiseProduct(inv_scale);
      arena.execute([&] {
        oneapi::tbb::parallel_for(0, kChunks, [&](int chunk) {
          VectorXd& yc = partial[chunk];
          yc.setZero();
          const int r_begin = static_cast<int>(static_cast<long>(J.num_rows) * chunk / kChunks);
          const int r_end = static_cast<int>(static_cast<long>(J.num_rows) * (chunk + 1) / kChunks);
          for (int r = r_begin; r < r_end; ++r) {
            if (is_constraint[r]) continue;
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
  }
  if (s_ref <= 0.0) s_ref = 1.0;

  // Dense scaled rows over [own slots | core slots | shared slots] of one group.
  auto fill = [&](const std::vector<int>& rows, int g, int n_own, int sub) {
    const int n_core = g >= 0 ? static_cast<int>(groups[g].core.size()) : 0;
    const int core_at = sub >= 0 ? n_own : 0;
    const int shared_at = core_at + n_core;
    MatrixXd M = MatrixXd::Zero(rows.size(), shared_at + n_p);
    for (size_t i = 0; i < rows.size(); ++i)
      for (int k = J.rows[rows[i]]; k < J.rows[rows[i] + 1]; ++k) {
        const int c = J.cols[k];
        const double v = J.values[k] / scale(c);
        if (group_of[c] < 0)
          M(i, shared_at + slot_of[c]) = v;
        else if (sub_of[c] >= 0)
          M(i, slot_of[c]) = v;
        else
          M(i, core_at + slot_of[c]) = v;
      }
    return M;
  };

  // Level 1 (sub-blocks) and level 2 (each group's core): eliminate, handing the rest upwards.
  // Groups are independent: a batch is eliminated in parallel, then its rests are appended in
  // group order (the same compressed matrix for any number of threads; a batch bounds the rests
  // held at once).
  RowCompressor Z(n_p);
  std::vector<int> group_rank(n_groups, 0);
  constexpr int kBatch = 256;
  std::vector<MatrixXd> ups(kBatch);
  for (int batch = 0; batch < n_groups; batch += kBatch) {
    const int batch_end = std::min(n_groups, batch + kBatch);
    arena.execute([&] {
      oneapi::tbb::parallel_for(batch, batch_end, [&](int g) {
        Group& G = groups[g];
        const int n_core = static_cast<int>(G.core.size());
        std::vector<MatrixXd> pieces;
        int up_rows = 0;
        for (size_t s = 0; s < G.sub.size(); ++s) {
          const int n_own = G.sub[s].second - G.sub[s].first;
          MatrixXd up;
          G.sub_factor.push_back(Eliminate(fill(G.rows_of_sub[s], g, n_own, static_cast<int>(s)),
                                           n_own, s_ref, opt.null_threshold, &up));
          group_rank[g] += G.sub_factor.back().rank;
          up_rows += static_cast<int>(up.rows());
          pieces.push_back(std::move(up));
        }
        pieces.push_back(fill(G.core_rows, g, 0, -1));
        up_rows += static_cast<int>(pieces.back().rows());
        MatrixXd core_rows(up_rows, n_core + n_p);
        int at = 0;
        for (const MatrixXd& p : pieces) {
          core_rows.middleRows(at, p.rows()) = p;
          at += static_cast<int>(p.rows());
        }
        G.core_factor = Eliminate(core_rows, n_core, s_ref, opt.null_threshold, &ups[g - batch]);
        group_rank[g] += G.core_factor.rank;
      });
    });
    for (int g = batch; g < batch_end; ++g) {
      out.rank += group_rank[g];
      Z.Append(ups[g - batch]);
      ups[g - batch].resize(0, 0);
    }
  }
  Z.Append(fill(shared_rows, -1, 0, -1));
  Z.Append(fill(shared_constraint_rows, -1, 0, -1));

  // Level 3: the shared part.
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
  out.largest_singular_value = s_ref;

  // Directions. A direction of a level moves the levels below it by back-substitution.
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
  // Null directions are gathered first: any basis of the null space is as true as another, so
  // they are reported in the most readable one (below); near directions keep their own
  // singular values.
  std::vector<VectorXd> null_vectors;
  double null_rel_max = 0.0;
  auto collect = [&](const VectorXd& full, double rel) {
    if (rel < opt.null_threshold) {
      null_vectors.push_back(full / full.norm());
      null_rel_max = std::max(null_rel_max, rel);
    } else {
      add_direction(full, rel);
    }
  };
  // Fills group g's core and sub-blocks of `full` from a move `shared` of the shared columns
  // and `core` of its core columns (already including the core's response to `shared`).
  auto back_substitute = [&](int g, const VectorXd& core, const VectorXd& shared, VectorXd* full) {
    const Group& G = groups[g];
    for (size_t i = 0; i < G.core.size(); ++i) (*full)(G.core[i]) = core(i);
    VectorXd rest(core.size() + shared.size());
    rest << core, shared;
    for (size_t s = 0; s < G.sub.size(); ++s)
      full->segment(G.sub[s].first, G.sub[s].second - G.sub[s].first) = -G.sub_factor[s].X * rest;
  };
  for (int g = 0; g < n_groups; ++g) {
    const Group& G = groups[g];
    for (size_t s = 0; s < G.sub.size(); ++s) {
      const Factor& f = G.sub_factor[s];
      for (int i = 0; i < f.n; ++i) {
        const double rel = f.s(i) / s_ref;
        if (rel >= opt.near_threshold) continue;
        VectorXd full = VectorXd::Zero(n_cols);
        full.segment(G.sub[s].first, f.n) = f.V.col(i);
        collect(full, rel);
      }
    }
    const Factor& f = G.core_factor;
    for (int i = 0; i < f.n; ++i) {
      const double rel = f.s(i) / s_ref;
      if (rel >= opt.near_threshold) continue;
      VectorXd full = VectorXd::Zero(n_cols);
      back_substitute(g, f.V.col(i), VectorXd::Zero(n_p), &full);
      collect(full, rel);
    }
  }
  for (int i = 0; i < n_p; ++i) {
    const double rel = s_p(i) / s_ref;
    if (rel >= opt.near_threshold) continue;
    VectorXd full = VectorXd::Zero(n_cols);
    full.segment(part.shared_begin, n_p) = V_p.col(i);
    for (int g = 0; g < n_groups; ++g)
      back_substitute(g, -groups[g].core_factor.X * V_p.col(i), V_p.col(i), &full);
    collect(full, rel);
  }
  // The readable basis of the null space (reduced echelon form): a column-pivoted QR of N^T picks
  // k parameters that the null space moves most independently; B = N N[pivots]^-1 then has, in
  // direction j, weight 1 on pivot j and 0 on every other pivot: "moving parameter j (the others
  // held) drags exactly these along". Typically much sparser than the SVD's rotated basis.
  if (!null_vectors.empty()) {
    const int k = static_cast<int>(null_vectors.size());
    MatrixXd N(n_cols, k);
    for (int j = 0; j < k; ++j) N.col(j) = null_vectors[j];
    const Eigen::ColPivHouseholderQR<MatrixXd> qr(N.transpose());
    MatrixXd P(k, k);
    for (int j = 0; j < k; ++j) P.row(j) = N.row(qr.colsPermutation().indices()(j));
    const Eigen::FullPivLU<MatrixXd> lu(P);
    const MatrixXd B = lu.isInvertible() ? MatrixXd(N * lu.inverse()) : N;
    for (int j = 0; j < k; ++j) add_direction(B.col(j), null_rel_max);
  }
  std::stable_sort(out.directions.begin(), out.directions.end(),
                   [](const JacobianDirection& a, const JacobianDirection& b) {
                     return a.relative_singular_value < b.relative_singular_value;
                   });

  // Covariance diagonal (scaled), pseudo-inverse over the observable directions, level by level.
  MatrixXd cov_p = MatrixXd::Zero(n_p, n_p);
  if (rank_p > 0)
    cov_p = V_p.leftCols(rank_p) * s_p.head(rank_p).cwiseAbs2().cwiseInverse().asDiagonal() *
            V_p.leftCols(rank_p).transpose();
  auto set_sigma = [&](int c, double var_scaled) {
    if (in_null[c]) return;
    out.sigma[c] = std::sqrt(std::max(0.0, var_scaled)) / scale(c);
  };
  for (int i = 0; i < n_p; ++i) set_sigma(part.shared_begin + i, cov_p(i, i));
  const VectorXd shared_scale = scale.segment(part.shared_begin, n_p).cwiseInverse();
  out.shared_covariance = shared_scale.asDiagonal() * cov_p * shared_scale.asDiagonal();
  arena.execute([&] {
    oneapi::tbb::parallel_for(0, n_groups, [&](int g) {
      const Group& G = groups[g];
      const int n_core = static_cast<int>(G.core.size());
      // Covariance of [core; shared] for this group.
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
  return out;
}

}  // namespace dtg
