#include "dtg/calibration_scale.h"

#include "dtg/dtg_model.h"
#include "dtg/error.h"
#include "dtg/json_util.h"

namespace dtg {

Eigen::Matrix2d ScaleMatrixFromCalibration(const nlohmann::json& j, const std::string& source,
                                           const std::string& gyro_id) {
  if (!j.is_object() || !j.contains("format") || j["format"] != "dtg-calibration/1")
    ThrowBadInput("calibration.format",
                  source + ": not a dtg-calibration/1 result (the one solve and certify write)");
  const auto gyros = j.find("gyros");
  if (gyros == j.end() || !gyros->is_array() || gyros->empty())
    ThrowBadInput("calibration.format", source + ": no `gyros` in the result");
  const nlohmann::json* gyro = nullptr;
  std::string ids;
  for (const nlohmann::json& g : *gyros) {
    const std::string id = g.is_object() && g.contains("id") && g["id"].is_string()
                               ? g["id"].get<std::string>()
                               : std::string();
    ids += (ids.empty() ? "" : ", ") + id;
    if (!gyro_id.empty() && id == gyro_id) gyro = &g;
  }
  if (!gyro) {
    if (gyros->size() != 1)
      ThrowBadInput("calibration.gyro", source + ": the result holds several gyros (" + ids +
                                            ") and none is '" + gyro_id + "'");
    gyro = &gyros->front();
  }
  const auto params = gyro->find("parameters");
  if (params == gyro->end() || !params->is_object())
    ThrowBadInput("calibration.format", source + ": gyro without `parameters`");
  GyroParameters p;
  for (const ParameterInfo& info : kGyroParameterTable) {
    if (info.block != Block::kScale) continue;
    const auto e = params->find(info.name);
    if (e == params->end() || !e->is_object())
      ThrowBadInput("calibration.parameter",
                    source + ": gyro parameter " + info.name + " is missing");
    p.Value(info) = JsonNumber(*e, "value", source + ": " + info.name, "calibration.parameter");
  }
  const Eigen::Matrix2d K = p.K();
  if (!(std::abs(K.determinant()) > 0))
    ThrowBadInput("calibration.parameter", source + ": the scale-factor matrix K is singular");
  return K;
}

}  // namespace dtg
