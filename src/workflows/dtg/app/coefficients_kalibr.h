// The `kalibr` format of the coefficients workflow (dtg/app/coefficients.h): the gyroscope keys of
// Kalibr's imu.yaml, in Kalibr's units, for the compensated rates (dtg/compensator.h):
//
//   gyroscope_noise_density  rad/s/sqrt(Hz)    white rate noise: the angle random walk N of the
//                                              Allan curve, sigma(tau) = N / sqrt(tau)
//   gyroscope_random_walk    rad/s^2/sqrt(Hz)  the drift's random walk q: E b(t)^2 = q^2 t
//   update_rate              Hz                the samples' rate
//
// N comes from a dtg-allan/1 analysis of the gyro's samples: per axis the root mean square over
// its series of the resolved angle-random-walk terms (the bounds where none is resolved); a
// series in mA is turned into rate noise through K, the currents' noise taken as independent
// between the axes (rate x: Kx^2 Nx^2 + Kxy^2 Ny^2). Kalibr has one value per sensor: the larger
// of the two axes. q is the result's drift walk (noise.drift_walk) when it states one above 0,
// else the Allan analysis' rate random walk (a bound when the curve does not reach it).
// deg/h sqrt(s) -> rad/s/sqrt(Hz): x pi / 180 / 3600; deg/h/sqrt(h) -> rad/s^2/sqrt(Hz): the same
// after / 60.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/app/coefficients.h"

namespace dtg::app {

// Throws dtg::Error (bad input): coefficients.allan (not a dtg-allan/1 document, no series in mA
// or deg/h), coefficients.noise (no angle random walk, no random walk at all).
std::string KalibrImuYaml(const CalibrationResult& result, const Compensator& c,
                          const CoefficientsValidity& v, const nlohmann::json& allan,
                          const std::string& allan_source);

}  // namespace dtg::app
