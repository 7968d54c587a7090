// Archive -> measurements file (docs/formats.md, dtg-measurements/1): one row per position that has a
// complete measurement, with `start` = the turn-on it was measured in (so rows of one start
// really share one w0), the mean currents, their batch-means standard uncertainty, `samples` and
// `duration_s`.
//
// The sigma of a row is the standard uncertainty of that visit's mean current *as a measurement
// at the position's label*: the batch-means uncertainty of the samples (current noise, honest
// for correlated noise) and, when the stand's locking repeatability s_lock is given, the
// scatter that each new lock adds (random extra angles of 1-sigma s_lock, GUM type B):
//   sigma^2 = sigma_batch^2 + diag(G G^T) s_lock^2,   G = dJ/d(alpha, beta, gamma)
// (dtg/lock_sensitivity.h), with G from the first-order gyro model that the exported rows
// themselves give in rate space (dtg/rate_space_fit.h; a 1% error in it is a 1% error in that
// term only). Without it a fit over positions visited once would see chi2 >> dof and quote
// sigmas too small by the lock scatter.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/measurements.h"
#include "dtg/site.h"
#include "dtg/hw/archive/archive.h"

namespace dtg::hw {

struct ExportOptions {
  int batches = 16;
  double lock_repeatability_arcsec = 0.0;  // 1-sigma per angle per lock; 0: batch means only
  std::optional<Site> site;                // the session's site; needed when the above is > 0
};

struct ExportResult {
  MeasurementSet set;
  std::vector<std::string> missing;  // labels of planned positions without a complete measurement
  bool lock_term = false;            // the lock repeatability is in sigma_J
  std::string sigma_note;            // how sigma_J was formed, for the file's comment
  std::string warning;               // non-empty when a requested lock term was left out
};

// Throws dtg::Error (bad input) for an unknown session, (unanswerable) when no position is
// complete.
ExportResult ExportSession(Archive& archive, const std::string& session_name,
                           const ExportOptions& options = {});
// The same for a session already looked up (its name and id are what is used).
ExportResult ExportSession(Archive& archive, const SessionRecord& session,
                           const ExportOptions& options = {});

}  // namespace dtg::hw
