#include "dtg/estimators/seed/seed_solvers.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>

#include "dtg/error.h"

namespace dtg {

namespace {

template <typename T>
using V2 = Eigen::Matrix<T, 2, 1>;
template <typename T>
using M2 = Eigen::Matrix<T, 2, 2>;

double Magnitude(double v) { return std::fabs(v); }

// The measured currents of a problem as the scalar type of the solve.
template <typename T>
struct Currents {
  const EightPositionProblem& p;
  V2<T> J(int i) const { return p.observations[i].J_mA.template cast<T>(); }
};

template <typename T>
struct Solution {
  M2<T> K, Wn;
  std::vector<V2<T>> w0;
  int iterations = 0;
  bool converged = true;
};

// The model's rate residual (seed eq. 2, dtg_model.h) of one observation for a solution's K and
// Wn, with wh = 0 (not part of the seed's model).
template <typename T>
V2<T> SeedRateResidual(const Solution<T>& s, const PositionObservation& o, const V2<T>& J,
                       const V2<T>& w0) {
  CaseInputs<T> in;
  in.w_c_deg_h << T(o.w_deg_h(0)), T(o.w_deg_h(1)), T(0.0);
  in.n_c_g = o.n_g.cast<T>();
  return RateResidual_deg_h(s.K, s.Wn, T(0.0), w0, in, J);
}

// Column of the seed's system for one pair: [dJ; dn] and dw.
template <typename T>
void PairColumn(const EightPositionProblem& p, const Currents<T>& in, const OppositePair& pr,
                V2<T>* dJ, Eigen::Vector2d* dn, Eigen::Vector2d* dw) {
  *dJ = in.J(pr.a) - in.J(pr.c);
  *dn = (p.observations[pr.a].n_g - p.observations[pr.c].n_g).head<2>();
  *dw = p.observations[pr.a].w_deg_h - p.observations[pr.c].w_deg_h;
}

template <typename T>
void StartDrifts(const EightPositionProblem& p, const Currents<T>& in, Solution<T>* s) {
  s->w0.assign(p.starts.size(), V2<T>::Zero());
  std::vector<int> count(p.starts.size(), 0);
  for (size_t i = 0; i < p.observations.size(); ++i) {
    const PositionObservation& o = p.observations[i];
    // w - K J - Wn n: seed eq. 2 without w0 (and without wh, not in the seed's model).
    s->w0[o.start_index] -=
        SeedRateResidual(*s, o, in.J(static_cast<int>(i)), V2<T>(V2<T>::Zero()));
    ++count[o.start_index];
  }
  for (size_t k = 0; k < s->w0.size(); ++k) s->w0[k] /= T(count[k]);
}

template <typename T>
Solution<T> Analytic(const EightPositionProblem& p, const Currents<T>& in) {
  Eigen::Matrix<T, 2, 4> P;
  const size_t m = p.pairs[0].size() + p.pairs[1].size();
  V2<T> dJ;
  Eigen::Vector2d dn, dw;
  if (m == 4) {
    // The seed's case: exactly determined, solved directly (better conditioned than normal eqs).
    Eigen::Matrix<T, 4, 4> M;
    Eigen::Matrix<T, 2, 4> W;
    int k = 0;
    for (int g = 0; g < 2; ++g)
      for (const OppositePair& pr : p.pairs[g]) {
        PairColumn(p, in, pr, &dJ, &dn, &dw);
        M.col(k) << dJ, dn.cast<T>();
        W.col(k++) = dw.cast<T>();
      }
    P = W * M.inverse();
  } else {
    Eigen::Matrix<T, 4, 4> MMt = Eigen::Matrix<T, 4, 4>::Zero();
    Eigen::Matrix<T, 2, 4> WMt = Eigen::Matrix<T, 2, 4>::Zero();
    for (int g = 0; g < 2; ++g)
      for (const OppositePair& pr : p.pairs[g]) {
        PairColumn(p, in, pr, &dJ, &dn, &dw);
        Eigen::Matrix<T, 4, 1> col;
        col << dJ, dn.cast<T>();
        MMt += col * col.transpose();
        WMt += dw.cast<T>() * col.transpose();
      }
    P = WMt * MMt.inverse();
  }
  Solution<T> s;
  s.K = P.template leftCols<2>();
  s.Wn = P.template rightCols<2>();
  StartDrifts(p, in, &s);
  return s;
}

// Per-group sums of the iterative method: with them K and Wn updates are 2x2 products.
template <typename T>
struct GroupSums {
  M2<T> JJt = M2<T>::Zero(), WJt = M2<T>::Zero(), NJt = M2<T>::Zero();
  M2<T> NNt = M2<T>::Zero(), WNt = M2<T>::Zero(), JNt = M2<T>::Zero();
};

template <typename T>
GroupSums<T> SumsOf(const EightPositionProblem& p, const Currents<T>& in, int g) {
  GroupSums<T> s;
  V2<T> dJ;
  Eigen::Vector2d dn, dw;
  for (const OppositePair& pr : p.pairs[g]) {
    PairColumn(p, in, pr, &dJ, &dn, &dw);
    const V2<T> n = dn.cast<T>(), w = dw.cast<T>();
    s.JJt += dJ * dJ.transpose();
    s.WJt += w * dJ.transpose();
    s.NJt += n * dJ.transpose();
    s.NNt += n * n.transpose();
    s.WNt += w * n.transpose();
    s.JNt += dJ * n.transpose();
  }
  return s;
}

template <typename T>
Solution<T> Iterative(const EightPositionProblem& p, const Currents<T>& in,
                      const IterativeOptions& opt) {
  const GroupSums<T> g1 = SumsOf(p, in, 0), g2 = SumsOf(p, in, 1);
  const M2<T> inv_JJt1 = g1.JJt.inverse(), inv_NNt2 = g2.NNt.inverse();
  Solution<T> s;
  s.Wn = M2<T>::Zero();
  s.K = M2<T>::Zero();
  s.converged = false;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    const M2<T> K = (g1.WJt - s.Wn * g1.NJt) * inv_JJt1;
    const M2<T> Wn = (g2.WNt - K * g2.JNt) * inv_NNt2;
    double change = 0, size = 0;
    for (int k = 0; k < 4; ++k) {
      change = std::max({change, Magnitude(K(k) - s.K(k)), Magnitude(Wn(k) - s.Wn(k))});
      size = std::max({size, Magnitude(K(k)), Magnitude(Wn(k))});
    }
    s.K = K;
    s.Wn = Wn;
    s.iterations = it;
    if (!std::isfinite(change) || change > 1e12 * std::max(size, 1.0) || size > 1e30) break;
    if (it > 1 && change <= opt.tolerance * size) {
      s.converged = true;
      break;
    }
  }
  StartDrifts(p, in, &s);
  return s;
}

SeedSolution ToSeedSolution(const Solution<double>& s) {
  SeedSolution out;
  out.K_deg_h_mA = s.K;
  out.Wn_deg_h_g = s.Wn;
  out.w0_deg_h = s.w0;
  out.iterations = s.iterations;
  out.converged = s.converged;
  return out;
}

std::string GroupPositions(const EightPositionProblem& p, int g) {
  std::string s;
  for (const OppositePair& pr : p.pairs[g])
    s += fmt::format("{}{}/{}", s.empty() ? "" : ", ", p.observations[pr.a].label,
                     p.observations[pr.c].label);
  return s;
}

// Determinant of the Gram matrix G of the unit-normalised columns of M: the product of its
// eigenvalues (the squared singular values of the column-scaled M), each at most the number of
// columns. Fixed size: cheap enough for every solve.
double NormalisedGramDeterminant(const EightPositionProblem& p) {
  const Currents<double> in{p};
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
  V2<double> dJ;
  Eigen::Vector2d dn, dw;
  for (int g = 0; g < 2; ++g)
    for (const OppositePair& pr : p.pairs[g]) {
      PairColumn(p, in, pr, &dJ, &dn, &dw);
      Eigen::Vector4d col;
      col << dJ, dn;
      const double norm = col.norm();
      if (norm > 0) G += (col / norm) * (col / norm).transpose();
    }
  return G.determinant();
}

// Rank check of the seed's system in double, with a message that names the positions at fault.
void CheckSolvable(const EightPositionProblem& p) {
  // Fast path: with m columns every eigenvalue of G is at most m, so det(G) > 1e-10 m^3 bounds
  // lambda_min > 1e-10 and sigma_min / sigma_max > 1e-5 / m: well conditioned. The seed's plans
  // give det(G) ~ 1e-2. Anything else gets the SVD below.
  const double m = static_cast<double>(p.pairs[0].size() + p.pairs[1].size());
  if (NormalisedGramDeterminant(p) > 1e-10 * m * m * m) return;
  Eigen::Matrix<double, 4, Eigen::Dynamic> M(4, p.pairs[0].size() + p.pairs[1].size());
  std::array<Eigen::Matrix<double, 2, Eigen::Dynamic>, 2> dJ, dN;
  const Currents<double> in{p};
  int k = 0;
  for (int g = 0; g < 2; ++g) {
    dJ[g].resize(2, p.pairs[g].size());
    dN[g].resize(2, p.pairs[g].size());
    int j = 0;
    for (const OppositePair& pr : p.pairs[g]) {
      V2<double> dj;
      Eigen::Vector2d dn, dw;
      PairColumn(p, in, pr, &dj, &dn, &dw);
      M.col(k++) << dj, dn;
      dJ[g].col(j) = dj;
      dN[g].col(j++) = dn;
    }
  }
  // Columns scaled to unit length so that the test does not depend on units (mA vs g).
  Eigen::Matrix<double, 4, Eigen::Dynamic> Ms = M;
  for (int c = 0; c < Ms.cols(); ++c)
    if (Ms.col(c).norm() > 0) Ms.col(c).normalize();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ms);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv(0) > 0 && sv(sv.size() - 1) / sv(0) > 1e-7) return;
  // Which group? Group 1 fixes K through dJ, group 2 Wn through dn.
  auto rank2 = [](const Eigen::Matrix<double, 2, Eigen::Dynamic>& m) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> s(m);
    return s.singularValues()(0) > 0 && s.singularValues()(1) / s.singularValues()(0) > 1e-9;
  };
  std::string why;
  if (!rank2(dJ[0]))
    why = fmt::format("the current differences of group theta = {:g} deg ({}) are collinear",
                      p.group_theta_deg[0], GroupPositions(p, 0));
  else if (!rank2(dN[1]))
    why = fmt::format("the load-factor differences of group theta = {:g} deg ({}) are collinear",
                      p.group_theta_deg[1], GroupPositions(p, 1));
  else
    why = fmt::format("the two groups ({}; {}) do not separate K from Wn", GroupPositions(p, 0),
                      GroupPositions(p, 1));
  ThrowUnanswerable("seed.singular",
                    fmt::format("gyro '{}': the seed's system is singular: {}", p.gyro, why),
                    Reason::kSingular);
}

