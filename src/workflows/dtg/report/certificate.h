// The content of a calibration certificate of one stored session (docs/report.md): the ISO/IEC
// 17025:2017 7.8 part (certificate_iso.h: the lab, customer, item, dates, procedure, conditions,
// traceability, deviations, statements, authorisation; honest labels for a simulated session, an
// ideal stand, no lab file); who and what
// was calibrated, where, when, with which stand passport and software; the SHA-256 of the
// exported measurements; every parameter with its value, standard uncertainty u and expanded
// uncertainty U = 2u (expanded_uncertainty.h), its budget lines and its IEEE 813 name; the
// consistency test; the residuals per position with their sigmas; the session's Allan curves;
// and, with a gyro specification, the decision per parameter (decision_rule.h). Held as the
// `dtg-certificate/1` JSON document, which is also the JSON twin written beside the HTML: the
// HTML shows nothing that the JSON does not hold.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"
#include "dtg/request_checks.h"

namespace dtg::report {

// The ambient temperature an operator may state, degC: a lab's room, not a thermal chamber.
inline constexpr Range kAmbientTemperatureRange_c{-40.0, 60.0};

// What the operator states on the certificate that neither the archive nor the lab file knows.
// Request fields (dtg/error.h): customer, customer_address, item_model, owner_id, received,
// temperature_c, conditions, deviations.
struct CertificateDetails {
  std::string customer, customer_address;  // empty: the lab file's default customer
  std::string item_model;                  // the item's model (type), e.g. GVK-6
  std::string owner_id;                    // the owner's identification of the item
  std::string received;                    // date of receipt of the item, YYYY-MM-DD
  std::optional<double> temperature_c;     // ambient temperature during the calibration, degC
  std::vector<std::string> conditions;     // further conditions, "NAME=VALUE" (unit in VALUE)
  std::vector<std::string> deviations;     // deviations from the procedure, one sentence each
  // Throws dtg::Error (bad input, request.<field>): a date that is not YYYY-MM-DD, a temperature
  // outside kAmbientTemperatureRange_c, a condition without NAME=VALUE, an empty deviation, a
  // text of more than one line.
  void Validate() const;
};

// Request fields (dtg/error.h): archive, session, spec_file, lab_file and the details'.
struct CertificateRequest {
  std::string archive;  // session archive (written only to keep the lab and take a number)
  // Session name (`latest`: the archive's newest session, of `gyro` when given); its latest
  // stored result is certified. Empty with `gyro`: the session of that gyro's latest result.
  std::string session;
  std::string gyro;       // gyro serial: which sessions `latest` and an empty session mean
  std::string spec_file;  // dtg-gyro-spec/1 YAML; empty: no conformity decision
  // dtg-lab/1 YAML (lab_file.h), kept by the archive; empty: the lab the archive keeps, else no
  // lab: the certificate is marked "no lab file: not for issue".
  std::string lab_file;
  CertificateDetails details;
  // Throws dtg::Error (bad input, request.<field>) when the archive, or the session and the gyro,
  // are not named, and as the details' Validate; BuildCertificate calls it.
  void Validate() const;
};

struct Certificate {
  nlohmann::ordered_json json;            // dtg-certificate/1
  std::vector<allan::AllanSeries> allan;  // the curves the figure draws (also in json.allan)
};

// With a lab (given or kept), the archive is opened for writing once the session and its result
// are known: the lab file is kept (a new version when it changed) and the certificate's number
// taken (hw::Archive::IssueCertificateNumber: the number issued before for this result and prefix,
// else the next one). Without one, the archive is only read and the number is
// DTG-<session>-R<result id>.
// Throws dtg::Error (bad input): the request's, `archive.no-session` as export does,
// `report.no-result` when the session has no stored calibration result (its remedy: certify it,
// resume = the session), `calibration.format` (dtg/calibration_json.h)
// when the stored result is not readable dtg-calibration/1, `spec.*` for the specification,
// `lab.*` for the lab file (also a kept one that no longer reads); and as the export and the Allan
// analysis do.
Certificate BuildCertificate(const CertificateRequest& request);

}  // namespace dtg::report
