// The lab file (`dtg-lab/1` YAML, docs/formats.md#lab-file-yaml): who issues the certificate
// (ISO/IEC 17025:2017 7.8.2.1 b, o), where the work is done, under which procedure (7.8.2.1 f),
// how its certificates are numbered (7.8.2.1 c), who may authorise them, and the
// current-measurement chain's instruments with their own calibration (the traceability of the
// torquer currents, 6.5). Given as `--lab` to certify and report and kept by the archive
// (hw::Archive::KeepLab), so later reports of the same archive use it without the flag.
//
//   format: dtg-lab/1
//   name: Example Gyro Calibration Laboratory
//   address: 12 Example Street, 101000 Example City
//   accreditation: none                      # optional
//   country: DE                              # optional: ISO 3166-1 alpha-2 (the DCC's)
//   work_location: stand room 2, building 3  # optional: default, the lab's address
//   site_survey: ...                         # optional: where the site's latitude, height, g come
//   from procedure: {id: DTG-CP-01, title: ...} certificates: {prefix: EXL-2026-, digits: 4}
//   signatories:
//     - {name: A. N. Example, role: Head of laboratory, public_key: ed25519:...}
//   current_chain:                          # optional when the archive's register holds them
//     - {instrument: ..., calibration: ..., due: 2027-03-31}
//   customer: {name: ..., address: ...}     # optional: the default customer
//   decision_rule:                          # optional: default guarded, w = 1 U, non-binary
//     rule: guarded-acceptance              # or simple-acceptance (ILAC-G8 4.2.1)
//     guard_band_U: 1.0                     # w = r U, r in (0, 3] (guarded only)
//     non_binary: true                      # conditional pass / fail (guarded only)
//   equipment_policy: {past_due: warn}      # optional: or refuse (an instrument past due)
//
// Signatories carry a name, a role and, to approve certificates, the public key of their Ed25519
// key pair (`dtgcal keygen` prints it; signature.h): approve signs only with a listed key, and
// verify accepts only signatures by the lab file's keys.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/app/equipment_policy.h"
#include "dtg/report/decision_rule.h"

namespace dtg::report {

struct LabSignatory {
  std::string name, role;
  std::string public_key;  // "ed25519:<base64>"; empty: this signatory cannot approve yet
};

// One instrument of the chain that measures the torquer currents, with its own calibration.
struct LabInstrument {
  std::string instrument;   // what it is, with its serial
  std::string calibration;  // its calibration certificate: number and issuer
  std::string due;          // YYYY-MM-DD: the calibration is due (valid until)
};

struct LabCustomer {
  std::string name, address;  // address may be empty
};

struct LabFile {
  std::string source;  // the file (or ARCHIVE: lab vN for a kept one)
  std::string text;    // the file's text, as the archive keeps it
  std::string name, address;
  std::string accreditation;  // empty: none stated
  std::string country;        // ISO 3166-1 alpha-2 code, two capitals; empty: not stated
  std::string work_location;  // empty: at the lab's address
  std::string site_survey;    // empty: not stated
  std::string procedure_id, procedure_title;
  std::string number_prefix;
  int number_digits = 4;
  std::vector<LabSignatory> signatories;
  // Empty: not in the file (the archive's equipment register holds the instruments: a certificate
  // without either is refused, certificate_lab.h).
  std::vector<LabInstrument> current_chain;
  std::optional<LabCustomer> customer;  // the default customer
  // The lab's decision rule for statements of conformity (decision_rule.h); nullopt: not stated
  // (the certificate applies the default and says so).
  std::optional<DecisionRule> decision_rule;
  // equipment_policy.past_due: refuse: certify and run refuse to start while an instrument of
  // the archive's equipment register is past its calibration due date (equipment.past-due);
  // warn (the default): they say so on standard error and go on.
  app::PastDuePolicy past_due = app::PastDuePolicy::kWarn;
};

constexpr int kMaxNumberDigits = 12;

// Throws dtg::Error (bad input) with file:line:column: `lab.*` as the input-file reader (1 MiB,
// UTF-8) and LoadConfigYaml do, `lab.format` (missing or another format), `lab.schema` (an
// unknown key, a required key missing, a text that is empty or too long, a prefix with other
// characters than letters, digits and . _ / -, digits outside 1..12, no signatory or no
// instrument in a current_chain given, a signatory named twice or with a public key that is not
// Ed25519's, a due date that is not a calendar date YYYY-MM-DD, a country that is not two capital
// letters, a decision rule that is not simple-acceptance or guarded-acceptance, a guard band
// outside kGuardBandRange_U or given with simple acceptance, an equipment_policy.past_due that is
// not warn or refuse).
LabFile ReadLabFile(const std::string& path);
LabFile ParseLabFile(const std::string& text, const std::string& source);

// "YYYY-MM-DD" is a date of the Gregorian calendar.
bool IsCalendarDate(const std::string& text);

}  // namespace dtg::report
