// Simulated scenarios for the joint estimator's tests and benchmarks: truth is kept apart from
// the measurements, all randomness from an explicit seed (docs/developing.md: simulators return
// truth).
#pragma once

#include <map>
#include <random>
#include <string>
#include <vector>

#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::test {

// `runs` repetitions of the seed's 8-position plan at each base azimuth; every (azimuth, run)
// has its own two starts, so that the w0 of a start only sees one azimuth.
inline std::vector<SyntheticPosition> AzimuthPlan(const std::vector<double>& azimuths_deg,
                                                  int runs = 1) {
  std::vector<SyntheticPosition> plan;
  for (size_t a = 0; a < azimuths_deg.size(); ++a)
    for (int r = 0; r < runs; ++r)
      for (const SyntheticPosition& p :
           EightPositionPlan(azimuths_deg[a], "a" + std::to_string(a) + "r" + std::to_string(r)))
        plan.push_back(p);
  return plan;
}

inline std::map<std::string, Eigen::Vector2d> RandomStartDrifts(
    const std::vector<SyntheticPosition>& plan, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::map<std::string, Eigen::Vector2d> w0;
  for (const SyntheticPosition& p : plan)
    if (!w0.count(p.start)) w0[p.start] = Eigen::Vector2d(u(rng), u(rng));
  return w0;
}

// Tilts (alpha, beta) ~ N(0, tilt_sigma), gamma ~ U(-gamma_max, gamma_max) shifted to mean 0 over
// the labels (the default gauge, so that truth and estimate are comparable angle by angle).
inline StandPassport GaugedRandomPassport(const std::vector<SyntheticPosition>& plan,
                                          double tilt_sigma_rad, double gamma_max_rad,
                                          std::mt19937_64& rng) {
  std::normal_distribution<double> tilt(0.0, tilt_sigma_rad);
  std::uniform_real_distribution<double> gamma(-gamma_max_rad, gamma_max_rad);
  StandPassport p;
  p.stand = "simulated";
  for (const SyntheticPosition& s : plan) {
    if (p.positions.count(s.label)) continue;
    p.positions[s.label].angles_rad = {tilt(rng), tilt(rng), gamma(rng)};
  }
  double mean = 0.0;
  for (auto& [label, e] : p.positions) mean += e.angles_rad[2] / p.positions.size();
  for (auto& [label, e] : p.positions) e.angles_rad[2] -= mean;
  return p;
}

// The passport a user would give: angles 0, prior sigma on the tilts only.
inline StandPassport TiltPriorPassport(const StandPassport& truth, double sigma_rad) {
  StandPassport p;
  p.stand = truth.stand;
  for (const auto& [label, e] : truth.positions) {
    PassportEntry& q = p.positions[label];
    q.sigma_rad[0] = sigma_rad;
    q.sigma_rad[1] = sigma_rad;
  }
  return p;
}

// Adds N(0, sigma) to every current and records sigma in the sigma columns.
inline void AddCurrentNoise(MeasurementSet* set, double sigma_mA, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma_mA);
  for (MeasurementRow& r : set->rows) {
    r.J_mA += Eigen::Vector2d(n(rng), n(rng));
    r.sigma_J_mA = Eigen::Vector2d::Constant(sigma_mA);
  }
}

inline void Append(MeasurementSet* to, const MeasurementSet& from) {
  to->rows.insert(to->rows.end(), from.rows.begin(), from.rows.end());
}

}  // namespace dtg::test
