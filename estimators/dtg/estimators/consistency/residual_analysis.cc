#include "dtg/estimators/consistency/residual_analysis.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <tuple>
#include <unordered_map>

#include "dtg/current_model.h"
#include "dtg/estimators/consistency/drift_walk.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Columns: per gyro its own K (4), Wn (4), wh when fitted; shared by every gyro, per estimated
// position label its three angles (rad). A row touches its gyro's columns and the angles only, so
// each block's Jacobian is kept compact: [its gyro's columns | the angles].
struct Columns {
  std::unordered_map<std::string, int> gyro_index;  // into gyro_size
  std::vector<int> gyro_size;
  std::map<std::string, int> label_first;  // first angle column, from 0
  int angles = 0;
};

// One (gyro, start): the rows whose drift w0 is shared, eliminated as local columns.
// Its Jacobians are not kept (at ten thousand gyros they would be hundreds of MB): each pass
// evaluates them again from the rows; nor are its rows' sigmas (the diagonal of its covariance),
// read again from the rows (a file of 10^5 starts had 200 bytes a start here).
struct StartBlock {
  int gyro = 0;              // index into Columns::gyro_size
  int first = 0, count = 0;  // its rows (kept rows only): BlockRows::rows[first, first + count)
  // The walk's dense covariance, factored; null: diagonal (the rows' sigmas).
  std::unique_ptr<Eigen::LLT<MatrixXd>> llt;
  bool dense() const { return llt != nullptr; }
};

// Every block's rows (indices into the set) in one array.
struct StartBlocks {
  std::vector<int> rows;
  std::vector<StartBlock> blocks;
  std::vector<int> RowsOf(const StartBlock& b) const {
    return std::vector<int>(rows.begin() + b.first, rows.begin() + b.first + b.count);
  }
  int Row(const StartBlock& b, int k) const { return rows[b.first + k]; }
};

// The robust loss's weight rho'(s) of a row with squared whitened norm s (Ceres' Huber/Cauchy).
double LossWeight(JointLoss loss, double a, double s) {
  if (loss == JointLoss::kHuber) return s <= a * a ? 1.0 : a / std::sqrt(s);
  if (loss == JointLoss::kCauchy) return 1.0 / (1.0 + s / (a * a));
  return 1.0;
}

// Pseudo-inverse of a symmetric positive semi-definite matrix after scaling by the diagonal of
// `scale_from` (N itself unless given) to unit diagonal, and its rank (eigenvalues above 1e-12 of
// the largest). A Schur complement is scaled by the diagonal it had before the elimination:
// scaled by its own, a direction the elimination cancelled would blow round-off up to order one.
MatrixXd PseudoInverse(const MatrixXd& N, int* rank, const VectorXd* scale_from = nullptr) {
  const int n = static_cast<int>(N.rows());
  const VectorXd diag = scale_from ? *scale_from : VectorXd(N.diagonal());
  VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = diag(i) > 0 ? 1.0 / std::sqrt(diag(i)) : 1.0;
  const MatrixXd Ns = d.asDiagonal() * N * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(Ns);
  const VectorXd ev = es.eigenvalues();
  // Relative to the scaled matrix before elimination too (unit diagonal, top eigenvalue >= 1): a
  // complement that lost almost everything keeps round-off out of its rank.
  const double top = n ? std::max(ev.maxCoeff(), scale_from ? 1.0 : 0.0) : 0.0;
  VectorXd inv = VectorXd::Zero(n);
  *rank = 0;
  for (int i = 0; i < n; ++i)
    if (ev(i) > 1e-12 * top) {
      inv(i) = 1.0 / ev(i);
      ++*rank;
    }
  return d.asDiagonal() * es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose() *
         d.asDiagonal();
}

