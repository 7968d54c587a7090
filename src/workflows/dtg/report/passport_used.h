// Which stand passport a stored calibration result used, from its `fit.passport`
// (docs/formats.md): "SN-001 v3" for the stand's passport taken from the archive, the file for
// --passport, "ideal" when the result names none (the ideal stand).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace dtg::report {

std::string PassportUsed(const nlohmann::json& result);

}  // namespace dtg::report
