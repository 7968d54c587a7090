// dtg-allan/1 (docs/formats.md): the Allan analysis of every series of a samples file or a
// session, each series' terms also in datasheet units (datasheet_units.h), the pools of the
// series that are one process (pooled_series.h), and the dwell recommendation drawn from it
// (dwell_recommendation.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"
#include "dtg/allan/pooled_series.h"

namespace dtg::allan {

struct AllanJsonContext {
  std::string source;       // the samples file, or ARCHIVE:SESSION
  std::string taus;         // all, octave, decade
  std::string calibration;  // where K came from ("" for mA)
};

nlohmann::ordered_json AllanJson(const std::vector<AllanSeries>& series,
                                 const AllanJsonContext& context);
// The document's `pooled` array.
nlohmann::ordered_json PooledJson(const std::vector<PooledSeries>& pools);

// The series of a dtg-allan/1 document read back: their points (tau_s, m, adev, n, edf; the
// intervals recomputed from adev and edf, the noise types left out) and the terms and bottom read
// from them, so that pooling a document's series gives the pools of the analysis that wrote it.
// Throws dtg::Error (bad input, allan.document) naming the member at fault.
std::vector<AllanSeries> SeriesFromAllanJson(const nlohmann::json& document,
                                             const std::string& source);

// The name of a noise-identification method in the JSON ("lag1-acf", "b1").
const char* NoiseIdName(NoiseIdMethod method);

}  // namespace dtg::allan