Eigen::Matrix2d PseudoInverse2(const Eigen::Matrix2d& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(m);
  Eigen::Vector2d inv = Eigen::Vector2d::Zero();
  const double top = std::max(es.eigenvalues().maxCoeff(), 0.0);
  for (int i = 0; i < 2; ++i)
    if (es.eigenvalues()(i) > 1e-9 * top) inv(i) = 1.0 / es.eigenvalues()(i);
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

// The rows of each (gyro, start), ascending, the starts in the order of their first row: the
// row indices sorted by their names' references, so that no name is copied per row (a map keyed
// by the names would hold a copy of both for every start).
struct RowsByStart {
  std::vector<int> rows;                  // grouped by (gyro, start)
  std::vector<std::pair<int, int>> runs;  // [first, last) of each group in `rows`
};
RowsByStart GroupByStart(const MeasurementSet& set) {
  auto key = [&](int i) {
    return std::tuple<const std::string&, const std::string&>(set.rows[i].gyro, set.rows[i].start);
  };
  RowsByStart out;
  out.rows.resize(set.rows.size());
  std::iota(out.rows.begin(), out.rows.end(), 0);
  std::stable_sort(out.rows.begin(), out.rows.end(), [&](int a, int b) { return key(a) < key(b); });
  for (int k = 0, n = static_cast<int>(out.rows.size()); k < n;) {
    int end = k + 1;
    while (end < n && !(key(out.rows[k]) < key(out.rows[end]))) ++end;
    out.runs.push_back({k, end});
    k = end;
  }
  std::sort(out.runs.begin(), out.runs.end(),
            [&](const auto& a, const auto& b) { return out.rows[a.first] < out.rows[b.first]; });
  return out;
}

struct Prior {
  int column = 0;
  double a = 0.0, b = 0.0;  // whitened row a * x = b
};

class Analyser {
 public:
  Analyser(const ResidualAnalysisInput& in, ResidualAnalysis* out) : in_(in), out_(out) {
    const MeasurementSet& set = *in.effective;
    has_sigmas_ = !set.rows.empty() && set.rows.front().sigma_J_mA.has_value();
    out_->has_sigmas = has_sigmas_;
    w_g_ = in.site.EarthRate_g_deg_h();
    // Each gyro's values once, not once per row.
    for (const GyroCalibration& g : in.result->gyros) gyros_[g.id] = {&g, g.Values()};
    out_->rows.resize(set.rows.size());
    for (size_t i = 0; i < set.rows.size(); ++i) {
      const MeasurementRow& row = set.rows[i];
      RowResidual& rr = out_->rows[i];
      rr.gyro = row.gyro;
      rr.start = row.start;
      rr.position = row.position;
      rr.line = row.line;
    }
  }

  // One system over every gyro: each gyro's columns are its own, the angles (when estimated) are
  // shared. The starts' w0 are eliminated block by block, then each gyro's columns, so the cost is
  // linear in the gyros and the only dense matrix is the angles' (an arrow, as the observability
  // analysis has it). Without estimated angles the gyros are independent systems.
  void Run() {
    const Columns c = LayoutOf(GyroIds(*in_.effective));
    if (c.angles > kMaxGlobalColumns) {
      out_->diagnostics = false;
      Note(fmt::format("{} stand angles: per-row diagnostics skipped", c.angles));
    }
    const StartBlocks blocks = BlocksOf(c);
    const Constraints cons = ConstraintsOf(c);
    Solve(c, blocks, cons);
  }

 private:
  Columns LayoutOf(const std::vector<std::string>& gyros) const {
    Columns c;
    for (const std::string& id : gyros) {
      c.gyro_index[id] = static_cast<int>(c.gyro_size.size());
      const auto fitted = gyros_.find(id);
      bool wh = false;
      if (fitted != gyros_.end()) {
        const auto& params = fitted->second.result->parameters;
        const Estimate* e = params.Find(GyroParameterAt(Block::kAniso, 0));
        wh = e && e->fitted;
      }
      c.gyro_size.push_back(kScaleSize + kGDriftSize + (wh ? 1 : 0));
    }
    if (in_.estimated_passport && in_.result->passport_deg)
      for (const auto& [label, a] : *in_.result->passport_deg) {
        c.label_first[label] = c.angles;
        c.angles += kAngleSize;
      }
    if (!in_.estimated_passport && HeldWithCovariance())
      for (const std::string& label : in_.held_labels) {
        c.label_first[label] = c.angles;
        c.angles += kAngleSize;
      }
    return c;
  }

  // The model of row i: residual and Jacobians (G: its gyro's columns, then the angles).
  void RowModel(int i, const Columns& c, Eigen::Ref<MatrixXd> G, Eigen::Ref<MatrixXd> L,
                Eigen::Ref<VectorXd> r) const {
    const MeasurementRow& row = in_.effective->rows[i];
    const FittedGyro& fitted = gyros_.at(row.gyro);
    const GyroParameters& p = fitted.values;
    const auto w0it = fitted.result->drift_deg_h.find(row.start);
    const double w0[2] = {w0it->second[0].value, w0it->second[1].value};
    const std::array<double, 3> ang = in_.angles.AnglesRad(row.position);
    const NominalRow nominal =
        NominalRowOf(SetPosition(row.theta_deg * kDegToRad, row.phi_deg * kDegToRad) *
                         R3(row.base_azimuth_deg * kDegToRad),
                     w_g_);
    CurrentJacobians H;
    const auto lit = c.label_first.find(row.position);
    const Eigen::Vector2d J = PredictCurrentsWithJacobians_mA(
        p.scale_deg_h_mA.data(), p.gdrift_deg_h_g.data(), p.wh_deg_h_g2, w0, ang.data(), nominal,
        &H, {1.0, 1.0}, lit != c.label_first.end());
    r = row.J_mA - J;
    G.setZero();
    const int pg = c.gyro_size[c.gyro_index.at(row.gyro)];
    G.block<2, kScaleSize>(0, 0) = H.scale;
    G.block<2, kGDriftSize>(0, kScaleSize) = H.gdrift;
    if (pg > kScaleSize + kGDriftSize) G.col(kScaleSize + kGDriftSize) = H.wh;
    if (lit != c.label_first.end()) G.block<2, kAngleSize>(0, pg + lit->second) = H.angles;
    L = H.w0;
  }

  Eigen::Vector2d SigmaOf(int i) const {
    const MeasurementRow& row = in_.effective->rows[i];
    if (!has_sigmas_) return {1.0, 1.0};
    return row.sigma_J_mA->cwiseMax(1e-300);
  }

  // The diagonal of a block's covariance: its rows' sigmas, x and y per row.
  VectorXd SdOf(const StartBlocks& blocks, const StartBlock& b) const {
    VectorXd sd(2 * b.count);
    for (int m = 0; m < b.count; ++m) sd.segment<2>(2 * m) = SigmaOf(blocks.Row(b, m));
    return sd;
  }
  // C^-1/2 m (L^-1 m); sd: SdOf(b).
  static MatrixXd Whiten(const StartBlock& b, const VectorXd& sd, const MatrixXd& m) {
    if (!b.dense()) return sd.cwiseInverse().asDiagonal() * m;
    return b.llt->matrixL().solve(m);
  }
  // L^-T w: C^-1 m from L^-1 m.
  static MatrixXd Dual(const StartBlock& b, const VectorXd& sd, const MatrixXd& whitened) {
    if (!b.dense()) return sd.cwiseInverse().asDiagonal() * whitened;
    return b.llt->matrixU().solve(whitened);
  }

  // Rows by (gyro, start), robust-rejected rows left out.
  StartBlocks BlocksOf(const Columns& c) {
    const MeasurementSet& set = *in_.effective;
    StartBlocks out;
    const RowsByStart by_start = GroupByStart(set);
    out.rows.reserve(by_start.rows.size());
    out.blocks.reserve(by_start.runs.size());
    for (const auto& [first, last] : by_start.runs) {
      StartBlock b;
      b.gyro = c.gyro_index.at(set.rows[by_start.rows[first]].gyro);
      b.first = static_cast<int>(out.rows.size());
      const int cols = c.gyro_size[b.gyro] + c.angles;
      const std::vector<int> rows(by_start.rows.begin() + first, by_start.rows.begin() + last);
      const int all = static_cast<int>(rows.size());
      MatrixXd G(2 * all, cols), L(2 * all, 2);  // for the residuals; not kept
      VectorXd r(2 * all);
      for (int k = 0; k < all; ++k) {
        const int i = rows[k];
        RowModel(i, c, G.middleRows(2 * k, 2), L.middleRows(2 * k, 2), r.segment(2 * k, 2));
        out_->rows[i].residual_mA = r.segment<2>(2 * k);
        if (in_.loss != JointLoss::kNone) {
          const Eigen::Vector2d z = r.segment<2>(2 * k).cwiseQuotient(SigmaOf(i));
          const double w = LossWeight(in_.loss, in_.loss_scale, z.squaredNorm());
          out_->rows[i].weight = w;
          // A row the loss weighs below one half is treated as rejected by the fit.
          if (w < 0.5) {
            out_->rows[i].residual_sigma = z;
            continue;
          }
        }
        out.rows.push_back(i);
        ++b.count;
      }
      if (b.count == 0) continue;
      AddWalk(set.rows[rows.front()].gyro, out, &b);
      out.blocks.push_back(std::move(b));
    }
    return out;
  }

  // The drift's random walk between the rows of the start (dtg/estimators/consistency/
  // drift_walk.h), in current space.
  void AddWalk(const std::string& gyro, const StartBlocks& blocks, StartBlock* b) {
    if (!(in_.drift_walk_deg_h_rth > 0) || !has_sigmas_) return;
    const MeasurementSet& set = *in_.effective;
    for (int m = 0; m < b->count; ++m) {
      const MeasurementRow& row = set.rows[blocks.Row(*b, m)];
      if (!row.t_start_s || !row.duration_s) {
        Note("the drift walk needs t_start_s and duration_s on every row: not applied");
        return;
      }
    }
    if (b->count > kMaxWalkBlockRows) {
      Note(fmt::format("a start with more than {} rows: its walk covariance not applied",
                       kMaxWalkBlockRows));
      return;
    }
    MatrixXd C = StartWalkCovariance_mA2(set, blocks.RowsOf(*b), gyros_.at(gyro).values.K(),
                                         in_.drift_walk_deg_h_rth);
    C.diagonal() += SdOf(blocks, *b).cwiseAbs2();
    auto llt = std::make_unique<Eigen::LLT<MatrixXd>>(C);
    if (llt->info() != Eigen::Success) {
      Note("a walk covariance was not positive definite: not applied");
      return;
    }
    b->llt = std::move(llt);
    out_->walk_applied = true;
  }

  bool HeldWithCovariance() const {
    const auto n = static_cast<Eigen::Index>(kAngleSize * in_.held_labels.size());
    return n > 0 && in_.held_covariance_rad2.rows() == n && in_.held_covariance_rad2.cols() == n &&
           in_.held_covariance_rad2.diagonal().maxCoeff() > 0.0;
  }

  // Passport priors (one whitened row each) and the inner constraints (one row per gauged
  // component over its angles),
  // as the joint fit has them; or, with the angles held at an uncertain passport, its covariance
  // as whitened rows (held). All on the angle columns only.
  struct Constraints {
    std::vector<Prior> priors;
    std::vector<VectorXd> gauge_rows;  // over the angles, one per gauged component
    std::vector<double> gauge_b;
    MatrixXd held;  // rows W with W^T W = C_a^-1 over the angle columns, centred at 0
  };
  // C_a = V diag(lambda) V^T: a row v / sqrt(lambda) per direction. A direction the passport
  // knows exactly (lambda ~ 0, e.g. an angle without a sigma) gets lambda = 1e-8 of the largest
  // (sigma 1e-4 of the largest sigma: as good as exact), so that the scaled pseudo-inverse keeps
  // the system's rank (information ratios within 1e8 of each other, far above its 1e-12).
  static constexpr double kExactVarianceRatio = 1e-8;
  MatrixXd HeldRows() const {
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(in_.held_covariance_rad2);
    const VectorXd& ev = es.eigenvalues();
    const double floor = ev.maxCoeff() * kExactVarianceRatio;
    MatrixXd W(ev.size(), ev.size());
    for (Eigen::Index k = 0; k < ev.size(); ++k)
      W.row(k) = es.eigenvectors().col(k).transpose() / std::sqrt(std::max(ev(k), floor));
    return W;
  }
  Constraints ConstraintsOf(const Columns& c) {
    Constraints out;
    if (!in_.estimated_passport) {
      if (HeldWithCovariance()) {
        out.held = HeldRows();
        out_->stand_applied = true;
      }
      return out;
    }
    bool gamma_prior = false;
    for (const auto& [label, first] : c.label_first) {
      const std::array<double, 3> est = in_.angles.AnglesRad(label);
      const auto e = in_.priors.positions.find(label);
      if (e == in_.priors.positions.end()) continue;
      const std::array<double, 3> prior = in_.priors.AnglesRad(label);
      for (int k = 0; k < kAngleSize; ++k) {
        if (!e->second.sigma_rad[k]) continue;
        const double s = *e->second.sigma_rad[k];
        out.priors.push_back({first + k, 1.0 / s, (prior[k] - est[k]) / s});
        if (k == kGamma) gamma_prior = true;
      }
    }
    if (c.label_first.empty()) return out;
    std::vector<InnerConstraint> gauges;
    if (in_.gauges) {
      gauges = *in_.gauges;
    } else if (!gamma_prior) {
      InnerConstraint mean;
      for (const auto& [label, first] : c.label_first)
        mean.weights[label] = {0.0, 0.0, 1.0 / static_cast<double>(c.label_first.size())};
      gauges.push_back(mean);
    }
    for (const InnerConstraint& g : gauges) {
      VectorXd row = VectorXd::Zero(c.angles);
      double at = 0.0;  // the constrained combination at the estimate
      for (const auto& [label, w] : g.weights) {
        const auto first = c.label_first.find(label);
        if (first == c.label_first.end()) continue;
        const std::array<double, 3> a = in_.angles.AnglesRad(label);
        for (int k = 0; k < kAngleSize; ++k) {
          row(first->second + k) = w[k] / in_.gauge_sigma_rad;
          at += w[k] * a[k];
        }
      }
      out.gauge_rows.push_back(row);
      out.gauge_b.push_back((g.value_rad - at) / in_.gauge_sigma_rad);
    }
    return out;
  }

  // A start block whitened, its w0 eliminated: the normal matrix over [gyro | angles] is
  // Ag^T Ag - (Al^T Ag)^T Ml_inv (Al^T Ag).
  struct Whitened {
    MatrixXd Ag, Al;
    VectorXd b;
    Eigen::Matrix2d Ml_inv;
  };
  Whitened WhitenBlock(const StartBlocks& blocks, const StartBlock& b, const Columns& c) const {
    const int n = b.count;
    MatrixXd G(2 * n, c.gyro_size[b.gyro] + c.angles), L(2 * n, 2);
    VectorXd r(2 * n);
    for (int m = 0; m < n; ++m)
      RowModel(blocks.Row(b, m), c, G.middleRows(2 * m, 2), L.middleRows(2 * m, 2),
               r.segment(2 * m, 2));
    const VectorXd sd = b.dense() ? VectorXd() : SdOf(blocks, b);
    Whitened w;
    w.Ag = Whiten(b, sd, G);
    w.Al = Whiten(b, sd, L);
    w.b = Whiten(b, sd, r);
    w.Ml_inv = (w.Al.transpose() * w.Al).inverse();
    return w;
  }
  // A gyro after its blocks: its normal equations [Ngg Nga; Nag Naa] x = [rg; ra], and the
  // pseudo-inverse of Ngg that eliminates it.
  struct GyroSystem {
    MatrixXd Ngg, Nga, Ngg_pinv;
    VectorXd rg;
    int rank = 0;
  };

  // The generalised least-squares solution by elimination, chi2, dof and the row diagnostics.
  // For a positive semi-definite N = [A B; B^T D], range(B) lies in range(A), so
  // rank(N) = rank(A) + rank(D - B^T A^+ B), and the blocks below form a generalised inverse of
  // N, under which the hat matrix (leverages, residual covariances) does not depend on the choice.
  void Solve(const Columns& c, const StartBlocks& start_blocks, const Constraints& cons) {
    const std::vector<StartBlock>& blocks = start_blocks.blocks;
    const int A = c.angles;
    const int gauge = static_cast<int>(cons.gauge_rows.size());
    std::vector<GyroSystem> gyro(c.gyro_size.size());
    for (size_t g = 0; g < gyro.size(); ++g) {
      const int p = c.gyro_size[g];
      gyro[g].Ngg = MatrixXd::Zero(p, p);
      gyro[g].Nga = MatrixXd::Zero(p, A);
      gyro[g].rg = VectorXd::Zero(p);
    }
    MatrixXd Saa = MatrixXd::Zero(A, A);
    VectorXd ra = VectorXd::Zero(A);
    VectorXd diag_a = VectorXd::Zero(A);  // Saa's diagonal before the gyros are eliminated
    int comps = 0;
    for (size_t k = 0; k < blocks.size(); ++k) {
      const Whitened w = WhitenBlock(start_blocks, blocks[k], c);
      const MatrixXd AlAg = w.Al.transpose() * w.Ag;  // 2 x (p + A)
      const MatrixXd N = w.Ag.transpose() * w.Ag - AlAg.transpose() * w.Ml_inv * AlAg;
      const VectorXd rhs =
          w.Ag.transpose() * w.b - AlAg.transpose() * (w.Ml_inv * (w.Al.transpose() * w.b));
      GyroSystem& s = gyro[blocks[k].gyro];
      const int p = static_cast<int>(s.rg.size());
      s.Ngg += N.topLeftCorner(p, p);
      s.Nga += N.topRightCorner(p, A);
      s.rg += rhs.head(p);
      Saa += N.bottomRightCorner(A, A);
      ra += rhs.tail(A);
      if (A) diag_a += N.bottomRightCorner(A, A).diagonal();
      comps += static_cast<int>(w.b.size());
    }
    int rank = 0;
    for (GyroSystem& s : gyro) {
      s.Ngg_pinv = PseudoInverse(s.Ngg, &s.rank);
      rank += s.rank;
      if (A == 0) continue;
      const MatrixXd PN = s.Ngg_pinv * s.Nga;  // p x A
      Saa -= s.Nga.transpose() * PN;
      ra -= PN.transpose() * s.rg;
    }
    for (const Prior& p : cons.priors) {
      Saa(p.column, p.column) += p.a * p.a;
      ra(p.column) += p.a * p.b;
      diag_a(p.column) += p.a * p.a;
    }
    if (cons.held.size()) {
      Saa += cons.held.transpose() * cons.held;
      diag_a += cons.held.cwiseAbs2().colwise().sum().transpose();
    }
    for (int k = 0; k < gauge; ++k) {
      Saa += cons.gauge_rows[k] * cons.gauge_rows[k].transpose();
      ra += cons.gauge_rows[k] * cons.gauge_b[k];
      diag_a += cons.gauge_rows[k].cwiseAbs2();
    }
    Saa = 0.5 * (Saa + Saa.transpose());  // the subtractions' round-off
    int rank_a = 0;
    const MatrixXd Sigma_aa = A ? PseudoInverse(Saa, &rank_a, &diag_a) : MatrixXd();
    rank += rank_a;
    const VectorXd delta_a = A ? VectorXd(Sigma_aa * ra) : VectorXd();
    std::vector<VectorXd> delta_g(gyro.size());
    for (size_t g = 0; g < gyro.size(); ++g)
      delta_g[g] =
          gyro[g].Ngg_pinv * (A ? VectorXd(gyro[g].rg - gyro[g].Nga * delta_a) : gyro[g].rg);

    double chi2 = 0.0;
    for (const Prior& p : cons.priors) chi2 += std::pow(p.b - p.a * delta_a(p.column), 2);
    for (int k = 0; k < gauge; ++k)
      chi2 += std::pow(cons.gauge_b[k] - cons.gauge_rows[k].dot(delta_a), 2);
    if (cons.held.size()) chi2 += (cons.held * delta_a).squaredNorm();
    // Each gyro's covariance of [its columns | angles], built when its first block needs it.
    std::vector<MatrixXd> local(gyro.size());
    for (size_t k = 0; k < blocks.size(); ++k) {
      const Whitened w = WhitenBlock(start_blocks, blocks[k], c);
      const int g = blocks[k].gyro;
      VectorXd delta(w.Ag.cols());
      delta << delta_g[g], delta_a;
      const VectorXd rest = w.b - w.Ag * delta;
      const Eigen::Vector2d dl = w.Ml_inv * (w.Al.transpose() * rest);
      const VectorXd e = rest - w.Al * dl;
      chi2 += e.squaredNorm();
      if (!out_->diagnostics) continue;
      if (!local[g].size()) local[g] = LocalCovariance(gyro[g], Sigma_aa);
      RowDiagnostics(start_blocks, blocks[k], w.Ag, w.Al, w.Ml_inv, local[g], e);
    }
    out_->chi2 += chi2;
    out_->dof += comps + static_cast<int>(cons.priors.size() + cons.held.rows()) + gauge - rank -
                 2 * static_cast<int>(blocks.size());
  }

  // The covariance of [gyro | angles] from the elimination:
  //   S_aa = Sigma_aa, S_ga = -Ngg^+ Nga S_aa, S_gg = Ngg^+ + Ngg^+ Nga S_aa Nag Ngg^+.
  static MatrixXd LocalCovariance(const GyroSystem& s, const MatrixXd& Sigma_aa) {
    const int p = static_cast<int>(s.rg.size());
    const int A = static_cast<int>(Sigma_aa.rows());
    if (A == 0) return s.Ngg_pinv;
    MatrixXd S(p + A, p + A);
    const MatrixXd PN = s.Ngg_pinv * s.Nga;
    const MatrixXd Sga = -PN * Sigma_aa;
    S.topLeftCorner(p, p) = s.Ngg_pinv - Sga * PN.transpose();
    S.topRightCorner(p, A) = Sga;
    S.bottomLeftCorner(A, p) = Sga.transpose();
    S.bottomRightCorner(A, A) = Sigma_aa;
    return S;
  }

  // Per row: v = C^-1 e (the dual residual), its covariance C^-1 - C^-1 G Sigma G^T C^-1 with
  // Sigma the full (globals, this block's w0) covariance, then the standardized residual, the
  // leverage and the outlier-shift statistic.
  void RowDiagnostics(const StartBlocks& blocks, const StartBlock& b, const MatrixXd& Ag,
                      const MatrixXd& Al, const Eigen::Matrix2d& Ml_inv, const MatrixXd& Sgg,
                      const VectorXd& e) {
    const int P = static_cast<int>(Ag.cols());
    const MatrixXd AlAg = Al.transpose() * Ag;
    const MatrixXd Slg = -Ml_inv * AlAg * Sgg;  // 2 x P
    const Eigen::Matrix2d Sll = Ml_inv + Ml_inv * AlAg * Sgg * AlAg.transpose() * Ml_inv;
    MatrixXd S(P + 2, P + 2);
    S.topLeftCorner(P, P) = Sgg;
    S.bottomLeftCorner(2, P) = Slg;
    S.topRightCorner(P, 2) = Slg.transpose();
    S.bottomRightCorner(2, 2) = Sll;
    MatrixXd A(Ag.rows(), P + 2);
    A << Ag, Al;
    const VectorXd sd = b.dense() ? VectorXd() : SdOf(blocks, b);
    const MatrixXd Ac = Dual(b, sd, A);  // C^-1 G (whitened columns brought back: L^-T L^-1 G)
    const MatrixXd AcS = Ac * S;
    const VectorXd v = Dual(b, sd, e);  // C^-1 (r - G delta)
    // diag blocks of C^-1.
    const int n = b.count;
    MatrixXd Cinv_rows;
    if (b.dense()) Cinv_rows = b.llt->solve(MatrixXd::Identity(2 * n, 2 * n));
    for (int k = 0; k < n; ++k) {
      Eigen::Matrix2d Ci;
      if (b.dense())
        Ci = Cinv_rows.block<2, 2>(2 * k, 2 * k);
      else
        Ci = sd.segment<2>(2 * k).cwiseAbs2().cwiseInverse().asDiagonal();
      const Eigen::Matrix2d V = Ci - AcS.middleRows(2 * k, 2) * Ac.middleRows(2 * k, 2).transpose();
      const Eigen::Vector2d vk = v.segment<2>(2 * k);
      RowResidual& rr = out_->rows[blocks.Row(b, k)];
      Eigen::Vector2d z, lev;
      for (int a = 0; a < 2; ++a) {
        z(a) = V(a, a) > 0 ? vk(a) / std::sqrt(V(a, a)) : 0.0;
        lev(a) = Ci(a, a) > 0 ? std::clamp(1.0 - V(a, a) / Ci(a, a), 0.0, 1.0) : 1.0;
      }
      rr.residual_sigma = z;
      rr.leverage = lev;
      const Eigen::Matrix2d Vinv = PseudoInverse2(V);
      rr.chi2_drop = vk.dot(Vinv * vk);
      rr.deleted_residual_mA = Vinv * vk;
    }
  }

  void Note(const std::string& s) {
    if (out_->note.find(s) != std::string::npos) return;
    out_->note += (out_->note.empty() ? "" : "; ") + s;
  }

  struct FittedGyro {
    const GyroCalibration* result = nullptr;
    GyroParameters values;
  };
  const ResidualAnalysisInput& in_;
  ResidualAnalysis* out_;
  std::map<std::string, FittedGyro> gyros_;
  bool has_sigmas_ = false;
  Eigen::Vector3d w_g_;
};

}  // namespace

