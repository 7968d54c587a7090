// The `coefficients` workflow: what a navigation computer needs to compensate the gyro, from a
// calibration result (dtg-calibration/1), in a file of its own (docs/formats.md, "Compensation
// coefficients"): K and K^-1, Wn, wh, the turn-on drift w0 of each start with the turn-on mean
// and spread, their covariance, in deg/h and rad/s, and what they are valid for (gyro serial,
// session, passport, site, certificate number and date when a certificate is given, the
// temperature, which no result records). Formats: `json` (dtg-coefficients/1), `yaml` (the same
// document), `c-header` (C99 and C++, no dependency beyond <math.h> and <stddef.h>, with the
// compensation of dtg/compensator.h as inline functions) and `kalibr` (the noise keys of
// Kalibr's imu.yaml, in rad/s/sqrt(Hz) and rad/s^2/sqrt(Hz), from an Allan analysis and the
// result's drift walk). The CLI and Python fill the request; neither formats anything itself.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dtg/calibration.h"
#include "dtg/compensator.h"

namespace dtg::app {

struct CoefficientsRequest {
  // The calibration: a dtg-calibration/1 file, or a result read already.
  std::string result;
  std::optional<CalibrationResult> result_value;
  // Which gyro of the result ("": the result must hold one).
  std::string gyro;
  // c-header | yaml | json | kalibr.
  std::string format;
  // A certificate of this result (dtg-certificate/1): its number and dates go into the validity.
  // Refused when it certifies other values than the result's.
  std::string certificate;
  // kalibr: a dtg-allan/1 analysis of the gyro's samples, whose angle random walk gives the
  // noise density (and whose rate random walk the random walk, when the result states no drift
  // walk).
  std::string allan;
  // c-header: the prefix of every name the header defines (a C identifier).
  std::string c_prefix = "dtg";
  // Write the text here ("-": standard output); empty: not written (the outcome has it).
  std::string out;

  // Every field and their combinations; throws dtg::Error (bad input, request.<field>).
  void Validate() const;
};

// What the coefficients are valid for.
struct CoefficientsValidity {
  std::string source;  // the result file, or the caller's name for a value
  std::string gyro, method, session, archive, passport;
  std::optional<ResultSite> site;
  std::optional<bool> consistent;
  std::optional<double> p_value;
  std::string certificate_number, certificate_issued_utc, calibration_utc;
  std::string temperature = "not recorded (no calibration result carries a temperature)";
};

struct CoefficientsOutcome {
  std::string text;                 // the file's contents in the format asked for
  nlohmann::ordered_json document;  // the dtg-coefficients/1 document (every format's source)
};

// Throws dtg::Error: bad input (the request, the files: calibration.not-a-result,
// coefficients.certificate, coefficients.noise, ...). The output is written atomically, after
// everything was read and formatted.
CoefficientsOutcome Coefficients(const CoefficientsRequest& request);

// The dtg-coefficients/1 document of one gyro (the json format's text is its dump).
nlohmann::ordered_json CoefficientsDocument(const Compensator& c, const CoefficientsValidity& v);
// The document as block YAML: every float with a decimal point and a signed exponent, so that
// YAML 1.1 readers (PyYAML, Kalibr's) read floats too.
std::string CoefficientsYaml(const nlohmann::ordered_json& document);
// The C header (docs/formats.md): every array and function named `prefix_...`.
std::string CoefficientsCHeader(const Compensator& c, const CoefficientsValidity& v,
                                const std::string& prefix);

}  // namespace dtg::app
