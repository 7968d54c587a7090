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
}  // namespace

double ChiSquaredUpperTail(double x, double dof) {
  if (!(dof > 0)) return 1.0;
  if (!(x > 0)) return 1.0;
  if (!std::isfinite(x)) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(dof), x));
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
