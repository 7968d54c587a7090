// Before a session measures (RunSession: `dtgcal run`, and certify, which runs through it): the
// current-measurement chain's instruments in the archive's equipment register (equipment.h) past
// their calibration due date. The lab's equipment_policy decides (dtg-lab/1,
// docs/formats.md#lab-file-yaml): the lab file certify was given, else the one the archive keeps,
// else warn. warn names each instrument and its due date; refuse throws equipment.past-due (bad
// input, exit 2) before anything is measured or stored. The gyro's own due date is not checked:
// a gyro past due is what comes to be calibrated.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/app/equipment_policy.h"
#include "dtg/hw/archive/archive.h"

namespace dtg::app {

// The warnings for the operator (empty: nothing past due, or no register). `policy`: the given
// lab file's; nullopt: the archive's latest kept lab's, else kWarn. `today` as Today(). Throws
// equipment.past-due under kRefuse, and `lab.*` when the kept lab no longer reads.
std::vector<std::string> CheckEquipmentDue(hw::Archive& archive,
                                           const std::optional<PastDuePolicy>& policy,
                                           const std::string& today);

}  // namespace dtg::app