ResidualAnalysis AnalyseResiduals(const ResidualAnalysisInput& in) {
  ResidualAnalysis out;
  Analyser(in, &out).Run();
  if (!out.has_sigmas && out.dof > 0) {
    // One noise level s^2 = chi2 / dof estimated from the residuals: the diagnostics are in it.
    const double s2 = out.chi2 / out.dof;
    for (RowResidual& r : out.rows) {
      if (r.residual_sigma && s2 > 0) *r.residual_sigma /= std::sqrt(s2);
      if (r.chi2_drop && s2 > 0) *r.chi2_drop /= s2;
    }
  }
  out.noise_dof = std::numeric_limits<double>::infinity();
  if (out.has_sigmas) {
    if (in.common_noise_dof > 0) {
      out.noise_dof = in.common_noise_dof;
    } else {
      // Rows with their own estimated sigmas: Welch-Satterthwaite over the residual's
      // components, each weighted by its share (1 - leverage) of chi2 and by the part of its
      // variance that was estimated (sigma_J^2 / sigma_eff^2).
      double num = 0.0, den = 0.0;
      for (size_t i = 0; i < out.rows.size(); ++i) {
        const MeasurementRow& raw = in.raw->rows[i];
        const MeasurementRow& eff = in.effective->rows[i];
        for (int a = 0; a < 2; ++a) {
          const double h = out.rows[i].leverage ? (*out.rows[i].leverage)(a) : 0.0;
          const double c = 1.0 - h;
          num += c;
          if (raw.sigma_dof && raw.sigma_J_mA && eff.sigma_J_mA && (*eff.sigma_J_mA)(a) > 0) {
            const double f = std::pow((*raw.sigma_J_mA)(a) / (*eff.sigma_J_mA)(a), 2);
            den += std::pow(c * f, 2) / *raw.sigma_dof;
          }
        }
      }
      if (den > 0) out.noise_dof = num * num / den;
    }
  }
  return out;
}

}  // namespace dtg
