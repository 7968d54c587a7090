#include "dtg/estimators/calibrate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dtg/error.h"
#include "dtg/estimators/consistency/drift_walk.h"
#include "dtg/estimators/consistency/drift_walk_estimate.h"
#include "dtg/estimators/consistency/geometry_diagnosis.h"
#include "dtg/estimators/consistency/noise_pooling.h"
#include "dtg/estimators/consistency/prior_conflict.h"
#include "dtg/estimators/consistency/residual_analysis.h"
#include "dtg/estimators/consistency/statistics.h"
#include "dtg/estimators/joint_linear_map.h"
#include "dtg/estimators/noise_terms.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/stand_uncertainty.h"
#include "dtg/estimators/uncertainty_budget.h"
#include "dtg/units.h"

namespace dtg {

void CalibrationOptions::Validate() const {
  CheckInRange("request.drift_walk_deg_h_rth", "drift_walk_deg_h_rth", drift_walk_deg_h_rth,
               kDriftWalkRange_deg_h_rth, "deg/h/rt(h)");
  CheckInRange("request.noise_term_passes", "noise_term_passes", noise_term_passes, {0.0, 100.0},
               "");
  gate.Validate();
  if (method == Method::kIterative) iterative.Validate();
  if (method == Method::kJoint) joint.Validate();
}

namespace {

// `previous`: a result whose K puts the drift walk into current space: for the seed's sigmas
// (their estimates do not depend on the weights, only their covariance does) and for the joint
// fit's generalised least squares per start.
CalibrationResult CalibrateOnce(const MeasurementSet& set, const StandPassport& passport,
                                const Site& site, const CalibrationOptions& options,
                                const CalibrationResult* previous = nullptr) {
  if (options.method == Method::kJoint) {
    if (!previous) return JointCalibration(set, passport, site, options.joint);
    // Unlike the seed's methods, the joint estimate itself moves with the weights (generalised
    // least squares per start); the previous K only scales the walk into current space.
    JointOptions joint = options.joint;
    joint.drift_walk_deg_h_rth = options.drift_walk_deg_h_rth;
    for (const GyroCalibration& g : previous->gyros) joint.walk_K_deg_h_mA[g.id] = g.Values().K();
    return JointCalibration(set, passport, site, joint);
  }
  // The seed's methods: one 8-position problem per gyro of the set.
  std::vector<EightPositionProblem> problems;
  std::unordered_map<std::string, const GyroCalibration*> previous_of;
  if (previous)
    for (const GyroCalibration& g : previous->gyros) previous_of.emplace(g.id, &g);
  for (const GyroRows& gyro : RowsByGyro(set)) {
    problems.push_back(BuildEightPositionProblem(set, gyro, passport, site));
    if (!options.seed_sigmas) problems.back().has_sigmas = false;
    const auto it = previous_of.find(gyro.gyro);
    if (it != previous_of.end() && problems.back().has_sigmas)
      problems.back().start_covariance_mA2 = SeedInputCovariance(
          problems.back(), set, it->second->Values().K(), options.drift_walk_deg_h_rth);
  }
  return options.method == Method::kAnalytic
             ? AnalyticCalibration(std::move(problems))
             : IterativeCalibration(std::move(problems), options.iterative);
}

// The rows for the first fit when the lock term is still to come: a component whose samples did
// not scatter (sigma_J = 0, allowed only with a lock column) gets the smallest positive sigma of
// the set (1 mA when there is none), so that the weights stay finite; the passes after it use
// sigma_eff, positive by the lock term.
MeasurementSet FirstPassRows(const MeasurementSet& set) {
  double floor_mA = 0.0;
  for (const MeasurementRow& r : set.rows)
    for (int k = 0; k < 2; ++k)
      if (r.sigma_J_mA && (*r.sigma_J_mA)(k) > 0.0 &&
          (floor_mA == 0.0 || (*r.sigma_J_mA)(k) < floor_mA))
        floor_mA = (*r.sigma_J_mA)(k);
  if (floor_mA == 0.0) floor_mA = 1.0;
  MeasurementSet out = set;
  for (MeasurementRow& r : out.rows)
    if (r.sigma_J_mA)
      for (int k = 0; k < 2; ++k)
        if (!((*r.sigma_J_mA)(k) > 0.0)) (*r.sigma_J_mA)(k) = floor_mA;
  return out;
}

// Rows whose sigmas were estimated from their samples: what noise pooling may replace.
bool HasEstimatedSigmas(const MeasurementSet& set) {
  return std::any_of(set.rows.begin(), set.rows.end(), [](const MeasurementRow& r) {
    return r.sigma_J_mA.has_value() && r.sigma_dof.has_value();
  });
}

// The priors against the data (prior_conflict.h): a conflict is unanswerable unless
// accept_prior_conflict, which keeps the result with the check flagged.
void TestPassportPriors(const StandPassport& priors, const GateOptions& gate,
                        CalibrationResult* result) {
  PriorCheck check = CheckPriors(*result, priors, gate.alpha);
  if (check.dof == 0) return;
  check.accepted = check.conflict && gate.accept_prior_conflict;
  result->prior_check = check;
}

// After the gate (a geometry fault in the rows is the more basic refusal, with its diagnosis).
void RefusePriorConflict(const std::string& source, const GateOptions& gate,
                         const CalibrationResult& result) {
  if (!result.prior_check) return;
  const PriorCheck& check = *result.prior_check;
  if (!check.conflict || check.accepted) return;
  std::string worst;
  for (const PriorCheck::Angle& a : check.worst)
    worst += fmt::format(
        "\n    {}[{}]: prior {:.4g} +- {:.4g} arcsec, estimate {:.4g} arcsec, "
        "normalised innovation {:+.3g}",
        kAngleTable[a.component].name, a.label, a.prior_rad / kArcsecToRad,
        a.prior_sigma_rad / kArcsecToRad, a.estimate_rad / kArcsecToRad, a.z);
  std::string fits;
  if (check.fitting_level_sigma_rad)
    fits += fmt::format(" {} about {:.0f}", RequestField("level_prior_arcsec"),
                        *check.fitting_level_sigma_rad / kArcsecToRad);
  if (check.fitting_azimuth_sigma_rad)
    fits += fmt::format("{} {} about {:.0f}", fits.empty() ? "" : ",",
                        RequestField("azimuth_prior_arcsec"),
                        *check.fitting_azimuth_sigma_rad / kArcsecToRad);
  ThrowUnanswerable(
      "passport.prior-conflict",
      fmt::format("{}: the data contradict the passport's priors (chi2 {:.4g} for {} degrees of "
                  "freedom, p = {:.3g} below {} {:g}): the stand's angles are not as the priors "
                  "say. The priors that disagree most:{}\n  A prior the data would fit:{}, or "
                  "none (the fit holds what the data do not give by itself). No passport was "
                  "written. {} keeps it, flagged prior_conflict.",
                  source.empty() ? "passport" : source, check.chi2, check.dof, check.p_value,
                  RequestField("consistency_alpha"), gate.alpha, worst,
                  fits.empty() ? " wider ones" : fits,
                  RequestField("accept_prior_conflict", "true")),
      Reason::kInconsistent, {}, {{"level_prior_arcsec", ""}, {"accept_prior_conflict", "true"}});
}

// What the noise model was, for the result's "noise" object.
NoiseNotes NoiseNotesOf(const NoisePooling& pooling, const CalibrationOptions& o) {
  NoiseNotes n;
  if (pooling.AnyEstimated())
    for (const PooledNoise& g : pooling.groups)
      n.estimated_sigmas.push_back({g.gyro, g.axis, g.rows, g.dof, g.bartlett_p, g.pooled});
  if (o.drift_walk_deg_h_rth > 0) n.drift_walk_deg_h_rth = o.drift_walk_deg_h_rth;
  return n;
}

// The walk the request states, or the estimate from the rows and the fit without a walk; sets
// `options->drift_walk_deg_h_rth` to the value the fit is to use.
std::optional<DriftWalkNote> DriftWalkOf(const MeasurementSet& effective,
                                         const CalibrationResult& fit, const StandPassport& angles,
                                         const Site& site, CalibrationOptions* options) {
  if (!options->drift_walk_source) return std::nullopt;
  DriftWalkNote n;
  n.source = *options->drift_walk_source;
  if (n.source != DriftWalkSource::kEstimated) {
    n.value_deg_h_rth = options->drift_walk_deg_h_rth;
    return n;
  }
  const DriftWalkEstimate e = EstimateDriftWalk(effective, fit, angles, site);
  options->drift_walk_deg_h_rth = 0.0;
  if (!e.not_estimated.empty()) {
    n.source = DriftWalkSource::kNone;
    n.note = "not estimated: " + e.not_estimated;
    return n;
  }
  n.estimate =
      DriftWalkEstimateNote{e.walk_deg_h_rth,    e.u_deg_h_rth, e.dof,      e.lower95_deg_h_rth,
                            e.upper95_deg_h_rth, e.p_value,     e.contrasts};
  if (!e.Shows()) {
    // The estimate is kept out of the fit: where a session cannot tell a walk from none, its
    // value is mostly noise (on the seed's plan anything from 0 to 0.1 deg/h/rt(h) for a true
    // 0.01), and a walk of that size would swamp the budget.
    n.source = DriftWalkSource::kNone;
    n.note = fmt::format(
        "the data show no walk (they do not exclude 0 at 95 %); one below {:.2g} deg/h/rt(h) is "
        "not excluded either and is not in the budget",
        e.upper95_deg_h_rth);
    return n;
  }
  // Below the range's open upper end: a walk that large is beyond every fit's model anyway.
  n.value_deg_h_rth = std::min(e.walk_deg_h_rth, std::nextafter(kDriftWalkRange_deg_h_rth.hi, 0.0));
  n.note = "the data show a walk; its degrees of freedom enter the parameters'";
  options->drift_walk_deg_h_rth = n.value_deg_h_rth;
  return n;
}

// Welch-Satterthwaite (GUM G.4) with the walk's own degrees of freedom: each estimate's dof
// was formed with the walk as a type-B term (infinite); its line u_drift adds u_drift^4 / nu to
// u^4 / dof.
void AddWalkDof(double walk_dof, CalibrationResult* result) {
  auto fold = [&](Estimate& e) {
    if (!e.sigma || !e.budget.drift || !(*e.sigma > 0.0)) return;
    const double u4 = std::pow(*e.sigma, 4.0);
    const double inv = (e.dof ? u4 / *e.dof : 0.0) + std::pow(*e.budget.drift, 4.0) / walk_dof;
    if (!(inv > 0.0)) return;
    e.dof = u4 / inv;
    e.k95 = CoverageFactor(0.95, *e.dof);
  };
  for (GyroCalibration& g : result->gyros) {
    for (const ParameterEstimates::Entry& p : g.parameters.Entries()) fold(p.estimate);
    for (auto& [start, w0] : g.drift_deg_h)
      for (Estimate& e : w0) fold(e);
  }
}

}  // namespace

CalibrationResult Calibrate(const MeasurementSet& set, const StandPassport& passport,
                            const Site& site, const CalibrationOptions& requested) {
  requested.Validate();
  // The walk may be estimated below, after the fits that do not use it.
  CalibrationOptions options = requested;
  // The rows are copied only where a step changes them (pooled sigmas, the lock term): a large
  // set is held once, not once per step.
  std::optional<MeasurementSet> pooled_rows, lock_rows;
  NoisePooling pooling;
  if (options.pool_noise && HasEstimatedSigmas(set)) {
    pooled_rows = set;
    pooling = PoolEstimatedNoise(&*pooled_rows);
  }
  const MeasurementSet& pooled = pooled_rows ? *pooled_rows : set;
  CalibrationResult result;
  if (!HasLockTerm(pooled)) {
    result = CalibrateOnce(pooled, passport, site, options);
  } else {
    result = CalibrateOnce(FirstPassRows(pooled), passport, site, options);
    for (int pass = 0; pass < options.noise_term_passes; ++pass) {
      std::map<std::string, GyroParameters> gyros;
      for (const GyroCalibration& g : result.gyros) gyros[g.id] = g.Values();
      lock_rows.reset();  // the previous pass's rows, before the next are made
      lock_rows = WithLockTerm(pooled, gyros, AnglesOfResult(result, passport), site);
      result = CalibrateOnce(*lock_rows, passport, site, options);
    }
  }
  const MeasurementSet& effective = lock_rows ? *lock_rows : pooled;
  const std::optional<DriftWalkNote> walk_note =
      DriftWalkOf(effective, result, AnglesOfResult(result, passport), site, &options);
  const bool walk = options.drift_walk_deg_h_rth > 0.0 && HasDwellTimes(effective) &&
                    effective.rows.front().sigma_J_mA.has_value();
  std::optional<CalibrationResult> first;
  if (walk) {
    first = result;
    result = CalibrateOnce(effective, passport, site, options, &*first);
  }
  // The passport's own uncertainty where the angles are held at it (stand_uncertainty.h): the
  // same solve with one angle moved at a time.
  const bool estimated = options.method == Method::kJoint && options.joint.estimate_passport;
  auto solve_with = [&](const MeasurementSet& rows, const StandPassport& p) {
    return CalibrateOnce(rows, p, site, options, first ? &*first : nullptr);
  };
  Eigen::MatrixXd stand_covariance;
  auto add_stand = [&] {
    if (!options.propagate_passport || passport.positions.empty() || estimated) return;
    stand_covariance =
        AddStandUncertainty([&](const StandPassport& p) { return solve_with(effective, p); },
                            passport, PositionLabels(effective), &result);
  };
  if (!options.analyse_residuals) {
    add_stand();
    return result;
  }
  result.noise = NoiseNotesOf(pooling, options);
  result.noise.drift_walk = walk_note;
  ResidualAnalysisInput in;
  in.effective = &effective;
  in.raw = &set;
  in.result = &result;
  in.angles = AnglesOfResult(result, passport);
  in.site = site;
  in.estimated_passport = options.method == Method::kJoint && options.joint.estimate_passport;
  in.priors = passport;
  in.gauge_sigma_rad = options.joint.gauge_sigma_rad;
  if (in.estimated_passport) in.gauges = result.details.inner_constraints;
  if (!in.estimated_passport && options.propagate_passport && !passport.positions.empty()) {
    // The gate's residual covariance carries the held passport's, as the budget's stand line.
    in.held_labels = PositionLabels(effective);
    in.held_covariance_rad2 = passport.CovarianceOf(in.held_labels);
  }
  in.drift_walk_deg_h_rth = options.drift_walk_deg_h_rth;
  if (options.method == Method::kJoint) {
    in.loss = options.joint.loss;
    in.loss_scale = options.joint.loss_scale;
  }
  in.common_noise_dof = pooling.common_dof;
  ResidualAnalysis analysis = AnalyseResiduals(in);
  // The priors are tested on their own (prior_conflict.h); the gate then tests the data alone:
  // the priors' innovation statistic is exactly the part of chi2 they add (to first order), so
  // chi2 less it, on dof less its, is the rows' misfit as if fitted without them.
  if (estimated) {
    TestPassportPriors(passport, options.gate, &result);
    if (result.prior_check && result.prior_check->dof > 0 && analysis.has_sigmas) {
      analysis.chi2 = std::max(analysis.chi2 - result.prior_check->chi2, 0.0);
      analysis.dof -= result.prior_check->dof;
    }
  }
  if (analysis.walk_applied) result.noise.drift_walk_deg_h_rth = options.drift_walk_deg_h_rth;
  // A misfit of no single row: the stand's geometry faults re-fitted (geometry_diagnosis.h), in
  // the joint fit's configuration, or with the angles held for the seed's methods.
  const auto diagnose = [&] {
    GeometryDiagnosisInput d(effective, passport, site,
                             options.method == Method::kJoint ? options.joint : JointOptions{});
    d.alpha = options.gate.alpha;
    d.noise_dof = analysis.noise_dof;
    d.original = Misfit{analysis.chi2, analysis.dof};  // what the gate refused
    return DiagnoseGeometry(d).summary;
  };
  ApplyConsistencyGate(std::move(analysis), set.source, options.gate, &result, diagnose);
  RefusePriorConflict(set.source, options.gate, result);
  add_stand();
  // Budget lines and the covariance (uncertainty_budget.h): the final solve as a function of the
  // rows' currents; with --estimate-passport the priors' part is the same differences over their
  // centres, already inside the joint fit's sigmas.
  BudgetInput budget;
  budget.noise_rows = &pooled;
  budget.effective = &effective;
  if (walk) {
    budget.drift_walk_deg_h_rth = options.drift_walk_deg_h_rth;
    for (const GyroCalibration& g : first->gyros) budget.walk_K_deg_h_mA[g.id] = g.Values().K();
  }
  budget.stand_covariance = stand_covariance;
  budget.max_rows = options.method == Method::kJoint ? kMaxJointBudgetRows : kMaxBudgetRows;
  budget.step_sigmas = options.method == Method::kJoint ? 1.0 : 0.1;
  if (options.method == Method::kJoint && !estimated && options.joint.loss == JointLoss::kNone) {
    // Weighted least squares with the angles held: D in closed form (joint_linear_map.h).
    budget.max_rows = kMaxBudgetRows;
    budget.linear_map = [&](const Eigen::MatrixXd& C_rows) {
      return JointLinearMap(effective, result, passport, site, C_rows);
    };
  }
  if (estimated && options.propagate_passport && !passport.positions.empty() &&
      static_cast<int>(effective.rows.size()) <= budget.max_rows) {
    // The joint fit's priors are the passport's sigmas alone (no covariance): so is their term.
    StandPassport priors = passport;
    priors.covariance_labels.clear();
    priors.covariance_rad2.resize(0, 0);
    budget.stand_in_method = true;
    budget.stand_covariance =
        StandCovariance([&](const StandPassport& p) { return solve_with(effective, p); }, priors,
                        PositionLabels(effective), result);
  }
  AddUncertaintyBudget([&](const MeasurementSet& rows) { return solve_with(rows, passport); },
                       budget, &result);
  if (walk && walk_note && walk_note->source == DriftWalkSource::kEstimated)
    AddWalkDof(walk_note->estimate->dof, &result);
  return result;
}

}  // namespace dtg