// The value of the seed's parameter at table position k from the solution's K and Wn.
template <typename T>
T SeedParameter(const Solution<T>& s, std::size_t k) {
  const ParameterInfo& info = kGyroParameterTable[k];
  const M2<T>& m = info.block == Block::kScale ? s.K : s.Wn;
  return info.sign > 0 ? m(info.row, info.col) : -m(info.row, info.col);
}

// Rows of the parameter Jacobian: the seed's parameters by table position, then each start's w0.
int W0Row(std::size_t start, int component) {
  return static_cast<int>(kSeedParameterCount + kStartDriftSize * start) + component;
}

// The sensitivities of X = [K Wn] (2 x 4, column-major vec: 8 rows) to every input current (2
// per observation: x, y), in closed form, O(1) per input. Both methods solve X A = B with pair
// columns m_j = [dJ; dn]_j, residuals E_j = dw_j - X m_j and
//   analytic:  A = sum_j m_j m_j^T,                       B = sum_j dw_j m_j^T
//   iterative (its fixed point): A = sum_j m_j u_j^T,     B = sum_j dw_j u_j^T,
//              u_j = [dJ; 0] in group 1 (the K update), [0; dn] in group 2 (the Wn update).
// An input current of axis c enters only its pair's dJ (sign +1 for the pair's a, -1 for its c),
// so d(X A) = dB gives dX = sign (E_j du_j^T - X e_c u_j^T) A^-1, du_j = e_c where u_j holds dJ.
// The iteration stops within its tolerance of the fixed point; so do these derivatives, which the
// Jets of the iteration itself would reach only with one pass per input (O(n^2)).
// Kept as the factors of those columns (O(pairs)) rather than as the 8 x 2n matrix DX (128 bytes
// an observation, as much as the observations themselves): a column is made where it is used,
// the same numbers each time.
class XSensitivity {
 public:
  XSensitivity(const EightPositionProblem& p, const Solution<double>& sol, bool iterative) {
    const int m = static_cast<int>(p.pairs[0].size() + p.pairs[1].size());
    Eigen::MatrixXd M(4, m), U(4, m);
    E_.resize(2, m);
    pair_of_.assign(p.observations.size(), {-1, 0});
    u_holds_dJ_.resize(m);
    X_ << sol.K, sol.Wn;
    const Currents<double> in{p};
    int j = 0;
    for (int g = 0; g < 2; ++g)
      for (const OppositePair& pr : p.pairs[g]) {
        V2<double> dJ;
        Eigen::Vector2d dn, dw;
        PairColumn(p, in, pr, &dJ, &dn, &dw);
        M.col(j) << dJ, dn;
        u_holds_dJ_[j] = !iterative || g == 0;
        if (!iterative)
          U.col(j) = M.col(j);
        else if (g == 0)
          U.col(j) << dJ, Eigen::Vector2d::Zero();
        else
          U.col(j) << Eigen::Vector2d::Zero(), dn;
        E_.col(j) = dw - X_ * M.col(j);
        pair_of_[pr.a] = {j, +1};
        pair_of_[pr.c] = {j, -1};
        ++j;
      }
    A_inv_ = (M * U.transpose()).inverse();
    M = Eigen::MatrixXd();                        // before the next product needs its room
    UtA_inv_.noalias() = U.transpose() * A_inv_;  // row j: u_j^T A^-1
  }

