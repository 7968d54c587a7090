// The certificate as a Digital Calibration Certificate (DCC) of PTB, schema 3.3.0 (namespace
// https://ptb.de/dcc, quantities in D-SI form, namespace https://ptb.de/si): the
// certificate.dcc.xml written beside the HTML, the JSON twin and the PDF, so that another lab's
// system can import the results. It is written from the `dtg-certificate/1` JSON alone (as the
// HTML is), so it carries the same content:
//
//   administrativeData   the software; coreData (the lab's country, language en, the
//                        certificate number as uniqueIdentifier, receipt, calibration and issue
//                        dates, performance location, what an amendment replaces); the item
//                        (model, serial, owner's id); the lab; the responsible persons (the
//                        operator; the signatory with mainSigner and cryptElectronicSignature
//                        once approved); the customer; the statements (status, honest labels,
//                        the decision rule with the overall conformity, traceability,
//                        deviations, the 7.8 statements, the electronic signature)
//   measurementResults   one measurementResult: the method and procedure, the software, the
//                        current-measurement chain as measuring equipment, the conditions as
//                        influence conditions, and one result per parameter and turn-on drift:
//                        its printed value and U (k = 2, coverage probability 0.95) as a si:real
//                        with measurementUncertaintyUnivariate/expandedMU, and its conformity
//                        (pass, fail, conditionalPass, conditionalFail) as metaData.
//
// D-SI units: deg/h/mA is \degree\hour\tothe{-1}\milli\ampere\tothe{-1}, deg/h is
// \degree\hour\tothe{-1} (degree and hour are accepted for use with the SI, SI brochure Table 8).
// The g of deg/h/g is the local gravity (physics.md: the specific force in units of the local g),
// not a unit of the SI: those values are divided by the site's g (g^2 for wh) and given per
// m s^-2 (\metre\tothe{-1}\second\tothe{2}); each such result's description states the printed
// value and the g used. The schema itself (LGPL-3.0, PTB) is not shipped; the tests check the
// document against the rules read from it and validate with xmllint when DTG_DCC_XSD names it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace dtg::report {

inline constexpr const char* kDccNamespace = "https://ptb.de/dcc";
inline constexpr const char* kDsiNamespace = "https://ptb.de/si";
inline constexpr const char* kDccSchemaVersion = "3.3.0";

// The DCC XML document (UTF-8) of the certificate `c` (dtg-certificate/1).
std::string CertificateDcc(const nlohmann::ordered_json& c);

// `text` with & < > " ' as XML entities; control characters other than tab and newline, which
// XML 1.0 cannot carry, dropped.
std::string XmlEscape(const std::string& text);

}  // namespace dtg::report
