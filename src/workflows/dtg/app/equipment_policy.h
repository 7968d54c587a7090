// The lab's policy for an instrument of the equipment register past its calibration due date:
// the lab file's `equipment_policy: {past_due: warn|refuse}` (dtg-lab/1,
// docs/formats.md#lab-file-yaml), read here once for report::ParseLabFile and for the lab the
// archive keeps (equipment_due.h). Needs only yaml-cpp (the fuzz build compiles it in).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace dtg::app {

// equipment_policy.past_due of a lab file.
enum class PastDuePolicy { kWarn, kRefuse };

// The `equipment_policy` of the lab file document `lab_root`; kWarn when the key is absent.
// Throws dtg::Error (bad input, lab.schema, with file:line:column) for a value that is not a
// mapping, an unknown key, a missing past_due or one that is not warn or refuse.
PastDuePolicy ReadEquipmentPolicy(const YAML::Node& lab_root, const std::string& source);

}  // namespace dtg::app