  // Column 2 o + c of DX: d vec(X) / d J_c of observation o (zero for one in no pair: it does
  // not enter K, Wn).
  Eigen::Matrix<double, 8, 1> Column(int o, int c) const {
    const auto [col, sign] = pair_of_[o];
    if (col < 0) return Eigen::Matrix<double, 8, 1>::Zero();
    Eigen::Matrix<double, 2, 4> dX = -X_.col(c) * UtA_inv_.row(col);
    if (u_holds_dJ_[col]) dX += E_.col(col) * A_inv_.row(c);
    dX *= sign;
    return Eigen::Map<const Eigen::Matrix<double, 8, 1>>(dX.data());
  }

 private:
  Eigen::Matrix<double, 2, 4> X_;
  Eigen::Matrix4d A_inv_;
  Eigen::MatrixXd E_, UtA_inv_;
  std::vector<std::pair<int, int>> pair_of_;  // per observation: its pair's column and sign
  std::vector<bool> u_holds_dJ_;
};

// First-order sigmas of the seed's parameters (table order), then of each start's w0, from the
// sensitivities DX of X = [K Wn], in O(inputs): with the input noise e, covariance C (per start:
// the observations' variances, or the start's block of problem.start_covariance_mA2),
//   dX = DX e,   dw0_s = -(1/n_s) (K S_s e + Y_s DX e),   Y_s = [sum J; sum n]^T (x) I_2,
// S_s summing the start's inputs per axis.
Eigen::VectorXd SeedSigmaVector(const EightPositionProblem& p, const Solution<double>& sol,
                                const XSensitivity& DX) {
  const int n_starts = static_cast<int>(p.starts.size());
  std::vector<std::vector<int>> obs_of(n_starts);
  for (size_t o = 0; o < p.observations.size(); ++o)
    obs_of[p.observations[o].start_index].push_back(static_cast<int>(o));
  // M C for the start's input covariance C: the start's block of start_covariance_mA2 (the walk),
  // else the observations' variances, applied as the diagonal they are (a dense 2 n_s square
  // would be quadratic in a start of many observations; the products are the same numbers).
  auto times_C = [&](const Eigen::MatrixXd& M, int st) -> Eigen::MatrixXd {
    if (p.start_covariance_mA2) return M * (*p.start_covariance_mA2)[st];
    const int n = static_cast<int>(obs_of[st].size());
    Eigen::VectorXd v(2 * n);
    for (int k = 0; k < n; ++k)
      v.segment<2>(2 * k) = p.observations[obs_of[st][k]].sigma_J_mA->cwiseAbs2();
    return M * v.asDiagonal();
  };
  auto columns = [&](int st) {  // the start's columns of DX
    Eigen::MatrixXd D(8, 2 * obs_of[st].size());
    for (size_t k = 0; k < obs_of[st].size(); ++k)
      for (int c = 0; c < 2; ++c) D.col(2 * k + c) = DX.Column(obs_of[st][k], c);
    return D;
  };
  // Each start's blocks are made again in the second pass instead of kept from the first: kept,
  // they would be three more copies of DX's size.
  Eigen::Matrix<double, 8, 8> SigmaX = Eigen::Matrix<double, 8, 8>::Zero();
  for (int st = 0; st < n_starts; ++st) {
    const Eigen::MatrixXd DXs = columns(st);
    SigmaX += times_C(DXs, st) * DXs.transpose();
  }
  Eigen::VectorXd out(kSeedParameterCount + kStartDriftSize * n_starts);
  for (std::size_t i = 0; i < kSeedParameterCount; ++i) {
    const ParameterInfo& info = kGyroParameterTable[i];
    const int e = (info.block == Block::kScale ? 0 : 4) + 2 * info.col + info.row;
    out(i) = std::sqrt(std::max(SigmaX(e, e), 0.0));
  }
  for (int st = 0; st < n_starts; ++st) {
    const int n = static_cast<int>(obs_of[st].size());
    Eigen::Vector4d y = Eigen::Vector4d::Zero();
    for (int o : obs_of[st]) {
      y.head<2>() += p.observations[o].J_mA;
      y.tail<2>() += p.observations[o].n_g.head<2>();
    }
    Eigen::Matrix<double, 2, 8> Y;
    for (int c = 0; c < 4; ++c) Y.middleCols<2>(2 * c) = y(c) * Eigen::Matrix2d::Identity();
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2, 2 * n);
    for (int k = 0; k < n; ++k) S.middleCols<2>(2 * k) = Eigen::Matrix2d::Identity();
    const Eigen::MatrixXd DXs = columns(st), SC = times_C(S, st);
    const Eigen::Matrix2d KS_C_SK = sol.K * (SC * S.transpose()) * sol.K.transpose();
    const Eigen::Matrix2d cross = sol.K * (SC * DXs.transpose()) * Y.transpose();
    const Eigen::Matrix2d V =
        (KS_C_SK + Y * SigmaX * Y.transpose() + cross + cross.transpose()) / double(n * n);
    for (int c = 0; c < kStartDriftSize; ++c)
      out(kSeedParameterCount + kStartDriftSize * st + c) = std::sqrt(std::max(V(c, c), 0.0));
  }
  return out;
}

