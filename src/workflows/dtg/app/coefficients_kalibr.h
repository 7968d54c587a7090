// The `kalibr` format of the coefficients workflow (dtg/app/coefficients.h): the gyroscope keys of
// Kalibr's imu.yaml, in Kalibr's units, for the compensated rates (dtg/compensator.h), read from a
// dtg-allan/1 analysis of the gyro's samples as `dtgcal allan --kalibr` reads its own
// (dtg/allan/kalibr_imu.h: the pooled curve of each axis, a current pool through the result's K,
// the larger axis), so that the two files of one analysis agree:
//
//   gyroscope_noise_density  rad/s/sqrt(Hz)    the pooled angle random walk
//   gyroscope_random_walk    rad/s^2/sqrt(Hz)  the result's drift walk (noise.drift_walk) when it
//                                              states one above 0 (a fit across the starts, which
//                                              an Allan curve of one visit does not reach), else
//                                              the pooled rate random walk
//   update_rate              Hz                the samples' rate
//
// deg/h/sqrt(h) -> rad/s^2/sqrt(Hz): / 60, then x pi / 180 / 3600 (dtg/allan/datasheet_units.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/app/coefficients.h"

namespace dtg::app {

// Throws dtg::Error (bad input): coefficients.allan (not a dtg-allan/1 document, series in mA and
// in deg/h), allan.document (a series or point the analysis cannot have written),
// coefficients.noise (no angle random walk, no random walk at all).
std::string KalibrImuYaml(const CalibrationResult& result, const Compensator& c,
                          const CoefficientsValidity& v, const nlohmann::json& allan,
                          const std::string& allan_source);

}  // namespace dtg::app
