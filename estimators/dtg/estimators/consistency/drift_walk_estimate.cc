#include "dtg/estimators/consistency/drift_walk_estimate.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "dtg/current_model.h"
#include "dtg/estimators/consistency/drift_walk.h"
#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg {

double WalkLikelihood::LogLikelihood(double q2) const {
  double l = 0.0;
  for (std::size_t k = 0; k < lambda.size(); ++k) {
    const double v = 1.0 + q2 * lambda[k];
    l -= 0.5 * (std::log(v) + w[k] * w[k] / v);
  }
  return l;
}

double WalkLikelihood::Score(double q2) const {
  double s = 0.0;
  for (std::size_t k = 0; k < lambda.size(); ++k) {
    const double v = 1.0 + q2 * lambda[k];
    s += 0.5 * lambda[k] * (w[k] * w[k] / (v * v) - 1.0 / v);
  }
  return s;
}

double WalkLikelihood::Information(double q2) const {
  double info = 0.0;
  for (double l : lambda) {
    const double v = 1.0 + q2 * l;
    info += 0.5 * l * l / (v * v);
  }
  return info;
}

namespace {

// chi2(1) quantile 0.90, halved: the fall of the log-likelihood at a one-sided 95 % bound.
constexpr double kBound95Drop = 2.705543454095404 / 2.0;

// The root of the score in [lo, hi] (score(lo) > 0 >= score(hi)) by bisection on a log scale
// where both ends are positive: the score changes over decades of q^2.
double ScoreRoot(const WalkLikelihood& l, double lo, double hi) {
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = lo > 0 ? std::sqrt(lo * hi) : 0.5 * hi;
    (l.Score(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

void MaximiseWalkLikelihood(const WalkLikelihood& l, DriftWalkEstimate* out) {
  const double top = *std::max_element(l.lambda.begin(), l.lambda.end());
  out->u_q2_at_zero_deg2_h2_per_h = 1.0 / std::sqrt(l.Information(0.0));
  // The maximum over a grid of q^2 lambda_max from 1e-8 to 1e8 (and 0), then the score's root
  // between the best point's neighbours: robust to a likelihood that is not concave.
  std::vector<double> grid = {0.0};
  for (double e = -8.0; e <= 8.0 + 1e-9; e += 0.125) grid.push_back(std::pow(10.0, e) / top);
  std::size_t best = 0;
  double best_l = l.LogLikelihood(0.0);
  for (std::size_t i = 1; i < grid.size(); ++i) {
    const double v = l.LogLikelihood(grid[i]);
    if (v > best_l) {
      best_l = v;
      best = i;
    }
  }
  double q2 = 0.0;
  if (best > 0 || l.Score(0.0) > 0) {
    const double lo = best > 0 ? grid[best - 1] : 0.0;
    const double hi = best + 1 < grid.size() ? grid[best + 1] : grid.back();
    q2 = l.Score(lo) > 0 && l.Score(hi) <= 0 ? ScoreRoot(l, lo, hi) : grid[best];
  }
  out->q2_deg2_h2_per_h = q2;
  out->walk_deg_h_rth = std::sqrt(q2);
  out->u_q2_deg2_h2_per_h = 1.0 / std::sqrt(l.Information(q2));
  const double u = out->u_q2_deg2_h2_per_h;
  out->u_deg_h_rth.reset();
  out->dof = 0.0;
  if (q2 > 0) {
    out->u_deg_h_rth = u / (2.0 * out->walk_deg_h_rth);
    out->dof = 2.0 * q2 * q2 / (u * u);
  }
  const double at_max = l.LogLikelihood(q2);
  auto fall = [&](double x) { return at_max - l.LogLikelihood(x); };
  // Likelihood ratio of q = 0 against the maximum; q^2 >= 0 puts the null on the boundary, so
  // LR ~ (chi2(0) + chi2(1)) / 2 under it (Self and Liang 1987).
  const double lr = 2.0 * fall(0.0);
  out->p_value = lr > 0 ? 0.5 * std::erfc(std::sqrt(0.5 * lr)) : 1.0;
  // The upper bound: bracket by doubling above the maximum, then bisect.
  double lo = q2, hi = std::max(2.0 * q2, 1.0 / top);
  while (fall(hi) < kBound95Drop && hi < 1e300) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fall(mid) < kBound95Drop ? lo : hi) = mid;
  }
  out->upper95_deg_h_rth = std::sqrt(0.5 * (lo + hi));
  // The lower bound, where the likelihood at 0 has fallen by more than that.
  out->lower95_deg_h_rth = 0.0;
  if (fall(0.0) > kBound95Drop) {
    lo = 0.0;
    hi = q2;
    for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (fall(mid) < kBound95Drop ? hi : lo) = mid;
    }
    out->lower95_deg_h_rth = std::sqrt(0.5 * (lo + hi));
  }
}

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Column layout of the linearised model over every row: per gyro its K (4), Wn (4) and wh when
// fitted; per (gyro, start) its w0 (2); per estimated position label its angles (3).
struct Layout {
  std::map<std::string, int> gyro_first;
  std::map<std::string, bool> gyro_wh;
  std::map<std::pair<std::string, std::string>, int> start_first;
  std::map<std::string, int> label_first;
  int columns = 0;
};

Layout LayoutOf(const MeasurementSet& rows, const CalibrationResult& fit) {
  Layout c;
  for (const GyroCalibration& g : fit.gyros) {
    const Estimate* wh = g.parameters.Find(GyroParameterAt(Block::kAniso, 0));
    c.gyro_first[g.id] = c.columns;
    c.gyro_wh[g.id] = wh && wh->fitted;
    c.columns += kScaleSize + kGDriftSize + (c.gyro_wh[g.id] ? 1 : 0);
  }
  for (const MeasurementRow& r : rows.rows)
    if (c.start_first.try_emplace({r.gyro, r.start}, c.columns).second)
      c.columns += kStartDriftSize;
  if (fit.passport_deg)
    for (const auto& entry : *fit.passport_deg) {
      c.label_first[entry.first] = c.columns;
      c.columns += kAngleSize;
    }
  return c;
}

}  // namespace