// The gyro's estimates: K, Wn and each start's w0, with their sigmas when given.
void FillEstimates(const EightPositionProblem& p, const Solution<double>& s,
                   const std::optional<Eigen::VectorXd>& sigma, GyroCalibration* g) {
  g->id = p.gyro;
  GyroParameters gp;
  gp.SetK(s.K);
  gp.SetWn(s.Wn);
  g->SetValues(gp);
  for (std::size_t i = 0; i < kGyroParameterCount; ++i) {
    Estimate& e = g->parameters[kGyroParameterTable[i].name];
    if (!kGyroParameterTable[i].seed) {  // not in the seed's model (wh): held at 0
      e.value = 0.0;
      e.fitted = false;
    } else if (sigma) {
      e.sigma = (*sigma)(i);
    }
  }
  for (size_t st = 0; st < p.starts.size(); ++st) {
    std::array<Estimate, 2>& w0 = g->drift_deg_h[p.starts[st]];
    for (int c = 0; c < kStartDriftSize; ++c) {
      w0[c].value = s.w0[st](c);
      if (sigma) w0[c].sigma = (*sigma)(W0Row(st, c));
    }
  }
}

// The observations' rate residuals: their sum of squares, count and chi2 (with sigmas).
void SumResiduals(const EightPositionProblem& p, const Solution<double>& s, double* sum_sq,
                  double* chi2, int* n_res) {
  const Currents<double> in{p};
  for (size_t i = 0; i < p.observations.size(); ++i) {
    const PositionObservation& o = p.observations[i];
    const Eigen::Vector2d r =
        -SeedRateResidual(s, o, in.J(static_cast<int>(i)), s.w0[o.start_index]);
    *sum_sq += r.squaredNorm();
    *n_res += 2;
    if (o.sigma_J_mA) {
      // The residual's covariance from the current noise alone: K diag(sigma^2) K^T.
      const Eigen::Matrix2d C = s.K * o.sigma_J_mA->cwiseAbs2().asDiagonal() * s.K.transpose();
      *chi2 += r.dot(C.ldlt().solve(r));
    }
  }
}

