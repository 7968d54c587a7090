// The lab a certificate is issued under and the number it gets, both kept by the archive: a lab
// file given once (`--lab`) is stored as the archive's next lab version when it changed, and
// later reports of the archive use the latest version without the flag; the number is the lab's
// prefix and a sequence the archive keeps (hw::Archive::IssueCertificateNumber).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "dtg/report/lab_file.h"

namespace dtg::report {

struct AppliedLab {
  std::optional<LabFile> lab;  // nullopt: no lab given nor kept (not for issue)
  int version = 0;             // the archive's version of it
  bool kept = false;           // taken from the archive, not given
  // lab->current_chain is the archive's equipment register's instruments (their ids, their own
  // certificates and due dates), not the lab file's list: the register has entries.
  bool chain_from_register = false;
};

// Keeps `lab` in the archive (opened for writing): its version, new when the text changed.
// Throws dtg::Error as hw::Archive does.
int KeepLab(const std::string& archive, const LabFile& lab);

// The lab of a certificate: `given` (already read) kept in the archive, else the archive's latest
// lab (read back; `lab.*` when it no longer reads), else none. Its current_chain is the equipment
// register's instruments when the register holds any (chain_from_register); a lab with neither
// is refused as RequireChain does, before the lab is kept. Opens the archive for writing only
// when a lab is given.
AppliedLab ApplyLab(const std::string& archive, const std::optional<LabFile>& given);

// A certificate under `lab` names the chain that measured the torquer currents (ISO/IEC 17025
// 6.5): the lab file's current_chain, else the instruments of `archive`'s equipment register (an
// archive that does not exist yet has none). Throws dtg::Error (bad input, lab.no-chain) naming
// the lab file and current_chain when it has neither; certify checks it before the run.
void RequireChain(const LabFile& lab, const std::string& archive);

// The number of the certificate of `result_id` under `lab` (the archive opened for writing).
std::string IssueNumber(const std::string& archive, const AppliedLab& lab, std::int64_t result_id);

}  // namespace dtg::report
