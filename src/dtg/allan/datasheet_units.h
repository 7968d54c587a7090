// The IEEE 952 terms of a rate series in deg/h (noise_terms.h: N in deg/h*s^0.5, B in deg/h,
// K in deg/h/s^0.5) in the units gyro datasheets and navigation filters (Kalibr, VINS) state
// them. With 1 h = 3600 s and sqrt(3600 s) = 60 sqrt(s):
//
//   angle random walk  N  deg/sqrt(h)       = N[deg/h*s^0.5] / 60
//                         rad/s/sqrt(Hz)    = N[deg/h*s^0.5] * (pi/180) / 3600
//                                           = N[deg/sqrt(h)] * (pi/180) / 60
//                         (white rate noise of PSD N^2: the filters' noise density)
//   bias instability   B  deg/h             = B (the series' unit)
//   rate random walk   K  deg/h/sqrt(h)     = K[deg/h/s^0.5] * 60
//                         rad/s^2/sqrt(Hz)  = K[deg/h/s^0.5] * (pi/180) / 3600
//                         (the bias' random walk, E b(t)^2 = K^2 t: the filters' random walk)
//
// The intervals convert with the value (the factors are exact). A term that is a bound (another
// term dominates, noise_terms.h) stays a bound. A series in mA has no rate unit: none of this.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dtg/allan/noise_terms.h"

namespace dtg::allan {

// deg/h*s^0.5 -> deg/sqrt(h), and deg/h/s^0.5 -> deg/h/sqrt(h): sqrt(3600 s / 1 h).
inline constexpr double kRootSecondsPerRootHour = 60.0;

struct DatasheetValue {
  double value = 0.0;
  std::array<double, 2> ci68{}, ci95{};
  bool resolved = false;  // false: an upper bound
};

struct DatasheetNoise {
  DatasheetValue angle_random_walk_deg_rth;
  DatasheetValue angle_random_walk_rad_s_rthz;
  DatasheetValue bias_instability_deg_h;
  DatasheetValue rate_random_walk_deg_h_rth;
  DatasheetValue rate_random_walk_rad_s2_rthz;
};

// The terms of a series in `unit`; nullopt unless the unit is deg/h.
std::optional<DatasheetNoise> DatasheetOf(const std::vector<NoiseTerm>& terms,
                                          const std::string& unit);

// deg/h (a rate) -> rad/s: what turns N [deg/h*s^0.5] into rad/s/sqrt(Hz) and K [deg/h/s^0.5]
// into rad/s^2/sqrt(Hz).
double RadPerSecondPerDegPerHour();

}  // namespace dtg::allan
