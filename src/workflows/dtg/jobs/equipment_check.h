// Before a session runs for a certificate (jobs::Certify): the current-measurement chain's
// instruments in the archive's equipment register (dtg/app/equipment.h) past their calibration
// due date. The lab file's equipment_policy decides (the given lab file, else the one the
// archive keeps): warn (the default) names each instrument and its due date; refuse throws
// equipment.past-due (bad input, exit 2) before anything is measured or stored. The gyro's own
// due date is not checked: a gyro past due is what comes to be calibrated.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/report/lab_file.h"

namespace dtg::jobs {

// The warnings (empty: nothing past due, or no register). `today` as app::Today. An archive that
// does not exist yet has no register: nothing to check.
std::vector<std::string> CheckEquipmentDue(const std::string& archive,
                                           const std::optional<report::LabFile>& lab,
                                           const std::string& today);

}  // namespace dtg::jobs
