#include "dtg/study/plan_design.h"

#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/passport_priors.h"
#include "dtg/request_checks.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/units.h"

namespace dtg::study {

void PlanDesignOptions::Validate() const {
  CheckNeeds("request.stand_model", "stand_model", stand_model == StandModel::kKinematic,
             {{"estimate_passport", "true"}}, estimate_passport);
  if (level_prior_arcsec) CheckedPriorArcsec(*level_prior_arcsec, "level_prior_arcsec");
  if (sigma_current_mA)
    CheckInRange("request.sigma_current_mA", "sigma_current_mA", *sigma_current_mA,
                 sim::kSigmaCurrentRange_mA, "mA");
}

PlanPrediction PredictPlan(const TestPlan& plan, const sim::GyroDescription& gyro_in,
                           const StandPassport& passport_in, const Site& site,
                           const PlanDesignOptions& options) {
  options.Validate();
  if (options.estimate_passport && options.stand_model != StandModel::kFree)
    ThrowBadInput("plan.stand-model",
                  "plan design by the joint fit estimates a free passport only; the kinematic "
                  "stand model's bound is dtg_app's MakePlanReport (closed-form information)");
  sim::GyroDescription gyro = gyro_in;
  if (options.sigma_current_mA) {
    gyro.noise = sim::GyroNoise{};
    gyro.noise.noise_current_sigma_mA = *options.sigma_current_mA;
    gyro.noise.lock_repeatability_arcsec = 0.0;
  }
  // Turn-on spread only moves w0, which is estimated per start: it cannot change the bound.
  gyro.noise.turn_on_spread_deg_h = 0.0;
  std::vector<std::string> labels;
  for (const PlannedStart& s : plan.starts)
    for (const PlannedPosition& p : s.positions) labels.push_back(p.label);
  std::optional<double> level_rad;
  if (options.level_prior_arcsec) level_rad = *options.level_prior_arcsec * kArcsecToRad;
  const StandPassport passport = WithAnglePriors(passport_in, labels, level_rad, std::nullopt);
  // The simulator supplies each row's sigma; the currents are then replaced by the exact steady
  // state at the nominal angles, so the fit below sits at the truth with zero residual.
  sim::NormalSource rng(1);
  sim::StaticSimulationOptions so;
  so.level = sim::StaticSimulationOptions::Level::kMeans;
  sim::StaticSimulation s = sim::SimulateStatic(plan, gyro, passport, site, rng, so);
  MeasurementSet& set = s.measurements;
  for (MeasurementRow& r : set.rows)
    r.J_mA = sim::SteadyStateCurrents_mA(
        gyro.parameters, gyro.w0_mean_deg_h, r.theta_deg * kDegToRad, r.phi_deg * kDegToRad,
        r.base_azimuth_deg * kDegToRad, passport.AnglesRad(r.position), site);
  set.source = plan.name;
  CalibrationOptions co;
  co.method = Method::kJoint;
  co.joint.estimate_passport = options.estimate_passport;
  co.joint.fit_wh = options.fit_wh;
  co.joint.allow_unobservable = true;
  co.analyse_residuals = false;  // noise-free currents: the prediction needs the covariance only
  PlanPrediction out;
  out.row_sigma_mA = set.rows.front().sigma_J_mA.value_or(Eigen::Vector2d::Zero());
  out.result = Calibrate(set, passport, site, co);
  return out;
}

}  // namespace dtg::study
