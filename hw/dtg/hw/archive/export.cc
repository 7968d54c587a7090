#include "dtg/hw/archive/export.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dtg/error.h"
#include "dtg/current_model.h"
#include "dtg/rate_space_fit.h"
#include "dtg/units.h"
#include "dtg/hw/archive/batch_means.h"

namespace dtg::hw {

namespace {

// Adds the lock repeatability term to every row's sigma; false (rows untouched) when the rows do
// not determine the first-order gyro model it needs.
bool AddLockRepeatability(const ExportOptions& o, MeasurementSet* set, std::string* why) {
  const double lock_rad = o.lock_repeatability_arcsec * kArcsecToRad;
  const std::vector<RateSpaceFit> fits = FitRateSpace(*set, StandPassport{}, *o.site, false);
  for (const RateSpaceFit& f : fits) {
    if (!f.Determined() || !f.ScaleInvertible()) {
      *why = "the complete positions do not determine K and Wn in rate space";
      return false;
    }
  }
  const Eigen::Vector3d w_g = o.site->EarthRate_g_deg_h();
  for (MeasurementRow& row : set->rows) {
    const RateSpaceFit& f = fits.front();  // an exported session has one gyro
    const Eigen::Vector2d lock_var = LockRepeatabilityVariance_mA2(
        f.parameters,
        SetPosition(row.theta_deg * kDegToRad, row.phi_deg * kDegToRad) *
            R3(row.base_azimuth_deg * kDegToRad),
        {0.0, 0.0, 0.0}, w_g, lock_rad);
    row.sigma_J_mA = (row.sigma_J_mA->cwiseAbs2() + lock_var).cwiseSqrt();
  }
  return true;
}

}  // namespace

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
    MeasurementRow row;
    row.gyro = session.gyro_serial.empty() ? "gyro" : session.gyro_serial;
    row.start = m->turn_on;
    row.position = p.label;
    row.theta_deg = p.theta_deg;
    row.phi_deg = p.phi_deg;
    row.base_azimuth_deg = p.base_azimuth_deg;
    row.J_mA = Eigen::Vector2d(bx.mean, by.mean);
    row.sigma_J_mA = Eigen::Vector2d(bx.sigma, by.sigma);
    row.samples = static_cast<long>(samples.size());
    const double dt_s = samples.size() > 1
                            ? (samples.back().t_s - samples.front().t_s) / (samples.size() - 1)
                            : 0.0;
    row.duration_s = dt_s * static_cast<double>(samples.size());
    out.set.rows.push_back(row);
  }
  if (out.set.rows.empty())
    ThrowUnanswerable("export.empty",
                      "session '" + session_name + "' has no completely measured position yet");
  ValidateMeasurementSet(out.set);
  out.sigma_note = "sigma_J = batch-means standard uncertainty (" + std::to_string(batches) +
                   " batches)";
  if (options.lock_repeatability_arcsec > 0.0) {
    if (!options.site)
      throw std::logic_error("ExportSession: the lock repeatability term needs the site");
    std::string why;
    char lock_text[32];
    std::snprintf(lock_text, sizeof lock_text, "%g", options.lock_repeatability_arcsec);
    out.lock_term = AddLockRepeatability(options, &out.set, &why);
    if (!out.lock_term) out.warning = "lock repeatability not included in sigma_J: " + why;
    out.sigma_note += out.lock_term
                          ? std::string(" (+) stand lock repeatability ") + lock_text +
                                " arcsec per angle (GUM type B, docs/hardware.md)"
                          : std::string("; lock repeatability NOT included: ") + why;
  }
  return out;
}

}  // namespace dtg::hw