// `sensitivity(p, solution)` gives DX, the sensitivities of [K Wn] to the input currents. With
// `owned` (the same problems, the caller's to let go), each problem's observations go once its
// residuals are summed, before its drift estimates are made: for a file of 10^5 starts both are
// tens of MB.
template <typename SolveDouble, typename Sensitivity>
CalibrationResult Calibrate(const std::vector<EightPositionProblem>& gyros, Method method,
                            SolveDouble solve_double, Sensitivity sensitivity,
                            std::vector<EightPositionProblem>* owned = nullptr) {
  CalibrationResult r;
  r.method = method;
  double sum_sq = 0, chi2 = 0;
  int n_res = 0;
  bool sigmas = true;
  for (std::size_t k = 0; k < gyros.size(); ++k) {
    const EightPositionProblem& p = gyros[k];
    const Solution<double> s = solve_double(p);
    std::optional<Eigen::VectorXd> sigma;
    if (p.has_sigmas) sigma = SeedSigmaVector(p, s, sensitivity(p, s));
    sigmas = sigmas && p.has_sigmas;
    SumResiduals(p, s, &sum_sq, &chi2, &n_res);
    if (owned) {
      EightPositionProblem& q = (*owned)[k];
      std::vector<PositionObservation>().swap(q.observations);
      std::vector<int>().swap(q.set_rows);
      std::vector<int>().swap(q.set_rows_begin);
      q.start_covariance_mA2.reset();
    }
    GyroCalibration g;
    FillEstimates(p, s, sigma, &g);
    r.gyros.push_back(std::move(g));
    const int n_par = W0Row(p.starts.size(), 0);
    r.parameter_count += n_par;
    r.rank += n_par;  // CheckSolvable guarantees full rank
  }
  r.dof = n_res - r.parameter_count;
  r.residual_rms_deg_h = n_res ? std::sqrt(sum_sq / n_res) : 0.0;
  if (sigmas) r.chi2 = chi2;
  return r;
}

}  // namespace

