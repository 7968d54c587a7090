// Tail probabilities and quantiles of the distributions the consistency gate and the coverage
// factors use (Boost.Math), with infinite degrees of freedom meaning a known variance.
#pragma once

namespace dtg {

// P(X >= x) for X ~ chi2(dof).
double ChiSquaredUpperTail(double x, double dof);
// P(F >= f) for F ~ F(dof1, dof2); dof2 = +inf gives the chi2(dof1) / dof1 tail.
double FisherUpperTail(double f, double dof1, double dof2);
// P(|T| >= t) for T ~ Student t(dof); dof = +inf gives the normal.
double StudentTwoSidedP(double t, double dof);
// Coverage factor k with P(|T| <= k) = level for T ~ t(dof) (GUM G.3); dof = +inf: normal.
double CoverageFactor(double level, double dof);

}  // namespace dtg
