#include "dtg/estimators/consistency/gate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "dtg/error.h"
#include "dtg/estimators/consistency/statistics.h"
#include "dtg/request_checks.h"

namespace dtg {

void GateOptions::Validate() const {
  CheckInRange("request.consistency_alpha", "consistency_alpha", alpha, kConsistencyAlphaRange, "");
}

namespace {

// A row's share of the misfit: its outlier-shift statistic where known, else its squared
// standardized residual.
std::string RowName(const RowResidual& r) {
  std::string s = r.line ? fmt::format("line {}: ", r.line) : std::string();
  s += fmt::format("start {}, position {}", r.start, r.position);
  return s;
}

std::string RowLine(const RowResidual& r) {
  std::string s = "    " + RowName(r);
  if (r.residual_sigma)
    s += fmt::format(", residual {:+.3g} sigma (x), {:+.3g} sigma (y)", (*r.residual_sigma)(0),
                     (*r.residual_sigma)(1));
  s += fmt::format(" [{:+.3g}, {:+.3g} mA]", r.residual_mA(0), r.residual_mA(1));
  if (r.weight) s += fmt::format(", loss weight {:.3g}", *r.weight);
  return s;
}

double PValue(double chi2, int dof, double noise_dof) {
  return FisherUpperTail(chi2 / dof, dof, noise_dof);
}

// The most likely single culprit, or why none can be named. A misfit that survives setting the
// top row free is no single row, tied or not: `explain` then names a likely systematic cause.
std::string Culprit(const ResidualAnalysis& a, const std::vector<RowResidual>& rows,
                    const std::vector<int>& order, double alpha,
                    const std::function<std::string()>& explain) {
  if (order.empty() || !rows[order[0]].chi2_drop) return "";
  const RowResidual& top = rows[order[0]];
  const double drop = *top.chi2_drop;
  const int rest_dof = a.dof - 2;
  if (rest_dof > 0 && a.has_sigmas) {
    const double p_rest = PValue(std::max(a.chi2 - drop, 0.0), rest_dof, a.noise_dof);
    if (p_rest < alpha) {
      std::string out = fmt::format(
          "the misfit is not one row: with {} {} set free, chi2 is still {:.4g} for {} degrees of "
          "freedom (p = {:.2g}): look for a systematic error (base or frame not turned, positions "
          "swapped or mislabelled, a wrong latitude or passport, a drift jump)",
          top.start, top.position, a.chi2 - drop, rest_dof, p_rest);
      const std::string cause = explain ? explain() : std::string();
      if (!cause.empty()) out += "\n  " + cause;
      return out;
    }
  }
  std::vector<std::string> ties;
  for (size_t k = 1; k < order.size(); ++k) {
    const RowResidual& r = rows[order[k]];
    if (r.chi2_drop && *r.chi2_drop >= 0.95 * drop)
      ties.push_back(fmt::format("{} {}", r.start, r.position));
  }
  if (!ties.empty())
    return fmt::format(
        "no single culprit can be named: an offset in {} {} or in {} fits equally well (the plan "
        "lacks the redundancy to localise one bad row)",
        top.start, top.position, fmt::join(ties, ", "));
  return fmt::format(
      "most likely culprit: {}, deleted residual {:+.4g} mA (x), {:+.4g} mA (y); without it the "
      "rest is consistent",
      RowName(top), (*top.deleted_residual_mA)(0), (*top.deleted_residual_mA)(1));
}

void SetCoverage(double noise_dof, CalibrationResult* result) {
  auto set = [&](Estimate& e) {
    if (!e.fitted || !e.sigma) return;
    if (std::isfinite(noise_dof)) e.dof = noise_dof;
    e.k95 = CoverageFactor(0.95, noise_dof);
  };
  for (GyroCalibration& g : result->gyros) {
    for (const ParameterEstimates::Entry& p : g.parameters.Entries()) set(p.estimate);
    for (auto& [start, w0] : g.drift_deg_h)
      for (Estimate& e : w0) set(e);
  }
  if (result->passport_deg)
    for (auto& [label, a] : *result->passport_deg)
      for (Estimate& e : a) set(e);
}

}  // namespace

void ApplyConsistencyGate(const ResidualAnalysis& a, const std::string& source,
                          const GateOptions& options, CalibrationResult* result,
                          const std::function<std::string()>& explain_systematic) {
  ResidualAnalysis copy = a;
  ApplyConsistencyGate(std::move(copy), source, options, result, explain_systematic);
}

void ApplyConsistencyGate(ResidualAnalysis&& a, const std::string& source,
                          const GateOptions& options, CalibrationResult* result,
                          const std::function<std::string()>& explain_systematic) {
  // The rows move into the result: one copy of the per-row figures, not two.
  result->rows = std::move(a.rows);
  const std::vector<RowResidual>& rows = result->rows;
  result->dof = a.dof;
  if (!a.note.empty()) result->noise.analysis = a.note;
  SetCoverage(a.has_sigmas ? a.noise_dof : std::max(a.dof, 1), result);
  std::vector<int> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int i, int j) { return rows[i].MisfitShare() > rows[j].MisfitShare(); });
  if (a.dof <= 0) {
    result->consistency_test = "none (no redundancy: the data cannot test themselves)";
    return;
  }
  double p = 1.0;
  if (a.has_sigmas) {
    result->chi2 = a.chi2;
    p = PValue(a.chi2, a.dof, a.noise_dof);
    result->consistency_test = std::isfinite(a.noise_dof)
                                   ? fmt::format("F({}, {:.4g})", a.dof, a.noise_dof)
                                   : fmt::format("chi2({})", a.dof);
  } else if (a.dof >= 2 && a.diagnostics) {
    // Externally studentized from the internal t: t sqrt((dof - 1) / (dof - t^2)).
    double t_max = 0.0;
    int components = 0;
    for (const RowResidual& r : rows) {
      if (!r.residual_sigma) continue;
      for (int k = 0; k < 2; ++k) {
        const double t = std::fabs((*r.residual_sigma)(k));
        const double room = a.dof - t * t;
        t_max = std::max(t_max, room > 0 ? t * std::sqrt((a.dof - 1.0) / room)
                                         : std::numeric_limits<double>::infinity());
        ++components;
      }
    }
    p = std::min(1.0, components * StudentTwoSidedP(t_max, a.dof - 1.0));
    result->consistency_test = fmt::format(
        "max studentized residual {:.3g}, t({}) x {} (Bonferroni)", t_max, a.dof - 1, components);
  } else {
    result->consistency_test = "none (no sigmas and too little redundancy)";
    return;
  }
  result->p_value = p;
  result->consistent = p >= options.alpha;
  if (*result->consistent) return;
  result->culprit = Culprit(a, rows, order, options.alpha, explain_systematic);
  if (options.accept_inconsistent) return;
  std::string msg = fmt::format(
      "{}: the measurements do not fit the model ({}): {}p = {:.3g} below {} {:g}.\n  Rows that "
      "contribute most:",
      source.empty() ? "fit" : source, result->consistency_test,
      a.has_sigmas ? fmt::format("chi2 {:.5g} for {} degrees of freedom, ", a.chi2, a.dof) : "", p,
      RequestField("consistency_alpha"), options.alpha);
  for (size_t k = 0; k < order.size() && k < 3; ++k) msg += "\n" + RowLine(rows[order[k]]);
  if (!result->culprit.empty()) msg += "\n  " + result->culprit;
  msg += "\n  No result was written. Check the data; " +
         RequestField("accept_inconsistent", "true") +
         " keeps the result, flagged fit.consistent: false.";
  ThrowUnanswerable("fit.inconsistent", msg, Reason::kInconsistent, {},
                    {{"accept_inconsistent", "true"}});
}

}  // namespace dtg
