#include "dtg/app/fit_request.h"

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "dtg/estimators/consistency/gate.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/passport_priors.h"
#include "dtg/units.h"

namespace dtg::app {

void FitRequest::Validate() const {
  CheckInRange("request.consistency_alpha", "consistency_alpha", consistency_alpha,
               kConsistencyAlphaRange, "");
  if (drift_walk_deg_h_rth)
    CheckInRange("request.drift_walk_deg_h_rth", "drift_walk_deg_h_rth", *drift_walk_deg_h_rth,
                 kDriftWalkRange_deg_h_rth, "deg/h/rt(h)");
  if (level_prior_arcsec) CheckedPriorArcsec(*level_prior_arcsec, "level_prior_arcsec");
  if (azimuth_prior_arcsec) CheckedPriorArcsec(*azimuth_prior_arcsec, "azimuth_prior_arcsec");
  CheckInRange("request.threads", "threads", threads, kRequestThreadsRange, "");
}

void FitRequest::ApplyTo(CalibrationOptions* options) const {
  options->gate.alpha = consistency_alpha;
  options->gate.accept_inconsistent = accept_inconsistent;
  options->gate.accept_prior_conflict = accept_prior_conflict;
  if (drift_walk_deg_h_rth) {
    options->drift_walk_deg_h_rth = *drift_walk_deg_h_rth;
    options->drift_walk_source = DriftWalkSource::kGiven;
  }
  options->joint.num_threads =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

StandPassport FitRequest::WithPriors(const StandPassport& passport,
                                     const MeasurementSet& set) const {
  auto rad = [](std::optional<double> arcsec) -> std::optional<double> {
    if (!arcsec) return std::nullopt;
    return *arcsec * kArcsecToRad;
  };
  std::vector<std::string> labels;
  for (const MeasurementRow& r : set.rows) labels.push_back(r.position);
  return WithAnglePriors(passport, labels, rad(level_prior_arcsec), rad(azimuth_prior_arcsec));
}

}  // namespace dtg::app
