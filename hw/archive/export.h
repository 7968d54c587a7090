// Archive -> measurements file (contract.md, dtg-measurements/1): one row per position that has a
// complete measurement, with `start` = the turn-on it was measured in (so rows of one start
// really share one w0), the mean currents, their batch-means standard uncertainty, `samples` and
// `duration_s`.
#pragma once

#include <string>
#include <vector>

#include "dtg/measurements.h"
#include "hw/archive/archive.h"

namespace dtg::hw {

struct ExportResult {
  MeasurementSet set;
  std::vector<std::string> missing;  // labels of planned positions without a complete measurement
};

// Throws dtg::Error (bad input) for an unknown session, (unanswerable) when no position is
// complete.
ExportResult ExportSession(Archive& archive, const std::string& session_name, int batches = 16);

}  // namespace dtg::hw
