// Which stand passport a stored calibration result used, from its provenance (`fit.passport` in
// docs/formats.md): "SN-001 v3" for the stand's passport taken from the archive, the file for a
// passport file, "ideal" when the result names none (the ideal stand).
#pragma once

#include <string>

#include "dtg/calibration.h"

namespace dtg::report {

std::string PassportUsed(const CalibrationResult& result);

}  // namespace dtg::report
