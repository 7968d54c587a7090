// The ISO/IEC 17025:2017 7.8 part of a certificate (docs/report.md#what-iso-iec-17025-asks):
// title, the lab (name, address, where the work was done, accreditation), the customer, the item
// (model, serial, owner's id as separate fields), the dates (receipt, calibration, issue), method
// and procedure, the conditions that influence the result, the uncertainty statement (k, coverage
// probability), the traceability of every input quantity (Earth rate, local gravity and the
// site's survey; the stand passport and where it came from; the current-measurement chain and its
// own calibration), the deviations from the procedure, the statements, and the authorisation
// block (blank in a draft). And the honest labels: a session from the simulator or the emulator,
// the stand taken as ideal, no lab file. Every text the page prints is in these JSON members.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/report/certificate.h"
#include "dtg/report/certificate_lab.h"

namespace dtg::report {

struct IsoInputs {
  const hw::SessionRecord* session = nullptr;
  std::vector<hw::EventRecord> events;  // the session's
  const hw::ResultRecord* stored = nullptr;
  const CalibrationResult* result = nullptr;
  const AppliedLab* lab = nullptr;
  const CertificateDetails* details = nullptr;
  std::optional<hw::PassportRecord> passport;  // the archive's record of the passport used
  std::string issued_utc;
};

// "simulator (...)" or "emulator (...)" when the session's data come from a simulation: the sim
// backend, or a protocol backend whose device named itself the emulator (DTG-STAND-EMU in the
// session's creation event); nullopt for a real stand.
std::optional<std::string> SimulatedSource(const hw::SessionRecord& session,
                                           const std::vector<hw::EventRecord>& events);

// Adds the members status, for_issue, not_for_issue, title, lab, customer, item, dates,
// procedure, conditions, uncertainty_statement, traceability, deviations, statements,
// authorisation and labels to the certificate `c`.
void AddIsoContent(const IsoInputs& in, nlohmann::ordered_json* c);

}  // namespace dtg::report
