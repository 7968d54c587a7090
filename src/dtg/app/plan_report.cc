#include "dtg/app/plan_report.h"

#include "dtg/hw/sequencer/stand_time.h"
#include "dtg/parameters.h"

namespace dtg::app {

namespace {

nlohmann::ordered_json SigmaJson(const Estimate& e, const char* unit) {
  nlohmann::ordered_json j;
  j["sigma"] = e.sigma ? nlohmann::ordered_json(*e.sigma) : nlohmann::ordered_json(nullptr);
  if (unit) j["unit"] = unit;
  return j;
}

}  // namespace

nlohmann::ordered_json StandTimeJson(const hw::StandTimeSplit& t) {
  return {{"travel", t.travel_s},      {"spin_up", t.spin_up_s},   {"settle", t.settle_s},
          {"dwell", t.dwell_s},        {"operator", t.operator_s}, {"index_steps", t.index_steps},
          {"base_turns", t.base_turns}};
}

PlanReport MakePlanReport(const std::string& path, const TestPlan& plan,
                          const sim::GyroDescription& gyro, const StandPassport& passport,
                          const Site& site, const study::PlanDesignOptions& options) {
  PlanReport r;
  r.path = path;
  r.plan = plan;
  // A kinematic passport gives the angles of this plan's positions, a free one must list them
  // (every caller: plan, plan optimize, Python).
  const StandPassport at = PassportAtPositions(passport, StandStopsOf(plan), "passport");
  study::PlanPrediction p = study::PredictPlan(r.plan, gyro, at, site, options);
  r.prediction = std::move(p.result);
  r.row_sigma_mA = p.row_sigma_mA;
  r.time = hw::PlanStandTime(r.plan);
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
      const auto it = g.parameters.find(info.name);
      if (it != g.parameters.end() && it->second.fitted)
        j["parameters"][info.name] = SigmaJson(it->second, info.unit);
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