DriftWalkEstimate EstimateDriftWalk(const MeasurementSet& rows, const CalibrationResult& fit,
                                    const StandPassport& angles, const Site& site) {
  DriftWalkEstimate out;
  const int n = static_cast<int>(rows.rows.size());
  if (n == 0) {
    out.not_estimated = "no rows";
    return out;
  }
  if (n > kMaxWalkEstimateRows) {
    out.not_estimated =
        fmt::format("{} rows, more than the estimator's {}", n, kMaxWalkEstimateRows);
    return out;
  }
  for (const MeasurementRow& r : rows.rows) {
    if (!r.sigma_J_mA || !((*r.sigma_J_mA).minCoeff() > 0.0)) {
      out.not_estimated = "the rows have no positive sigma_J (the noise the walk is told from)";
      return out;
    }
    if (!r.t_start_s || !r.duration_s) {
      out.not_estimated = "the rows have no dwell times (t_start_s, duration_s)";
      return out;
    }
  }
  std::map<std::string, const GyroCalibration*> gyro_of;
  for (const GyroCalibration& g : fit.gyros) gyro_of[g.id] = &g;
  const Layout c = LayoutOf(rows, fit);
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  // Whitened by the rows' sigmas: D^-1/2 G, D^-1/2 y.
  MatrixXd G = MatrixXd::Zero(2 * n, c.columns);
  VectorXd y(2 * n), s(2 * n);
  std::map<std::pair<std::string, std::string>, std::vector<int>> blocks;
  for (int i = 0; i < n; ++i) {
    const MeasurementRow& row = rows.rows[i];
    const auto g = gyro_of.find(row.gyro);
    const bool fitted = g != gyro_of.end() && g->second->drift_deg_h.count(row.start);
    if (!fitted) {
      out.not_estimated = "the fit has no values for gyro " + row.gyro + ", start " + row.start;
      return out;
    }
    const auto w0it = g->second->drift_deg_h.find(row.start);
    const GyroParameters p = g->second->Values();
    const double w0[2] = {w0it->second[0].value, w0it->second[1].value};
    const std::array<double, 3> a = angles.AnglesRad(row.position);
    const NominalRow nominal =
        NominalRowOf(SetPosition(row.theta_deg * kDegToRad, row.phi_deg * kDegToRad) *
                         R3(row.base_azimuth_deg * kDegToRad),
                     w_g);
    const auto label = c.label_first.find(row.position);
    CurrentJacobians H;
    const Eigen::Vector2d J = PredictCurrentsWithJacobians_mA(
        p.scale_deg_h_mA.data(), p.gdrift_deg_h_g.data(), p.wh_deg_h_g2, w0, a.data(), nominal, &H,
        {1.0, 1.0}, label != c.label_first.end());
    s.segment<2>(2 * i) = *row.sigma_J_mA;
    y.segment<2>(2 * i) = row.J_mA - J;
    const int gc = c.gyro_first.at(row.gyro);
    G.block<2, kScaleSize>(2 * i, gc) = H.scale;
    G.block<2, kGDriftSize>(2 * i, gc + kScaleSize) = H.gdrift;
    if (c.gyro_wh.at(row.gyro)) G.col(gc + kScaleSize + kGDriftSize).segment<2>(2 * i) = H.wh;
    G.block<2, kStartDriftSize>(2 * i, c.start_first.at({row.gyro, row.start})) = H.w0;
    if (label != c.label_first.end()) G.block<2, kAngleSize>(2 * i, label->second) = H.angles;
    blocks[{row.gyro, row.start}].push_back(i);
  }
  out.starts = static_cast<int>(blocks.size());
  // The walk per unit q^2 (q = 1 deg/h per root hour), block by block, whitened.
  MatrixXd W = MatrixXd::Zero(2 * n, 2 * n);
  for (const auto& [key, idx] : blocks) {
    if (static_cast<int>(idx.size()) > kMaxWalkBlockRows) {
      out.not_estimated = fmt::format(
          "a start with more than {} rows, whose walk the fit does not apply", kMaxWalkBlockRows);
      return out;
    }
    const MatrixXd C = StartWalkCovariance_mA2(rows, idx, gyro_of.at(key.first)->Values().K(), 1.0);
    for (std::size_t a = 0; a < idx.size(); ++a)
      for (std::size_t b = 0; b < idx.size(); ++b)
        W.block<2, 2>(2 * idx[a], 2 * idx[b]) = C.block<2, 2>(2 * a, 2 * b);
  }
  const VectorXd inv_s = s.cwiseInverse();
  G = inv_s.asDiagonal() * G;
  y = inv_s.cwiseProduct(y);
  W = inv_s.asDiagonal() * W * inv_s.asDiagonal();
  // The residual space: the orthogonal complement of G's columns (scaled to unit norm, so that the
  // rank does not depend on the parameters' units).
  VectorXd norm = G.colwise().norm().transpose();
  for (int k = 0; k < norm.size(); ++k) norm(k) = norm(k) > 0 ? 1.0 / norm(k) : 0.0;
  const Eigen::ColPivHouseholderQR<MatrixXd> qr(G * norm.asDiagonal());
  const int rank = static_cast<int>(qr.rank());
  out.contrasts = 2 * n - rank;
  if (out.contrasts == 0) {
    out.not_estimated = "no residual degree of freedom";
    return out;
  }
  const MatrixXd Q = qr.householderQ();
  const MatrixXd N = Q.rightCols(out.contrasts);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(N.transpose() * W * N);
  WalkLikelihood l;
  const VectorXd w = es.eigenvectors().transpose() * (N.transpose() * y);
  for (int k = 0; k < out.contrasts; ++k) {
    l.lambda.push_back(std::max(es.eigenvalues()(k), 0.0));
    l.w.push_back(w(k));
  }
  if (!(*std::max_element(l.lambda.begin(), l.lambda.end()) > 0)) {
    out.not_estimated = "the residuals do not see a walk (the fit absorbs it)";
    return out;
  }
  MaximiseWalkLikelihood(l, &out);
  return out;
}

}  // namespace dtg
