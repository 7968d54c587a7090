#include "dtg/estimators/consistency/statistics.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>

namespace dtg {

namespace {
// Beyond this many degrees of freedom the t and F laws are their limits to better than 1e-6 in
// the quantities used here; Boost would also accept them, but slowly.
constexpr double kLargeDof = 1e7;

// Below this lower tail P, 1 - P rounds to 1 in double (half an ulp of 1 is 2^-53).
constexpr double kNegligibleLowerTail = 0x1p-60;

// An upper bound on log P(a, y), the regularised lower incomplete gamma, for y < a + 1: the
// series P = y^a e^-y / Gamma(a + 1) sum_n y^n / ((a + 1) ... (a + n)) is at most its prefix
// times the geometric sum (a + 1) / (a + 1 - y). In log space it holds for any a.
double LogLowerGammaBound(double a, double y) {
  return a * std::log(y) - y - std::lgamma(a + 1.0) + std::log((a + 1.0) / (a + 1.0 - y));
}
}  // namespace

double ChiSquaredUpperTail(double x, double dof) {
  if (!(dof > 0)) return 1.0;
  if (!(x > 0)) return 1.0;
  if (!std::isfinite(x)) return 0.0;
  const double a = dof / 2.0, y = x / 2.0;
  // Far below the mean Boost forms y^a / Gamma(a + 1) directly, and Gamma(a + 1) overflows
  // beyond a ~ 1755 (3,500 degrees of freedom, e.g. an exact fit of 500 starts): there the lower
  // tail is far below the resolution of 1, so the upper tail is 1 exactly.
  if (y < a && LogLowerGammaBound(a, y) < std::log(kNegligibleLowerTail)) return 1.0;
  return boost::math::gamma_q(a, y);
}

double FisherUpperTail(double f, double dof1, double dof2) {
  if (!(dof2 < kLargeDof)) return ChiSquaredUpperTail(f * dof1, dof1);
  if (!(dof1 > 0) || !(f > 0)) return 1.0;
  if (!std::isfinite(f)) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f(dof1, dof2), f));
}

double StudentTwoSidedP(double t, double dof) {
  const double a = std::fabs(t);
  if (!std::isfinite(a)) return 0.0;
  if (!(dof < kLargeDof))
    return 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), a));
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::students_t(dof), a));
}

double CoverageFactor(double level, double dof) {
  const double q = 0.5 + 0.5 * level;
  if (!(dof < kLargeDof)) return boost::math::quantile(boost::math::normal(), q);
  return boost::math::quantile(boost::math::students_t(std::max(dof, 1.0)), q);
}

}  // namespace dtg
