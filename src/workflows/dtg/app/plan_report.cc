#include "dtg/app/plan_report.h"

#include <cmath>

#include <algorithm>
#include "dtg/calibration_json.h"
#include "dtg/parameters.h"
#include "dtg/plan_optimize/information.h"
#include "dtg/sim/row_sigma.h"
#include "dtg/stand_time.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {

nlohmann::ordered_json SigmaJson(const Estimate& e, const char* unit) {
  nlohmann::ordered_json j;
  j["sigma"] = e.sigma ? nlohmann::ordered_json(*e.sigma) : nlohmann::ordered_json(nullptr);
  if (unit) j["unit"] = unit;
  return j;
}

// The kinematic stand's bound: the closed-form information over the plan's own azimuths, its
// pseudo-inverse where the plan leaves directions undetermined (what the joint fit's
// allow_unobservable reports for the free model).
void KinematicPrediction(const sim::GyroDescription& gyro, const StandPassport& passport,
                         const Site& site, const study::PlanDesignOptions& o, PlanReport* r) {
  std::vector<double> azimuths;
  for (const PlannedStart& s : r->plan.starts)
    if (std::find(azimuths.begin(), azimuths.end(), s.base_azimuth_deg) == azimuths.end())
      azimuths.push_back(s.base_azimuth_deg);
  plan_opt::InformationOptions io;
  io.fit_wh = o.fit_wh;
  io.estimate_passport = true;
  io.stand_model = StandModel::kKinematic;
  io.level_prior_arcsec = o.level_prior_arcsec;
  io.sigma_current_mA = o.sigma_current_mA;
  const plan_opt::InformationModel model(gyro, passport, site, plan_opt::FullStandSpace(azimuths),
                                         {}, io);
  const plan_opt::Analysis a = model.AnalysePlan(r->plan);
  auto estimate = [&](double value, int k) {
    Estimate e;
    e.value = value;
    if (a.determined[static_cast<std::size_t>(k)]) e.sigma = std::sqrt(std::max(0.0, a.cov(k, k)));
    return e;
  };
  CalibrationResult& p = r->prediction;
  p.method = Method::kJoint;  // the joint model's information, no fit
  GyroCalibration g;
  const GyroParameters values = model.gyro().parameters;
  int k = 0;
  for (const ParameterInfo& info : kGyroParameterTable) {
    if (info.seed || o.fit_wh) {
      g.parameters[info.name] = estimate(values.Value(info), k++);
    } else {
      Estimate held;
      held.value = values.Value(info);
      held.fitted = false;
      g.parameters[info.name] = held;
    }
  }
  for (std::size_t s = 0; s < r->plan.starts.size(); ++s) {
    std::array<Estimate, 2> w0;
    for (int i = 0; i < 2; ++i) w0[i] = estimate(model.gyro().w0_mean_deg_h[i], k++);
    g.drift_deg_h[r->plan.starts[s].id] = w0;
  }
  p.gyros.push_back(std::move(g));
  for (; k < static_cast<int>(a.names.size()); ++k) {
    r->stand_names.push_back(a.names[static_cast<std::size_t>(k)]);
    r->stand_sigma_rad.push_back(estimate(0.0, k).sigma);
  }
  p.rank = a.rank;
  p.parameter_count = a.parameter_count;
  p.unobservable = a.unobservable;
  r->stand_model = StandModel::kKinematic;
  // The row sigma of the first position mean, as plan design reports it.
  const PlannedStart& s0 = r->plan.starts.front();
  const PlannedPosition& p0 = s0.positions.front();
  sim::GyroDescription noise = model.gyro();
  const long n = std::max(1L, std::lround(p0.dwell_s * r->plan.sample_rate_hz));
  r->row_sigma_mA =
      sim::RowVarianceOfMean(noise, site, p0.theta_deg * kDegToRad, p0.phi_deg * kDegToRad,
                             s0.base_azimuth_deg * kDegToRad, passport.AnglesRad(p0.label),
                             {n, p0.settle_s, p0.dwell_s})
          .Total_mA2()
          .cwiseSqrt();
}

}  // namespace

