// The scale-factor matrix K of one gyro (deg/h/mA; seed eq. 2, dtg/dtg_model.h) read back from a
// calibration result (dtg-calibration/1), as `dtgcal solve --json` writes it and the archive
// stores it: what turns torquer currents into rates for the noise analysis.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace dtg {

struct CalibrationResult;

// `result` is the parsed document; `source` names it in messages; `gyro_id` picks a gyro when the
// result has several ("" or not found: the result must hold exactly one). Throws dtg::Error (bad
// input, `calibration.format` also for a value of the wrong kind (dtg/calibration_json.h),
// `calibration.gyro`, `calibration.parameter`) naming the source.
Eigen::Matrix2d ScaleMatrixFromCalibration(const nlohmann::json& result, const std::string& source,
                                           const std::string& gyro_id);
// The same from a result already read (CalibrationFromJson).
Eigen::Matrix2d ScaleMatrixOf(const CalibrationResult& result, const std::string& source,
                              const std::string& gyro_id);

}  // namespace dtg