void IterativeOptions::Validate() const {
  CheckInRange("request.tolerance", "tolerance", tolerance, kIterativeToleranceRange, "");
  CheckInRange("request.max_iterations", "max_iterations", max_iterations, kCountRange, "");
}

double IterationSpectralRadius(const EightPositionProblem& p) {
  const Currents<double> in{p};
  const GroupSums<double> g1 = SumsOf(p, in, 0), g2 = SumsOf(p, in, 1);
  const Eigen::Matrix2d T = g1.NJt * g1.JJt.inverse() * g2.JNt * g2.NNt.inverse();
  // Eigenvalues of a 2x2: tr/2 +- sqrt(tr^2/4 - det); complex pair: |lambda| = sqrt(det).
  const double tr = T.trace(), det = T.determinant(), disc = tr * tr / 4 - det;
  if (disc >= 0) return std::fabs(tr / 2) + std::sqrt(disc);
  return std::sqrt(det);
}

SeedSigmas SeedParameterSigmas(const EightPositionProblem& problem, bool iterative,
                               const IterativeOptions& options) {
  if (!problem.has_sigmas)
    ThrowBadInput("seed.sigmas", "gyro '" + problem.gyro + "': no sigma_J to propagate");
  const Solution<double> sol = iterative ? Iterative(problem, Currents<double>{problem}, options)
                                         : Analytic(problem, Currents<double>{problem});
  const Eigen::VectorXd v = SeedSigmaVector(problem, sol, XSensitivity(problem, sol, iterative));
  SeedSigmas out;
  for (std::size_t i = 0; i < kSeedParameterCount; ++i) out.gyro[i] = v(i);
  out.w0.resize(problem.starts.size());
  for (std::size_t st = 0; st < problem.starts.size(); ++st)
    for (int c = 0; c < kStartDriftSize; ++c) out.w0[st][c] = v(W0Row(st, c));
  return out;
}

