#include "dtg/report/certificate_lab.h"

#include <filesystem>
#include <memory>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/pg_db.h"

namespace dtg::report {

int KeepLab(const std::string& archive, const LabFile& lab) {
  hw::Archive a(archive, hw::OpenMode::kReadWrite);
  return a.KeepLab(lab.name, lab.text);
}

namespace {

// The register's instruments, when it has any, stand for the lab file's chain: the register is
// where the lab keeps them current (each change recorded and audited), the lab file a fallback.
void ChainFromRegister(hw::Archive& a, AppliedLab* out) {
  if (!out->lab) return;
  const std::vector<hw::EquipmentRecord> instruments = a.Equipment("instrument");
  if (instruments.empty()) return;
  out->lab->current_chain.clear();
  for (const hw::EquipmentRecord& i : instruments)
    out->lab->current_chain.push_back({i.serial + ": " + i.description,
                                       "certificate " + i.certificate + " by " + i.issuer +
                                           " (equipment register, version " +
                                           std::to_string(i.version) + ")",
                                       i.due});
  out->chain_from_register = true;
}

[[noreturn]] void NoChain(const LabFile& lab, const std::string& archive) {
  ThrowBadInput(
      "lab.no-chain",
      lab.source +
          ": current_chain: the lab file lists no instrument of the "
          "current-measurement chain and the equipment register of " +
          archive +
          " holds none; a certificate names the chain that measured the torquer "
          "currents: list it under current_chain, or add the instruments to the register");
}

}  // namespace

void RequireChain(const LabFile& lab, const std::string& archive) {
  if (!lab.current_chain.empty()) return;
  if (!hw::IsServerLocation(archive) && !std::filesystem::exists(archive)) NoChain(lab, archive);
  std::unique_ptr<hw::Archive> a;
  try {
    a = std::make_unique<hw::Archive>(archive, hw::OpenMode::kReadOnly);
  } catch (const dtg::Error& e) {
    // An empty database (or file) certify is about to make an archive of: no register yet.
    if (e.id() == "archive.not-an-archive")
      NoChain(lab, hw::IsServerLocation(archive) ? hw::RedactedUri(archive) : archive);
    throw;
  }
  if (a->Equipment("instrument").empty()) NoChain(lab, a->db().path());
}

AppliedLab ApplyLab(const std::string& archive, const std::optional<LabFile>& given) {
  AppliedLab out;
  if (given) {
    RequireChain(*given, archive);
    out.lab = given;
    out.version = KeepLab(archive, *given);
    hw::Archive a(archive, hw::OpenMode::kReadOnly);
    ChainFromRegister(a, &out);
    return out;
  }
  hw::Archive a(archive, hw::OpenMode::kReadOnly);
  const std::optional<hw::LabRecord> kept = a.CurrentLab();
  if (!kept) return out;
  out.lab = ParseLabFile(kept->yaml, a.db().path() + ": lab v" + std::to_string(kept->version));
  out.version = kept->version;
  out.kept = true;
  ChainFromRegister(a, &out);
  if (out.lab->current_chain.empty()) NoChain(*out.lab, a.db().path());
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
