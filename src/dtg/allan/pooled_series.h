// The series that are one process, pooled: every visit of one axis of the gyro, in one unit and
// at one rate, samples the same noise (the visit's offsets K J + w0 + Wn n differ and drop out of
// every Allan variance, the noise does not), so their Allan variances estimate one curve.
//
// At each averaging factor m the series' variances s_i^2, each distributed as
// sigma^2 chi2(edf_i) / edf_i (confidence_interval.h), combine as the maximum-likelihood estimate
// of the common variance, s^2 = sum(edf_i s_i^2) / sum(edf_i), distributed as
// sigma^2 chi2(edf) / edf with edf = sum(edf_i) (the visits are disjoint in time, so independent);
// its intervals follow from that edf. A series shorter than another lacks the longest factors:
// there the pool is of the series that have them. The IEEE 952 terms and the bottom are read from
// the pooled curve as from one series' (noise_terms.h); 30 EDF are reached at longer tau than in
// any one series, so a rate random walk hidden in every visit can be resolved in the pool.
//
// Whether the series really are one process is tested where the angle random walk is read (its
// term's tau_s): Bartlett's test of equal variances (M. S. Bartlett, "Properties of sufficiency
// and statistical tests", Proc. R. Soc. A 160, 1937; NIST/SEMATECH e-Handbook 1.3.5.7) over the
// series there, with nu_i = edf_i:
//   M = nu ln s^2 - sum nu_i ln s_i^2,  C = 1 + (sum 1/nu_i - 1/nu) / (3 (k - 1)),
//   M / C ~ chi2(k - 1) under one process;  p its upper tail (Boost.Math).
// A small p says a visit differs (a fault, a loose cable, another gyro state): the pool then
// averages unlike curves, and the per-series terms say which.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"

namespace dtg::allan {

// The largest relative difference of two series' rates that are pooled (timing jitter moves the
// rate a file's t_s give by far less; another sample rate is another analysis).
constexpr double kPoolRateTolerance = 1e-3;

struct PooledPoint : AllanPoint {
  std::size_t series = 0;  // how many series have this factor
};

struct Homogeneity {
  double tau_s = 0.0;             // where it is tested: the angle random walk's tau_s
  std::size_t series = 0;         // the series that have that point
  std::optional<double> p_value;  // Bartlett's; nullopt for fewer than two series
};

struct PooledSeries {
  std::string axis, unit;
  double rate_hz = 0.0;             // the mean of the series' rates
  std::vector<std::string> series;  // their labels, start/position/axis
  std::size_t samples = 0;          // of every series
  std::vector<PooledPoint> points;  // noise left at its default: a pool has no one noise type
  std::vector<NoiseTerm> terms;
  CurveBottom bottom;
  Homogeneity homogeneity;
};

// One pool per (axis, unit, rate within kPoolRateTolerance), in the order of each pool's first
// series; a pool of one series is that series' curve again. Every series must have at least two
// points (AnalyseSeries guarantees it).
std::vector<PooledSeries> PoolSeries(const std::vector<AllanSeries>& series);

// Bartlett's p over the variances `avar` of EDF `edf` (the header's formula); nullopt for fewer
// than two or a variance of 0.
std::optional<double> BartlettP(const std::vector<double>& avar, const std::vector<double>& edf);

}  // namespace dtg::allan
