#include "dtg/jobs/equipment_check.h"

#include <filesystem>
#include <memory>

#include "dtg/app/equipment.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"

namespace dtg::jobs {

std::vector<std::string> CheckEquipmentDue(const std::string& archive,
                                           const std::optional<report::LabFile>& given,
                                           const std::string& today) {
  std::vector<std::string> warnings;
  if (!hw::IsServerLocation(archive) && !std::filesystem::exists(archive)) return warnings;
  std::unique_ptr<hw::Archive> opened;
  try {
    opened = std::make_unique<hw::Archive>(archive, hw::OpenMode::kReadOnly);
  } catch (const dtg::Error& e) {
    // An empty PostgreSQL database (or file) that certify is about to make an archive of has no
    // register yet; anything else wrong with it is certify's own error to give.
    if (e.id() == "archive.not-an-archive") return warnings;
    throw;
  }
  hw::Archive& a = *opened;
  const std::vector<hw::EquipmentRecord> past = app::PastDueInstruments(a, today);
  if (past.empty()) return warnings;
  bool refuse = false;
  if (given) {
    refuse = given->refuse_past_due;
  } else if (const std::optional<hw::LabRecord> kept = a.CurrentLab()) {
    refuse =
        report::ParseLabFile(kept->yaml, a.db().path() + ": lab v" + std::to_string(kept->version))
            .refuse_past_due;
  }
  std::string list;
  for (const hw::EquipmentRecord& i : past) {
    const std::string one = "instrument " + i.serial + " (" + i.description + ", certificate " +
                            i.certificate + ") was due for calibration on " + i.due;
    list += (list.empty() ? "" : "; ") + one;
    warnings.push_back(one + " (today " + today + "; equipment register of " + a.db().path() + ")");
  }
  if (refuse)
    ThrowBadInput("equipment.past-due",
                  list + " (today " + today +
                      "); the lab's equipment_policy is past_due: refuse, so nothing is measured: "
                      "record the instrument's new calibration (dtgcal equipment add-instrument "
                      "with its new --certificate and --due) or change the policy");
  return warnings;
}

}  // namespace dtg::jobs
