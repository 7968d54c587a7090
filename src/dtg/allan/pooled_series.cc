#include "dtg/allan/pooled_series.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cassert>
#include <cmath>
#include <map>

#include "dtg/allan/confidence_interval.h"

namespace dtg::allan {

namespace {

struct Group {
  std::vector<const AllanSeries*> series;
  double rate_hz = 0.0;  // of the first series, the one the others are matched against
};

bool SameProcess(const Group& g, const AllanSeries& s) {
  const AllanSeries& first = *g.series.front();
  return first.axis == s.axis && first.unit == s.unit &&
         std::fabs(s.rate_hz - g.rate_hz) <= kPoolRateTolerance * g.rate_hz;
}

// The pooled curve: the EDF-weighted mean of the variances at each factor (pooled_series.h).
std::vector<PooledPoint> PoolPoints(const std::vector<const AllanSeries*>& series, double rate_hz) {
  struct Sum {
    double edf = 0.0, edf_avar = 0.0;
    long terms = 0;
    std::size_t series = 0;
  };
  std::map<long, Sum> by_m;  // ascending m: the curve's order
  for (const AllanSeries* s : series)
    for (const AllanPoint& p : s->points) {
      Sum& sum = by_m[p.m];
      sum.edf += p.edf;
      sum.edf_avar += p.edf * p.adev * p.adev;
      sum.terms += p.terms;
      ++sum.series;
    }
  std::vector<PooledPoint> out;
  for (const auto& [m, sum] : by_m) {
    PooledPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) / rate_hz;
    p.adev = std::sqrt(sum.edf_avar / sum.edf);
    p.terms = sum.terms;
    p.edf = sum.edf;
    p.ci68 = DeviationInterval(p.adev, p.edf, kOneSigmaLevel);
    p.ci95 = DeviationInterval(p.adev, p.edf, k95Level);
    p.series = sum.series;
    out.push_back(p);
  }
  return out;
}

Homogeneity TestHomogeneity(const std::vector<const AllanSeries*>& series, long m, double tau_s) {
  std::vector<double> avar, edf;
  for (const AllanSeries* s : series)
    for (const AllanPoint& p : s->points)
      if (p.m == m) {
        avar.push_back(p.adev * p.adev);
        edf.push_back(p.edf);
      }
  return {tau_s, avar.size(), BartlettP(avar, edf)};
}

}  // namespace

std::optional<double> BartlettP(const std::vector<double>& avar, const std::vector<double>& edf) {
  assert(avar.size() == edf.size());
  const std::size_t k = avar.size();
  if (k < 2) return std::nullopt;
  double nu = 0.0, nu_avar = 0.0, sum_nu_log = 0.0, sum_inverse = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    if (!(avar[i] > 0.0) || !(edf[i] > 0.0)) return std::nullopt;
    nu += edf[i];
    nu_avar += edf[i] * avar[i];
    sum_nu_log += edf[i] * std::log(avar[i]);
    sum_inverse += 1.0 / edf[i];
  }
  const double groups = static_cast<double>(k - 1);
  const double M = nu * std::log(nu_avar / nu) - sum_nu_log;
  const double C = 1.0 + (sum_inverse - 1.0 / nu) / (3.0 * groups);
  // M >= 0 by Jensen's inequality; round-off can leave it a hair below.
  const double statistic = std::max(0.0, M / C);
  return boost::math::cdf(
      boost::math::complement(boost::math::chi_squared_distribution<double>(groups), statistic));
}

std::vector<PooledSeries> PoolSeries(const std::vector<AllanSeries>& series) {
  std::vector<Group> groups;
  for (const AllanSeries& s : series) {
    Group* group = nullptr;
    for (Group& g : groups)
      if (SameProcess(g, s)) group = &g;
    if (!group) {
      groups.push_back({{}, s.rate_hz});
      group = &groups.back();
    }
    group->series.push_back(&s);
  }
  std::vector<PooledSeries> out;
  for (const Group& g : groups) {
    PooledSeries p;
    p.axis = g.series.front()->axis;
    p.unit = g.series.front()->unit;
    for (const AllanSeries* s : g.series) {
      p.rate_hz += s->rate_hz / static_cast<double>(g.series.size());
      p.series.push_back(s->Label());
      p.samples += s->samples;
    }
    p.points = PoolPoints(g.series, p.rate_hz);
    assert(p.points.size() >= 2);
    const std::vector<AllanPoint> curve(p.points.begin(), p.points.end());
    p.terms = ReadNoiseTerms(curve);
    p.bottom = FindBottom(curve);
    for (const NoiseTerm& t : p.terms)
      if (t.info.kind == TermKind::kAngleRandomWalk)
        for (const PooledPoint& q : p.points)
          if (q.tau_s == t.tau_s) p.homogeneity = TestHomogeneity(g.series, q.m, q.tau_s);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace dtg::allan
