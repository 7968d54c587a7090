#include "dtg/estimators/stand_uncertainty.h"

#include <cmath>

#include "dtg/estimators/consistency/statistics.h"
#include "dtg/estimators/fitted_outputs.h"

namespace dtg {

namespace {

constexpr double kStep_rad = 1e-5;

}  // namespace

Eigen::MatrixXd StandCovariance(const std::function<CalibrationResult(const StandPassport&)>& solve,
                                const StandPassport& passport,
                                const std::vector<std::string>& labels,
                                const CalibrationResult& result) {
  const Eigen::MatrixXd C = passport.CovarianceOf(labels);
  const int n_angles = static_cast<int>(C.rows());
  std::vector<int> uncertain;  // angles with a non-zero variance
  for (int i = 0; i < n_angles; ++i)
    if (C(i, i) > 0.0) uncertain.push_back(i);
  if (uncertain.empty()) return {};
  const int n_out = static_cast<int>(FittedValues(result).size());
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n_out, static_cast<int>(uncertain.size()));
  for (size_t c = 0; c < uncertain.size(); ++c) {
    const std::string& label = labels[uncertain[c] / 3];
    const int k = uncertain[c] % 3;
    StandPassport plus = passport, minus = passport;
    plus.positions[label].angles_rad = passport.AnglesRad(label);
    minus.positions[label].angles_rad = passport.AnglesRad(label);
    plus.positions[label].angles_rad[k] += kStep_rad;
    minus.positions[label].angles_rad[k] -= kStep_rad;
    const std::vector<double> vp = FittedValues(solve(plus)), vm = FittedValues(solve(minus));
    if (static_cast<int>(vp.size()) != n_out || static_cast<int>(vm.size()) != n_out) return {};
    for (int i = 0; i < n_out; ++i) S(i, c) = (vp[i] - vm[i]) / (2.0 * kStep_rad);
  }
  Eigen::MatrixXd Cu(uncertain.size(), uncertain.size());
  for (size_t a = 0; a < uncertain.size(); ++a)
    for (size_t b = 0; b < uncertain.size(); ++b) Cu(a, b) = C(uncertain[a], uncertain[b]);
  return S * Cu * S.transpose();
}

Eigen::MatrixXd AddStandUncertainty(
    const std::function<CalibrationResult(const StandPassport&)>& solve,
    const StandPassport& passport, const std::vector<std::string>& labels,
    CalibrationResult* result) {
  const Eigen::MatrixXd cov = StandCovariance(solve, passport, labels, *result);
  if (cov.size() == 0) return cov;
  const std::vector<FittedOutput> fitted = FittedOutputs(result);
  const int n_out = static_cast<int>(fitted.size());
  std::vector<Estimate*> out;
  for (const FittedOutput& f : fitted) out.push_back(f.estimate);
  const Eigen::VectorXd var = cov.diagonal();
  const int n_uncertain = [&] {
    const Eigen::MatrixXd C = passport.CovarianceOf(labels);
    int n = 0;
    for (int i = 0; i < C.rows(); ++i) n += C(i, i) > 0.0;
    return n;
  }();
  for (int i = 0; i < n_out; ++i) {
    Estimate& e = *out[i];
    if (!e.sigma) continue;
    const double u_stand = std::sqrt(std::max(var(i), 0.0));
    const double u_meas = *e.sigma;
    e.budget.measurement = u_meas;
    e.budget.stand = u_stand;
    e.sigma = std::hypot(u_meas, u_stand);
    if (e.dof && u_meas > 0.0) {
      // Welch-Satterthwaite (GUM G.4) with the stand term's degrees of freedom infinite.
      const double r = *e.sigma / u_meas;
      e.dof = *e.dof * r * r * r * r;
    }
    if (e.k95) e.k95 = CoverageFactor(0.95, e.dof ? *e.dof : INFINITY);
  }
  result->noise.stand = StandUncertaintyNote{
      passport.stand, passport.HasCovariance() ? "full" : "diagonal (passport sigmas)",
      n_uncertain};
  return cov;
}

}  // namespace dtg
