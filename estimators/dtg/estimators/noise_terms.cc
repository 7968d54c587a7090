#include "dtg/estimators/noise_terms.h"

#include "dtg/current_model.h"
#include "dtg/units.h"

namespace dtg {

bool HasLockTerm(const MeasurementSet& set) {
  for (const MeasurementRow& r : set.rows)
    if (r.sigma_J_mA && r.lock_repeatability_arcsec && *r.lock_repeatability_arcsec > 0.0)
      return true;
  return false;
}

MeasurementSet WithLockTerm(const MeasurementSet& set,
                            const std::map<std::string, GyroParameters>& gyros,
                            const StandPassport& passport, const Site& site) {
  MeasurementSet out = set;
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  for (MeasurementRow& row : out.rows) {
    if (!row.sigma_J_mA || !row.lock_repeatability_arcsec) continue;
    const auto gyro = gyros.find(row.gyro);
    if (gyro == gyros.end()) continue;
    const Eigen::Vector2d lock_var = LockRepeatabilityVariance_mA2(
        gyro->second,
        SetPosition(row.theta_deg * kDegToRad, row.phi_deg * kDegToRad) *
            R3(row.base_azimuth_deg * kDegToRad),
        passport.AnglesRad(row.position), w_g, *row.lock_repeatability_arcsec * kArcsecToRad);
    row.sigma_J_mA = (row.sigma_J_mA->cwiseAbs2() + lock_var).cwiseSqrt();
  }
  return out;
}

StandPassport AnglesOfResult(const CalibrationResult& result, const StandPassport& given) {
  if (!result.passport_deg) return given;
  StandPassport p = given;
  for (const auto& [label, angles] : *result.passport_deg)
    for (int k = 0; k < kAngleSize; ++k)
      p.positions[label].angles_rad[k] = angles[k].value * kDegToRad;
  return p;
}

}  // namespace dtg
