// Noise terms that need a gyro model, inferred here rather than at acquisition: a measurements
// file carries what was measured (sigma_J from the samples, the stand's lock repeatability
// s_lock in its own column), and the estimator that has K and Wn adds
//   sigma_eff^2 = sigma_J^2 + diag(G G^T) s_lock^2,   G = dJ/d(alpha, beta, gamma)
// (dtg/current_model.h LockRepeatabilityVariance_mA2): each lock of the stand adds random extra
// angles of 1-sigma s_lock to that visit (GUM type B). G depends on the gyro only at first
// order, so a fit with the batch sigmas, then refits with sigma_eff from the previous fit's
// gyro, converge in a couple of passes (CalibrationOptions::noise_term_passes).
#pragma once

#include <map>
#include <string>

#include "dtg/calibration.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg {

// Whether any row has a lock repeatability above zero and sigma columns to add it to.
bool HasLockTerm(const MeasurementSet& set);

// The rows with sigma_J replaced by sigma_eff for the given gyro models (by gyro id) and stand
// angles; rows without a lock repeatability keep their sigma_J.
MeasurementSet WithLockTerm(const MeasurementSet& set,
                            const std::map<std::string, GyroParameters>& gyros,
                            const StandPassport& passport, const Site& site);

// The stand angles a result used: its estimated passport where it has one, else `given`.
StandPassport AnglesOfResult(const CalibrationResult& result, const StandPassport& given);

}  // namespace dtg
