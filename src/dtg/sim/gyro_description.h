// Gyro description (YAML), the simulator's input (docs/formats.md "Gyro description"): the model
// parameters of seed eq. 2 (docs/physics.md section 7) plus the noise, turn-on and ADC keys below.
//
//   Kx Ky Kxy Kyx          deg/h/mA   scale factors and cross-couplings (Kx, Ky required)
//   wgx wgy wkvx wkvy      deg/h/g    mass-unbalance and quadrature drifts (default 0)
//   wh                     deg/h/g^2  anisoelastic drift (default 0)
//   w0x w0y                deg/h      mean turn-on drift; each start draws w0 around it
//   turn_on_spread_deg_h             1-sigma of each w0 component per start (default 0)
//   drift_random_walk_deg_h_per_rth  random walk of the drift inside a start: after t hours the
//                                    drift has wandered by N(0, (q sqrt(t))^2) per axis, deg/h
//                                    (q in deg/h/sqrt(h), i.e. "deg/h per root hour"; default 0)
//   noise_current_sigma_mA           white noise on each current sample at the plan's
//                                    sample rate, 1-sigma per axis (default 0)
//   adc_bits, adc_range_mA           ADC of the current channels: 2^bits codes over
//                                    [-range, +range] mA; step 2 range / 2^bits. adc_bits 0 (the
//                                    default) means no quantisation. The seed used 10 bits and
//                                    recommends 14.
//   lock_repeatability_arcsec        1-sigma of each random extra angle (alpha, beta, gamma) of
//                                    the stand at each visit of a position (default 30, the
//                                    seed's stand figure). A stand property, kept here because
//                                    the passport format (docs/formats.md) is fixed.
//   id                               gyro id written to the measurements file (default "gyro")
//   format                           optional; when present it must be dtg-gyro/1
//   description                      free text
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>

#include "dtg/dtg_model.h"
#include "dtg/request_checks.h"

namespace dtg::sim {

// The white noise of one current sample, mA, when a request makes it the only noise of a
// prediction (plan design, plan search: sigma_current_mA): above 0, at most what a description
// may give (noise_current_sigma_mA).
inline constexpr Range kSigmaCurrentRange_mA{0.0, 1e3, true, false};

// How the simulated gyro's output departs from the model: every effect has a unit in its name.
struct GyroNoise {
  double noise_current_sigma_mA = 0.0;
  double turn_on_spread_deg_h = 0.0;
  double drift_random_walk_deg_h_per_rth = 0.0;
  int adc_bits = 0;           // 0: ideal (no quantisation)
  double adc_range_mA = 0.0;  // full scale +-range, mA
  double lock_repeatability_arcsec = 30.0;

  // ADC step, mA; 0 without quantisation.
  double AdcStep_mA() const;
};

struct GyroDescription {
  std::string id = "gyro";
  std::string description;
  GyroParameters parameters;
  Eigen::Vector2d w0_mean_deg_h = Eigen::Vector2d::Zero();  // (w0x, w0y)
  GyroNoise noise;
};

// Rejects with file:line:column and dtg::Error (bad input): bad YAML, unknown keys, non-numbers,
// missing Kx or Ky, a singular or non-positive-definite-looking scale matrix (Kx, Ky <= 0 or
// det K <= 0), negative sigmas, adc_bits outside 0..24, adc_bits without a positive adc_range_mA.
GyroDescription ReadGyroDescriptionYaml(const std::string& path);
GyroDescription ParseGyroDescriptionYaml(const std::string& text, const std::string& source);

// Throws dtg::Error (bad input) naming `where` on the same rules, for descriptions made in code.
// `key_locations` (key -> "file:line:column" of its value, as the reader saw them) puts each
// range error at its key's line; a key without one is reported at `where`.
void ValidateGyroDescription(const GyroDescription& gyro, const std::string& where,
                             const std::map<std::string, std::string>& key_locations = {});

}  // namespace dtg::sim
