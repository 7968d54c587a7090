// Do the data contradict the passport's priors? (docs/uncertainty.md, "Priors the data
// contradict"). With the angles estimated, a prior (centre mu, sigma) on angle i and the
// posterior estimate a with covariance P, the prior's residual r = a - mu has, when the prior is
// right, the covariance V = Sigma - P (Sigma the priors' own, diagonal): its normalised
// innovation. Two tests, each at alpha / 2:
//   joint       r^T V^+ r ~ chi2(rank V)
//   worst one   max_i r_i^2 / V_ii ~ chi2(1), Bonferroni over the priors
// A prior far tighter than the stand leaves the data little to say along it (V -> 0), and the
// tests then see only what the data do say: they cannot condemn a prior the data cannot check.
// Per angle the data's own deviation from the prior's centre is d = r Sigma / V (scalar
// posterior algebra) with variance Sigma^2 / V: a prior sigma that would fit is the RMS of d
// less that of its noise.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/passport.h"

namespace dtg {

// Nothing (dof 0) when `priors` has no sigma or the result has no estimated angles.
PriorCheck CheckPriors(const CalibrationResult& result, const StandPassport& priors, double alpha);

}  // namespace dtg
