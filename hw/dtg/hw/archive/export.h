// Archive -> measurements file (docs/formats.md, dtg-measurements/1): one row per position that has
// a complete measurement, with `start` = the turn-on it was measured in (so rows of one start
// really share one w0), the mean currents, their batch-means standard uncertainty, `samples` and
// `duration_s`.
//
// The export writes what was measured and nothing it would have to infer: sigma_J is the
// batch-means standard uncertainty of the samples (current noise, honest for correlated noise);
// the stand's locking repeatability s_lock, when given, goes into its own column
// (`lock_repeatability_arcsec`), and `t_start_s` holds each visit's first sample time. The lock
// term diag(G G^T) s_lock^2 (G = dJ/d(alpha, beta, gamma)) needs a gyro model, so the estimators
// add it from their own K and Wn, iterated with the fit (dtg/estimators/noise_terms.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "dtg/measurements.h"
#include "dtg/request_checks.h"
#include "dtg/site.h"

namespace dtg::hw {

// Batches for the standard uncertainty of each mean: [2, 1000].
inline constexpr Range kBatchesRange{2.0, 1000.0};
// The stand's locking repeatability, arcsec 1-sigma: [0, 3600].
inline constexpr Range kLockRepeatabilityRange_arcsec{0.0, 3600.0};

struct ExportOptions {
  int batches = 16;
  double lock_repeatability_arcsec = 0.0;  // 1-sigma per angle per lock; 0: no lock column
  // Throws dtg::Error (bad input, request.<field>) for a field outside its range; ExportSession
  // calls it.
  void Validate() const;
};

struct ExportResult {
  MeasurementSet set;
  std::vector<std::string> missing;  // labels of planned positions without a complete measurement
  bool lock_term = false;            // the rows carry the lock repeatability column
  std::string sigma_note;            // how sigma_J was formed, for the file's comment
};

// Throws dtg::Error (bad input) for an unknown session, (unanswerable) when no position is
// complete.
ExportResult ExportSession(Archive& archive, const std::string& session_name,
                           const ExportOptions& options = {});
// The same for a session already looked up (its name and id are what is used).
ExportResult ExportSession(Archive& archive, const SessionRecord& session,
                           const ExportOptions& options = {});

}  // namespace dtg::hw
