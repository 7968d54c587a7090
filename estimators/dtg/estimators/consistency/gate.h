// The consistency gate (docs/physics.md, "Consistency gate"; docs/cli.md, exit 3 fit.inconsistent):
// a result is an answer only if its residuals are as large as the stated noise says.
//   rows with known sigmas        chi2 ~ chi2(dof)
//   sigmas from the samples       chi2 / dof ~ F(dof, nu), nu the noise level's degrees of freedom
//   no sigma columns              the largest externally studentized residual, Bonferroni over
//                                 every component (t with dof - 1 degrees of freedom)
// Below alpha: dtg::Error (unanswerable, id fit.inconsistent, Reason::kInconsistent) naming the
// rows that contribute most and, where the plan has the redundancy to tell, the most likely
// culprit with its deleted residual; with accept_inconsistent the result carries consistent =
// false instead.
#pragma once

#include <functional>
#include <string>

#include "dtg/calibration.h"
#include "dtg/estimators/consistency/residual_analysis.h"
#include "dtg/request_checks.h"

namespace dtg {

// The significance level: (0, 1).
inline constexpr Range kConsistencyAlphaRange{0.0, 1.0, true, true};

// Request fields: consistency_alpha (alpha), accept_inconsistent.
struct GateOptions {
  double alpha = 1e-3;
  bool accept_inconsistent = false;
  // Keep a passport whose priors the data contradict (passport.prior-conflict), flagged.
  bool accept_prior_conflict = false;
  // Throws dtg::Error (bad input, request.consistency_alpha).
  void Validate() const;
};

// Fills the result's chi2, dof, p_value, consistent, consistency_test, rows and culprit from the
// analysis, sets every fitted estimate's degrees of freedom and coverage factor, and throws as
// above. `source` names the data in the message. `explain_systematic`, when given, is asked for a
// likely cause where the misfit is no single row (e.g. the geometry diagnosis,
// geometry_diagnosis.h); its text ("" for none) follows the verdict.
void ApplyConsistencyGate(const ResidualAnalysis& analysis, const std::string& source,
                          const GateOptions& options, CalibrationResult* result,
                          const std::function<std::string()>& explain_systematic = {});
// The same, moving the analysis' rows into the result instead of copying them.
void ApplyConsistencyGate(ResidualAnalysis&& analysis, const std::string& source,
                          const GateOptions& options, CalibrationResult* result,
                          const std::function<std::string()>& explain_systematic = {});

}  // namespace dtg
