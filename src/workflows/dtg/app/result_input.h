// A calibration result (dtg-calibration/1) given to a workflow that uses it (coefficients,
// apply): a file, read as `solve --json` and `certify --json` write it, or a result read already.
// A file of another of dtgcal's kinds is refused by naming what it is (a passport, a simulation
// truth, a certificate, a raw-samples file, ...), not with the first JSON path that does not fit.
#pragma once

#include <optional>
#include <string>

#include "dtg/calibration.h"
#include "dtg/input_file.h"

namespace dtg::app {

// A result holds a covariance of its parameters; 16 MiB is far beyond any result of a stand.
constexpr InputKind kResultInput{"calibration", "calibration result", 16 * kMiB};

// What `text` is, when it is one of the documents dtgcal reads or writes: "a stand passport
// (dtg-stand-passport/1)", "a raw-samples file (start,position,t_s,Jx_mA,Jy_mA)", ...; "" when it
// is none of them (it is then read as a result, and its first misfit named).
std::string DescribeDtgDocument(const std::string& text);

// Reads `path` (kResultInput's limits). Throws dtg::Error (bad input): calibration.not-a-result
// naming what the file is instead, calibration.syntax, calibration.format (a member of the wrong
// kind, with its JSON path), and as ReadInputFile does. `field` is the request field that named
// the file, for the remedy.
CalibrationResult ReadCalibrationResultFile(const std::string& path, const std::string& field);

// The result of a request: the value when given, else the file.
inline CalibrationResult RequestResult(const std::string& path,
                                       const std::optional<CalibrationResult>& value,
                                       const std::string& field) {
  return value ? *value : ReadCalibrationResultFile(path, field);
}

}  // namespace dtg::app
