#include "dtg/calibration_scale.h"

#include <cmath>

#include "dtg/calibration_json.h"
#include "dtg/dtg_model.h"
#include "dtg/error.h"

namespace dtg {

Eigen::Matrix2d ScaleMatrixOf(const CalibrationResult& r, const std::string& source,
                              const std::string& gyro_id) {
  const GyroCalibration* gyro = nullptr;
  std::string ids;
  for (const GyroCalibration& g : r.gyros) {
    ids += (ids.empty() ? "" : ", ") + g.id;
    if (!gyro_id.empty() && g.id == gyro_id) gyro = &g;
  }
  if (!gyro) {
    if (r.gyros.size() != 1)
      ThrowBadInput("calibration.gyro", source + ": the result holds several gyros (" + ids +
                                            ") and none is '" + gyro_id + "'");
    gyro = &r.gyros.front();
  }
  for (const ParameterInfo& info : kGyroParameterTable)
    if (info.block == Block::kScale && !gyro->parameters.Find(info))
      ThrowBadInput("calibration.parameter",
                    source + ": gyro parameter " + info.name + " is missing");
  const Eigen::Matrix2d K = gyro->Values().K();
  if (!(std::abs(K.determinant()) > 0))
    ThrowBadInput("calibration.parameter", source + ": the scale-factor matrix K is singular");
  return K;
}

Eigen::Matrix2d ScaleMatrixFromCalibration(const nlohmann::json& j, const std::string& source,
                                           const std::string& gyro_id) {
  return ScaleMatrixOf(CalibrationFromJson(j, source), source, gyro_id);
}

}  // namespace dtg
