#include "dtg/app/equipment_due.h"

#include "dtg/app/equipment.h"
#include "dtg/error.h"
#include "dtg/yaml_util.h"

namespace dtg::app {

namespace {

// The policy of the lab the archive keeps (its latest version); kWarn without one. The text was
// a lab file when it was kept (report::ParseLabFile); only its policy matters here.
PastDuePolicy KeptPolicy(hw::Archive& archive) {
  const std::optional<hw::LabRecord> kept = archive.CurrentLab();
  if (!kept) return PastDuePolicy::kWarn;
  const std::string source = archive.db().path() + ": lab v" + std::to_string(kept->version);
  try {
    return ReadEquipmentPolicy(LoadConfigYaml(kept->yaml, source, "lab"), source);
  } catch (const YAML::Exception& e) {
    ThrowBadInput("lab.schema", Where(source, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
}

}  // namespace

std::vector<std::string> CheckEquipmentDue(hw::Archive& archive,
                                           const std::optional<PastDuePolicy>& policy,
                                           const std::string& today) {
  std::vector<std::string> warnings;
  const std::vector<hw::EquipmentRecord> past = PastDueInstruments(archive, today);
  if (past.empty()) return warnings;
  const PastDuePolicy applied = policy ? *policy : KeptPolicy(archive);
  const std::string where = archive.db().path();
  std::string list;
  for (const hw::EquipmentRecord& i : past) {
    const std::string one = "instrument " + i.serial + " (" + i.description + ", certificate " +
                            i.certificate + ") was due for calibration on " + i.due;
    list += (list.empty() ? "" : "; ") + one;
    warnings.push_back(one + " (today " + today + "; equipment register of " + where + ")");
  }
  if (applied == PastDuePolicy::kRefuse)
    ThrowBadInput("equipment.past-due",
                  list + " (today " + today +
                      "); the lab's equipment_policy is past_due: refuse, so nothing is measured: "
                      "record the instrument's new calibration in the equipment register (its "
                      "next version, with the new certificate and due date) or change the policy");
  return warnings;
}

}  // namespace dtg::app