nlohmann::ordered_json StandTimeJson(const StandTimeSplit& t) {
  return {{"travel", t.travel_s},      {"spin_up", t.spin_up_s},   {"settle", t.settle_s},
          {"dwell", t.dwell_s},        {"operator", t.operator_s}, {"index_steps", t.index_steps},
          {"base_turns", t.base_turns}};
}

PlanReport MakePlanReport(const std::string& path, const TestPlan& plan,
                          const sim::GyroDescription& gyro, const StandPassport& passport,
                          const Site& site, const study::PlanDesignOptions& options,
                          const std::string& passport_source) {
  PlanReport r;
  r.path = path;
  r.plan = plan;
  // A kinematic passport gives the angles of this plan's positions, a free one must list them
  // unless the plan estimates them (PassportForFit; every caller: plan, plan optimize, Python).
  const StandPassport at =
      PassportForFit(passport, StandStopsOf(plan), options.estimate_passport, passport_source);
  if (options.estimate_passport && options.stand_model == StandModel::kKinematic) {
    KinematicPrediction(gyro, at, site, options, &r);
  } else {
    study::PlanPrediction p = study::PredictPlan(r.plan, gyro, at, site, options);
    r.prediction = std::move(p.result);
    r.row_sigma_mA = p.row_sigma_mA;
    if (r.prediction.passport_deg)
      for (const auto& [label, a] : *r.prediction.passport_deg)
        for (const ParameterInfo& info : kAngleTable) {
          r.stand_names.push_back(std::string(info.name) + "[" + label + "]");
          const std::optional<double> s = a[info.index].sigma;
          r.stand_sigma_rad.push_back(s ? std::optional<double>(*s * kDegToRad) : std::nullopt);
        }
  }
  r.time = PlanStandTime(r.plan);
  r.duration_s = r.time.Total_s();
  return r;
}

nlohmann::ordered_json PlanReportJson(const PlanReport& r) {
  nlohmann::ordered_json j;
  j["format"] = "dtg-plan-report/1";
  j["plan"] = r.plan.name;
  j["file"] = r.path;
  const nlohmann::ordered_json full = ToJson(r.prediction);
  for (const GyroCalibration& g : r.prediction.gyros) {
    for (const ParameterInfo& info : kGyroParameterTable) {
      const Estimate* e = g.parameters.Find(info);
      if (e && e->fitted) j["parameters"][info.name] = SigmaJson(*e, info.unit);
    }
    for (const auto& [start, w0] : g.drift_deg_h)
      for (const ParameterInfo& info : kStartDriftTable)
        j["drift"][start][info.name] = SigmaJson(w0[info.index], info.unit);
  }
  if (r.prediction.passport_deg)
    for (const auto& [label, a] : *r.prediction.passport_deg) {
      for (const ParameterInfo& info : kAngleTable)
        j["passport"][label][std::string(info.name) + "_deg"] = SigmaJson(a[info.index], info.unit);
    }
  if (!r.stand_names.empty()) {
    j["stand_model"] = StandModelName(r.stand_model);
    j["stand_parameter_count"] = r.stand_names.size();
    if (r.stand_model == StandModel::kKinematic)
      for (std::size_t i = 0; i < r.stand_names.size(); ++i)
        j["kinematic"][r.stand_names[i]]["sigma_arcsec"] =
            r.stand_sigma_rad[i] ? nlohmann::ordered_json(*r.stand_sigma_rad[i] * kRadToArcsec)
                                 : nlohmann::ordered_json(nullptr);
  }
  j["rank"] = r.prediction.rank;
  j["parameter_count"] = r.prediction.parameter_count;
  j["unobservable"] = full["observability"]["unobservable"];
  j["duration_s"] = r.duration_s;
  j["time_split_s"] = StandTimeJson(r.time);
  j["noise"]["row_sigma_Jx_mA"] = r.row_sigma_mA(0);
  j["noise"]["row_sigma_Jy_mA"] = r.row_sigma_mA(1);
  j["positions"] = r.plan.PositionCount();
  j["starts"] = r.plan.starts.size();
  return j;
}

}  // namespace dtg::app
