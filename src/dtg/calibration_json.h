// The calibration result's file format `dtg-calibration/1` (docs/formats.md): the one place that
// writes it and the one place that reads it back (certificates, history, the scale factor a
// later session converts currents with). Everything else uses the typed CalibrationResult.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/calibration.h"

namespace dtg {

nlohmann::ordered_json ToJson(const CalibrationResult& r);
void WriteCalibrationJson(const std::string& path, const CalibrationResult& r);

// Reads a document ToJson wrote (also one stored before a later field existed: absent fields stay
// at their defaults). Throws dtg::Error (bad input, "calibration.format") naming `source` and the
// JSON path of the first value of the wrong kind, e.g. "archive.db: result 3:
// /gyros/0/parameters/Kx/value: expected a number".
CalibrationResult CalibrationFromJson(const nlohmann::json& j, const std::string& source);
// The same for a document's text (a file's bytes, an archive's stored result).
CalibrationResult CalibrationFromJsonText(const std::string& text, const std::string& source);

// The fit's details and provenance as `fit` lists them after its figures, in the file's order
// (also the text table's "key value" list).
nlohmann::ordered_json FitDetailsJson(const CalibrationResult& r);
// The site record as the result (and a session in the archive) states it.
nlohmann::ordered_json ResultSiteJson(const ResultSite& site);
// A gyro's covariance: {"labels", "units", "entry_unit", "matrix"} (entry (i, j) in unit_i x
// unit_j).
nlohmann::ordered_json GyroCovarianceJson(const GyroCalibration& g);
// The passport reference as the result states it: {"file", "stand"} or {"archive", "stand",
// "version"}.
nlohmann::ordered_json PassportReferenceJson(const PassportReference& p);
// The priors' test (PriorCheck), angles in arcsec.
nlohmann::ordered_json PriorCheckJson(const PriorCheck& c);
// The result's noise.drift_walk object: source, value_deg_h_rth, estimate, note.
nlohmann::ordered_json DriftWalkNoteJson(const DriftWalkNote& note);

}  // namespace dtg
