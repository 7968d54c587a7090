// The content of a calibration certificate of one stored session (docs/report.md): who and what
// was calibrated, where, when, with which stand passport and software; the SHA-256 of the
// exported measurements; every parameter with its value, standard uncertainty u and expanded
// uncertainty U = 2u (expanded_uncertainty.h), its budget lines and its IEEE 813 name; the
// consistency test; the residuals per position with their sigmas; the session's Allan curves;
// and, with a gyro specification, the decision per parameter (decision_rule.h). Held as the
// `dtg-certificate/1` JSON document, which is also the JSON twin written beside the HTML: the
// HTML shows nothing that the JSON does not hold.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"

namespace dtg::report {

// Request fields (dtg/error.h): archive, session, spec_file.
struct CertificateRequest {
  std::string archive;  // session archive (read-only)
  // Session name (`latest`: the archive's newest session, of `gyro` when given); its latest
  // stored result is certified. Empty with `gyro`: the session of that gyro's latest result.
  std::string session;
  std::string gyro;       // gyro serial: which sessions `latest` and an empty session mean
  std::string spec_file;  // dtg-gyro-spec/1 YAML; empty: no conformity decision
  // Throws dtg::Error (bad input, request.<field>) when the archive, or the session and the gyro,
  // are not named;
  // BuildCertificate calls it.
  void Validate() const;
};

struct Certificate {
  nlohmann::ordered_json json;            // dtg-certificate/1
  std::vector<allan::AllanSeries> allan;  // the curves the figure draws (also in json.allan)
};

// Throws dtg::Error (bad input): the request's, `archive.no-session` as export does,
// `report.no-result` when the session has no stored calibration result (its remedy: certify it,
// resume = the session), `calibration.format` (dtg/calibration_json.h)
// when the stored result is not readable dtg-calibration/1, `spec.*` for the specification; and as
// the export and the Allan analysis do.
Certificate BuildCertificate(const CertificateRequest& request);

}  // namespace dtg::report