SeedSolution SolveAnalytic(const EightPositionProblem& problem) {
  CheckSolvable(problem);
  return ToSeedSolution(Analytic(problem, Currents<double>{problem}));
}

SeedSolution SolveIterative(const EightPositionProblem& problem, const IterativeOptions& options) {
  CheckSolvable(problem);
  SeedSolution s = ToSeedSolution(Iterative(problem, Currents<double>{problem}, options));
  s.spectral_radius = IterationSpectralRadius(problem);
  return s;
}

namespace {

CalibrationResult AnalyticOfEach(const std::vector<EightPositionProblem>& gyros,
                                 std::vector<EightPositionProblem>* owned) {
  for (const EightPositionProblem& p : gyros) CheckSolvable(p);
  int pairs = 0;
  for (const EightPositionProblem& p : gyros) pairs += p.pairs[0].size() + p.pairs[1].size();
  CalibrationResult r = Calibrate(
      gyros, Method::kAnalytic,
      [](const EightPositionProblem& p) { return Analytic(p, Currents<double>{p}); },
      [](const EightPositionProblem& p, const Solution<double>& s) {
        return XSensitivity(p, s, /*iterative=*/false);
      },
      owned);
  r.details.opposite_pairs = pairs;
  return r;
}

CalibrationResult IterativeOfEach(const std::vector<EightPositionProblem>& gyros,
                                  const IterativeOptions& options,
                                  std::vector<EightPositionProblem>* owned) {
  options.Validate();
  int max_iterations = 0;
  double max_rho = 0;
  for (const EightPositionProblem& p : gyros) {
    const SeedSolution s = SolveIterative(p, options);
    max_rho = std::max(max_rho, s.spectral_radius);
    max_iterations = std::max(max_iterations, s.iterations);
    if (!s.converged)
      ThrowUnanswerable(
          "iterative.diverged",
          fmt::format("gyro '{}': the iterative solution {} after {} iterations: the spectral "
                      "radius of its iteration matrix is {:.4g}{}. Use {}.",
                      p.gyro, s.spectral_radius >= 1 ? "diverges" : "did not converge",
                      s.iterations, s.spectral_radius,
                      s.spectral_radius >= 1
                          ? " (>= 1: the misalignment is too large for it)"
                          : " (close to 1: raise " + RequestField("max_iterations") + ")",
                      RequestField("method", "analytic")),
          Reason::kDiverged, IterationState{s.iterations, s.spectral_radius},
          s.spectral_radius >= 1
              ? std::vector<Remedy>{{"method", "analytic"}}
              : std::vector<Remedy>{{"max_iterations", ""}, {"method", "analytic"}});
  }
  CalibrationResult r = Calibrate(
      gyros, Method::kIterative,
      [&](const EightPositionProblem& p) { return Iterative(p, Currents<double>{p}, options); },
      [](const EightPositionProblem& p, const Solution<double>& s) {
        return XSensitivity(p, s, /*iterative=*/true);
      },
      owned);
  r.details.iterations = max_iterations;
  r.details.spectral_radius = max_rho;
  return r;
}

}  // namespace

CalibrationResult AnalyticCalibration(const std::vector<EightPositionProblem>& gyros) {
  return AnalyticOfEach(gyros, nullptr);
}

CalibrationResult AnalyticCalibration(std::vector<EightPositionProblem>&& gyros) {
  return AnalyticOfEach(gyros, &gyros);
}

CalibrationResult IterativeCalibration(const std::vector<EightPositionProblem>& gyros,
                                       const IterativeOptions& options) {
  return IterativeOfEach(gyros, options, nullptr);
}

CalibrationResult IterativeCalibration(std::vector<EightPositionProblem>&& gyros,
                                       const IterativeOptions& options) {
  return IterativeOfEach(gyros, options, &gyros);
}

}  // namespace dtg
