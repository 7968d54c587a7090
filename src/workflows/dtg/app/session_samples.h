// The raw samples a session stored (the archive's sample_chunks), one block per position with a
// complete measurement, as `export --samples` writes them and `allan` analyses them; and the
// calibration result stored with the session. Opened read-only, as every reader of the archive.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/samples_csv.h"

namespace dtg::app {

struct SessionSamples {
  std::string source;                      // ARCHIVE:SESSION
  std::string gyro_serial;                 // the session's gyro ("" when none was recorded)
  std::vector<SampleBlock> blocks;         // start = the turn-on the visit was measured in
  std::vector<std::string> missing;        // planned positions without a complete measurement
  std::optional<std::string> result_json;  // the latest stored dtg-calibration/1 result
};

// `positions`: labels to keep (empty: all). Throws dtg::Error (bad input): `archive.no-session`
// as ExportStoredSession, `archive.no-position` for a label the session does not plan (naming its
// labels); (unanswerable) `export.empty` when no kept position has a complete measurement.
SessionSamples ReadSessionSamples(const std::string& archive, const std::string& session,
                                  const std::vector<std::string>& positions = {});

}  // namespace dtg::app
