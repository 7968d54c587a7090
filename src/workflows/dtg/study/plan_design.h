// Plan design (issue 6): what a test plan can determine before the stand runs. For the joint
// model, the predicted 1-sigma of every parameter is the Cramér–Rao bound, the inverse Fisher
// information (J^T W J)^-1 at the nominal gyro and passport, with W the inverse variances of the
// position means that the simulator reports for this plan and gyro (white noise over the dwell,
// ADC, lock repeatability, random walk; sim/static_simulator.h). It is computed by fitting the
// joint model to the noise-free currents of the plan with those sigmas: at a zero-residual
// solution the joint's covariance is exactly (J^T W J)^-1, and its observability analysis gives
// the rank and the unobservable directions in parameter names.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "dtg/calibration.h"
#include "dtg/kinematic_stand.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/site.h"

namespace dtg::study {

struct PlanDesignOptions {
  bool estimate_passport = false;  // the passport is a parameter (with passport sigmas as priors)
  // With estimate_passport: free (the joint fit, angles per label) or kinematic (the minimal set
  // of the stand's error sources; dtg_app's MakePlanReport then takes the closed-form
  // information of dtg/plan_optimize/information.h, the joint fit has no kinematic stand).
  StandModel stand_model = StandModel::kFree;
  bool fit_wh = false;
  // White current noise of one sample, mA (1-sigma per axis), sim::kSigmaCurrentRange_mA. When
  // given it is the only noise:
  // the ADC, the random walk and the lock repeatability of the gyro description are switched
  // off, so the result is the plain Cramér–Rao bound for row sigmas S / sqrt(dwell x rate).
  std::optional<double> sigma_current_mA;
  // A level prior (inclinometer) on alpha and beta of every position without passport sigmas,
  // kAnglePriorRange_arcsec (dtg/passport_priors.h).
  std::optional<double> level_prior_arcsec;
  // Throws dtg::Error (bad input, request.<field>): sigma_current_mA outside
  // sim::kSigmaCurrentRange_mA, the prior out of range, the kinematic model without
  // estimate_passport.
  void Validate() const;
};

struct PlanPrediction {
  CalibrationResult result;
  // The standard uncertainty of each position mean the bound was computed with, mA (x, y of
  // the first row; rows differ only through dwell and the lock term).
  Eigen::Vector2d row_sigma_mA = Eigen::Vector2d::Zero();
};

PlanPrediction PredictPlan(const TestPlan& plan, const sim::GyroDescription& gyro,
                           const StandPassport& passport, const Site& site,
                           const PlanDesignOptions& options);

}  // namespace dtg::study
