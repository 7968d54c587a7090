#include "hw/archive/export.h"

#include "dtg/error.h"
#include "hw/archive/batch_means.h"

namespace dtg::hw {

ExportResult ExportSession(Archive& archive, const std::string& session_name, int batches) {
  const std::optional<SessionRecord> session = archive.FindSession(session_name);
  if (!session)
    ThrowBadInput("archive.no-session",
                  archive.db().path() + ": no session '" + session_name + "'");
  ExportResult out;
  out.set.source = archive.db().path() + ":" + session_name;
  for (const PositionRecord& p : archive.Positions(session->id)) {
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
    row.gyro = session->gyro_serial.empty() ? "gyro" : session->gyro_serial;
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
  return out;
}

}  // namespace dtg::hw
