// The gyroscope keys of Kalibr's imu.yaml (kalibr/wiki "IMU noise model"), in Kalibr's units,
// written by `dtgcal allan --kalibr` from its analysis and by `dtgcal coefficients --format
// kalibr` from a dtg-allan/1 document and a result; both read the noise here, so that the two
// files of the same analysis agree:
//
//   gyroscope_noise_density  rad/s/sqrt(Hz)    white rate noise: the angle random walk N of the
//                                              pooled Allan curve (pooled_series.h),
//                                              sigma(tau) = N / sqrt(tau)
//   gyroscope_random_walk    rad/s^2/sqrt(Hz)  the bias' random walk K, E b(t)^2 = K^2 t: the
//                                              pooled curve's rate random walk,
//                                              sigma(tau) = K sqrt(tau / 3)
//   update_rate              Hz                the samples' rate
//
// Per axis the pool of the axis' series (of most samples, when there are pools at several rates);
// a pool in mA is turned into rate noise through K, the currents' noise independent between the
// axes (rate x: Kx^2 Nx^2 + Kxy^2 Ny^2). Kalibr has one value per sensor: the larger of the two
// axes, an upper bound when the term is one on either axis. Units as datasheet_units.h.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dtg/allan/pooled_series.h"

namespace dtg::allan {

// One term over the axes: its larger axis' value in the rate unit (deg/h*s^0.5 for the angle
// random walk, deg/h/s^0.5 for the rate random walk).
struct LargerAxisTerm {
  double value_deg_h = 0.0;  // deg/h times the term's time unit
  bool bound = false;        // an upper bound on some axis
  double rate_hz = 0.0;      // the highest rate of the pools read
};

// The term `kind` of the pools in mA or deg/h (others are skipped); nullopt when none has one.
// Pools in mA need `K_deg_h_mA` (nullopt: skipped). The caller refuses pools of both units.
std::optional<LargerAxisTerm> LargerAxisOf(const std::vector<PooledSeries>& pools, TermKind kind,
                                           const std::optional<Eigen::Matrix2d>& K_deg_h_mA);

struct KalibrKeys {
  std::string header;           // comment lines, each "# ..."
  double update_rate_hz = 0.0;  // 0: the key is left out
  double noise_density_rad_s_rthz = 0.0;
  std::string noise_density_note;  // the key's comment after its unit
  double random_walk_rad_s2_rthz = 0.0;
  std::string random_walk_note;
};

// The file: the header, rostopic (to be set), update_rate, gyroscope_noise_density and
// gyroscope_random_walk, each float as YAML 1.1 and 1.2 read it (dtg/text_number.h, YamlFloat).
std::string KalibrImuYaml(const KalibrKeys& keys);

// `dtgcal allan --kalibr`'s keys from its pools in deg/h. Throws dtg::Error (bad input,
// allan.kalibr) when no pool is in deg/h or one term is missing.
KalibrKeys KalibrKeysOfAnalysis(const std::vector<PooledSeries>& pools, const std::string& source);

}  // namespace dtg::allan
