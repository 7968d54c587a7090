#include "dtg/hw/archive/export.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dtg/error.h"
#include "dtg/hw/archive/batch_means.h"
#include "dtg/measurement_visit.h"
#include "dtg/units.h"

namespace dtg::hw {

void ExportOptions::Validate() const {
  CheckInRange("request.batches", "batches", batches, kBatchesRange, "");
  CheckInRange("request.lock_repeatability_arcsec", "lock_repeatability_arcsec",
               lock_repeatability_arcsec, kLockRepeatabilityRange_arcsec, "arcsec");
}

ExportResult ExportSession(Archive& archive, const std::string& session_name,
                           const ExportOptions& options) {
  const std::optional<SessionRecord> session = archive.FindSession(session_name);
  if (!session)
    ThrowBadInput("archive.no-session",
                  archive.db().path() + ": no session '" + session_name + "'");
  return ExportSession(archive, *session, options);
}

ExportResult ExportSession(Archive& archive, const SessionRecord& session,
                           const ExportOptions& options) {
  options.Validate();
  const int batches = options.batches;
  const std::string& session_name = session.name;
  ExportResult out;
  out.set.source = archive.db().path() + ":" + session_name;
  for (const PositionRecord& p : archive.Positions(session.id)) {
    const std::optional<MeasurementRecord> m = archive.CompleteMeasurementOf(p.id);
    if (!m) {
      out.missing.push_back(p.label);
      continue;
    }
    const std::vector<CurrentSample> samples = archive.Samples(m->id);
    std::vector<double> jx, jy;
    jx.reserve(samples.size());
    jy.reserve(samples.size());
    for (const CurrentSample& s : samples) {
      jx.push_back(s.Jx_mA);
      jy.push_back(s.Jy_mA);
    }
    const BatchMeanResult bx = BatchMean(jx, batches);
    const BatchMeanResult by = BatchMean(jy, batches);
    MeasurementRow row = RowAt(p, session.gyro_serial.empty() ? "gyro" : session.gyro_serial);
    // The turn-on it was measured in, not the planned start: a start measured across an
    // interruption has two turn-ons, each with its own w0.
    row.start = m->turn_on;
    row.J_mA = Eigen::Vector2d(bx.mean, by.mean);
    row.sigma_J_mA = Eigen::Vector2d(bx.sigma, by.sigma);
    row.sigma_dof = bx.batches - 1;  // B batch means: B - 1 degrees of freedom
    row.samples = static_cast<long>(samples.size());
    const double dt_s = samples.size() > 1
                            ? (samples.back().t_s - samples.front().t_s) / (samples.size() - 1)
                            : 0.0;
    row.duration_s = dt_s * static_cast<double>(samples.size());
    if (!samples.empty()) row.t_start_s = samples.front().t_s;
    if (options.lock_repeatability_arcsec > 0.0)
      row.lock_repeatability_arcsec = options.lock_repeatability_arcsec;
    out.set.rows.push_back(row);
  }
  if (out.set.rows.empty())
    ThrowUnanswerable("export.empty",
                      "session '" + session_name + "' has no completely measured position yet");
  ValidateMeasurementSet(out.set);
  out.sigma_note =
      "sigma_J = batch-means standard uncertainty (" + std::to_string(batches) + " batches)";
  if (options.lock_repeatability_arcsec > 0.0) {
    char lock_text[32];
    std::snprintf(lock_text, sizeof lock_text, "%g", options.lock_repeatability_arcsec);
    out.lock_term = true;
    out.sigma_note += std::string("; lock_repeatability_arcsec = ") + lock_text +
                      " arcsec per angle per lock, added to sigma_J by the estimators from their "
                      "own gyro model (GUM type B, docs/hardware.md)";
  }
  return out;
}

}  // namespace dtg::hw
