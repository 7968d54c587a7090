#include "dtg/estimators/uncertainty_budget.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dtg/error.h"
#include "dtg/estimators/consistency/drift_walk.h"
#include "dtg/estimators/fitted_outputs.h"

namespace dtg {

namespace {

// Without sigma columns the fit weighs every row alike and states s^2 (G^T G)^-1: the step is
// then this current, small beside any torquer current and far above round-off.
constexpr double kStepWithoutSigma_mA = 1e-4;

double Sq(double v) { return v * v; }

// The drift walk's covariance of every row component (2 i + axis), mA^2, per (gyro, start).
Eigen::MatrixXd WalkCovariance(const BudgetInput& in) {
  const MeasurementSet& set = *in.effective;
  const int n = 2 * static_cast<int>(set.rows.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  if (in.walk_K_deg_h_mA.empty() || !(in.drift_walk_deg_h_rth > 0.0)) return C;
  std::map<std::pair<std::string, std::string>, std::vector<int>> starts;
  for (size_t i = 0; i < set.rows.size(); ++i)
    starts[{set.rows[i].gyro, set.rows[i].start}].push_back(static_cast<int>(i));
  for (const auto& [key, rows] : starts) {
    const auto K = in.walk_K_deg_h_mA.find(key.first);
    // The fit keeps the diagonal for longer starts (drift_walk.h), so the budget does too.
    if (K == in.walk_K_deg_h_mA.end() || static_cast<int>(rows.size()) > kMaxWalkBlockRows)
      continue;
    const Eigen::MatrixXd B =
        StartWalkCovariance_mA2(set, rows, K->second, in.drift_walk_deg_h_rth);
    for (size_t a = 0; a < rows.size(); ++a)
      for (size_t b = 0; b < rows.size(); ++b)
        C.block<2, 2>(2 * rows[a], 2 * rows[b]) = B.block<2, 2>(2 * a, 2 * b);
  }
  return C;
}

// The budget's note when its lines are missing, with the reason.
BudgetNote NotComputed(const std::string& why) {
  BudgetNote note;
  note.not_computed = why;
  return note;
}

}  // namespace

void AddUncertaintyBudget(const std::function<CalibrationResult(const MeasurementSet&)>& solve,
                          const BudgetInput& in, CalibrationResult* result) {
  const MeasurementSet& eff = *in.effective;
  const int n_rows = static_cast<int>(eff.rows.size());
  if (n_rows == 0 || in.noise_rows->rows.size() != eff.rows.size()) return;
  if (n_rows > in.max_rows) {
    result->noise.budget = NotComputed(fmt::format(
        "not computed: {} rows (above {}, at two re-solves per current)", n_rows, in.max_rows));
    return;
  }
  std::vector<FittedOutput> out = FittedOutputs(result);
  const int n_out = static_cast<int>(out.size());
  if (std::none_of(out.begin(), out.end(),
                   [](const FittedOutput& f) { return f.estimate->sigma.has_value(); }))
    return;
  const bool sigmas = eff.rows.front().sigma_J_mA.has_value();

  // The sources' covariances of the row components.
  const int n_in = 2 * n_rows;
  Eigen::VectorXd c_noise(n_in), c_lock = Eigen::VectorXd::Zero(n_in);
  for (int i = 0; i < n_rows; ++i)
    for (int a = 0; a < 2; ++a) {
      if (!sigmas) {
        c_noise(2 * i + a) = 1.0;  // scaled to the fit's noise level below
        continue;
      }
      const double s_noise = in.noise_rows->rows[i].sigma_J_mA
                                 ? (*in.noise_rows->rows[i].sigma_J_mA)(a)
                                 : (*eff.rows[i].sigma_J_mA)(a);
      c_noise(2 * i + a) = Sq(s_noise);
      c_lock(2 * i + a) = std::max(Sq((*eff.rows[i].sigma_J_mA)(a)) - Sq(s_noise), 0.0);
    }
  // D = dx/dJ: in closed form where the caller has it, else one central difference per row
  // component.
  const Eigen::MatrixXd C_walk = WalkCovariance(in);
  std::optional<Eigen::MatrixXd> closed;
  if (in.linear_map) {
    Eigen::MatrixXd C_fit = C_walk;
    C_fit.diagonal() += c_noise + c_lock;
    closed = in.linear_map(C_fit);
    if (closed && (closed->rows() != n_out || closed->cols() != n_in)) closed.reset();
  }
  if (in.linear_map && !closed && n_rows > kMaxJointBudgetRows) {
    // No closed form (an unobservable direction): the differences would be Ceres solves.
    result->noise.budget = NotComputed(fmt::format(
        "not computed: no closed form and {} rows (above {} for differences of the joint fit)",
        n_rows, kMaxJointBudgetRows));
    return;
  }
  Eigen::MatrixXd D(n_out, n_in);
  MeasurementSet moved = eff;
  if (closed) D = *closed;
  if (!closed) try {
      for (int i = 0; i < n_rows; ++i)
        for (int a = 0; a < 2; ++a) {
          double h = sigmas ? (*eff.rows[i].sigma_J_mA)(a) : kStepWithoutSigma_mA;
          if (!(h > 0.0)) h = kStepWithoutSigma_mA;
          h *= in.step_sigmas;
          moved.rows[i].J_mA(a) = eff.rows[i].J_mA(a) + h;
          const std::vector<double> vp = FittedValues(solve(moved));
          moved.rows[i].J_mA(a) = eff.rows[i].J_mA(a) - h;
          const std::vector<double> vm = FittedValues(solve(moved));
          moved.rows[i].J_mA(a) = eff.rows[i].J_mA(a);
          if (static_cast<int>(vp.size()) != n_out || static_cast<int>(vm.size()) != n_out) return;
          for (int k = 0; k < n_out; ++k) D(k, 2 * i + a) = (vp[k] - vm[k]) / (2.0 * h);
        }
    } catch (const Error&) {
      result->noise.budget = NotComputed("not computed: a re-solve with moved currents failed");
      return;
    }

  Eigen::MatrixXd M_noise = D * c_noise.asDiagonal() * D.transpose();
  const Eigen::MatrixXd M_lock = D * c_lock.asDiagonal() * D.transpose();
  const Eigen::MatrixXd M_drift = D * C_walk * D.transpose();
  const bool stand = in.stand_covariance.rows() == n_out;
  const Eigen::MatrixXd M_stand = stand ? in.stand_covariance : Eigen::MatrixXd::Zero(n_out, n_out);

  // The method's own (measurement) sigma of each estimate.
  auto method_u = [&](int k) {
    const Estimate& e = *out[k].estimate;
    if (e.budget.measurement) return *e.budget.measurement;
    if (in.stand_in_method) return std::sqrt(std::max(Sq(*e.sigma) - M_stand(k, k), 0.0));
    return *e.sigma;
  };
  if (!sigmas) {
    // One noise level s for every row: the fit's s^2 (G^T G)^-1 against D D^T.
    double s2 = 0.0;
    for (int k = 0; k < n_out && s2 == 0.0; ++k)
      if (out[k].estimate->sigma && M_noise(k, k) > 0.0) s2 = Sq(method_u(k)) / M_noise(k, k);
    M_noise *= s2;
  }
  const Eigen::MatrixXd M = M_noise + M_lock + M_drift + M_stand;

  double closure = 0.0;  // largest |u_propagated / u_stated - 1|
  for (int k = 0; k < n_out; ++k) {
    Estimate& e = *out[k].estimate;
    if (!e.sigma) continue;
    const double u_noise = std::sqrt(std::max(M_noise(k, k), 0.0));
    const double u_lock = std::sqrt(std::max(M_lock(k, k), 0.0));
    const double u_drift = std::sqrt(std::max(M_drift(k, k), 0.0));
    const double u_stand = std::sqrt(std::max(M_stand(k, k), 0.0));
    e.budget.noise = u_noise;
    e.budget.lock = u_lock;
    e.budget.drift = u_drift;
    e.budget.stand = u_stand;
    if (!e.budget.measurement) e.budget.measurement = method_u(k);
    if (*e.sigma > 0.0) closure = std::max(closure, std::abs(std::sqrt(M(k, k)) / *e.sigma - 1.0));
  }

  // Per gyro: its block of M, scaled to the stated sigmas (the propagation's correlations with
  // the method's diagonal; the closure says how little that scaling moves).
  for (size_t g = 0; g < result->gyros.size(); ++g) {
    std::vector<int> idx;
    bool all = true;
    for (int k = 0; k < n_out; ++k)
      if (out[k].gyro == static_cast<int>(g)) {
        idx.push_back(k);
        all = all && out[k].estimate->sigma.has_value() && M(k, k) > 0.0;
      }
    if (!all || idx.empty()) continue;
    GyroCalibration& gc = result->gyros[g];
    gc.covariance_labels.clear();
    gc.covariance.resize(idx.size(), idx.size());
    for (size_t a = 0; a < idx.size(); ++a) {
      gc.covariance_labels.push_back(out[idx[a]].label);
      for (size_t b = 0; b < idx.size(); ++b) {
        const int i = idx[a], j = idx[b];
        const double scale =
            *out[i].estimate->sigma * *out[j].estimate->sigma / std::sqrt(M(i, i) * M(j, j));
        gc.covariance(a, b) = M(i, j) * scale;
      }
    }
  }
  BudgetNote note;
  note.method =
      closed ? "closed form (G^T W G)^-1 G^T W" : "central differences over every row's currents";
  note.rows = n_rows;
  note.closure = closure;
  result->noise.budget = note;
}

}  // namespace dtg
