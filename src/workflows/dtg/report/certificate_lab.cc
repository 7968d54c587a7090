#include "dtg/report/certificate_lab.h"

#include "dtg/hw/archive/archive.h"

namespace dtg::report {

int KeepLab(const std::string& archive, const LabFile& lab) {
  hw::Archive a(archive, hw::OpenMode::kReadWrite);
  return a.KeepLab(lab.name, lab.text);
}

AppliedLab ApplyLab(const std::string& archive, const std::optional<LabFile>& given) {
  AppliedLab out;
  if (given) {
    out.lab = given;
    out.version = KeepLab(archive, *given);
    return out;
  }
  hw::Archive a(archive, hw::OpenMode::kReadOnly);
  const std::optional<hw::LabRecord> kept = a.CurrentLab();
  if (!kept) return out;
  out.lab = ParseLabFile(kept->yaml, archive + ": lab v" + std::to_string(kept->version));
  out.version = kept->version;
  out.kept = true;
  return out;
}

std::string IssueNumber(const std::string& archive, const AppliedLab& lab, std::int64_t result_id) {
  hw::Archive a(archive, hw::OpenMode::kReadWrite);
  return a
      .IssueCertificateNumber(lab.lab->number_prefix, lab.lab->number_digits, result_id,
                              lab.version)
      .number;
}

}  // namespace dtg::report
