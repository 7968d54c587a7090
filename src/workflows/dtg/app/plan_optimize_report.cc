#include "dtg/app/plan_optimize_report.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "dtg/parameters.h"
#include "dtg/plan_writer.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {

nlohmann::ordered_json DriftJson(const plan_opt::DriftScore& d,
                                 const std::vector<std::string>& names) {
  nlohmann::ordered_json j;
  j["linear_worst_scaled_bias_per_deg_h_per_h"] = d.linear;
  j["walk_worst_scaled_sigma"] = d.walk;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const int i = static_cast<int>(k);
    if (d.linear_bias.rows() > i)
      j["linear_bias_per_deg_h_per_h"][names[k]] = {d.linear_bias(i, 0), d.linear_bias(i, 1)};
    if (d.walk_sigma.size() > i) j["walk_sigma"][names[k]] = d.walk_sigma(i);
  }
  return j;
}

}  // namespace

nlohmann::ordered_json InformationPerStandHour(const PlanReport& r) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  const double hours = r.duration_s / kSecondsPerHour;
  for (const GyroCalibration& g : r.prediction.gyros)
    for (const ParameterInfo& info : kGyroParameterTable) {
      const Estimate* e = g.parameters.Find(info);
      if (e && e->fitted && e->sigma && hours > 0)
        j[info.name] = 1.0 / (*e->sigma * *e->sigma * hours);
    }
  return j;
}

PlanOptimizeReport MakePlanOptimizeReport(const plan_opt::OptimizeRequest& rq,
                                          const plan_opt::OptimizeOutcome& out,
                                          const std::string& plan_path,
                                          const std::string& reference_path) {
  study::PlanDesignOptions po;
  po.estimate_passport = rq.information.estimate_passport;
  po.stand_model = rq.information.stand_model;
  po.fit_wh = rq.information.fit_wh;
  po.sigma_current_mA = rq.information.sigma_current_mA;
  po.level_prior_arcsec = rq.information.level_prior_arcsec;
  PlanOptimizeReport r;
  r.optimized = MakePlanReport(plan_path, out.plan, rq.gyro, rq.passport, rq.site, po);
  r.reference = MakePlanReport(reference_path, rq.reference, rq.gyro, rq.passport, rq.site, po);
  // The stand time of the rig the search used (MakePlanReport: the default rig's).
  r.optimized.time = PlanStandTime(out.plan, rq.timing);
  r.optimized.duration_s = r.optimized.time.Total_s();
  r.reference.time = PlanStandTime(rq.reference, rq.timing);
  r.reference.duration_s = r.reference.time.Total_s();

  // Worst scaled sigma of a plan-design report under the search's scaling.
  auto worst = [&](const PlanReport& p) {
    double w = 0;
    const auto& params = p.prediction.gyros.front().parameters;
    for (std::size_t k = 0; k < out.names.size(); ++k) {
      const double f = out.factor(static_cast<int>(k));
      if (!(f > 0)) continue;
      const Estimate* e = params.Find(out.names[k]);
      if (!e || !e->sigma) continue;  // listed as undetermined
      w = std::max(w, f * *e->sigma);
    }
    return w;
  };
  auto with_extras = [&](const PlanReport& p) {
    nlohmann::ordered_json j = PlanReportJson(p);
    j["information_per_stand_hour"] = InformationPerStandHour(p);
    j["worst_scaled_sigma"] = worst(p);
    nlohmann::ordered_json undetermined = nlohmann::ordered_json::array();
    for (const std::string& name : out.names) {
      const auto& params = p.prediction.gyros.front().parameters;
      const Estimate* e = params.Find(name);
      if (!e || !e->sigma) undetermined.push_back(name);
    }
    j["undetermined"] = undetermined;
    nlohmann::ordered_json starts = nlohmann::ordered_json::array();
    for (const PlannedStart& s : p.plan.starts) {
      nlohmann::ordered_json sj;
      sj["id"] = s.id;
      sj["base_azimuth_deg"] = s.base_azimuth_deg;
      for (const PlannedPosition& pos : s.positions)
        sj["positions"].push_back({{"label", pos.label},
                                   {"theta_deg", pos.theta_deg},
                                   {"phi_deg", pos.phi_deg},
                                   {"dwell_s", pos.dwell_s},
                                   {"settle_s", pos.settle_s}});
      starts.push_back(sj);
    }
    j["plan_starts"] = starts;
    return j;
  };
  nlohmann::ordered_json j = with_extras(r.optimized);
  nlohmann::ordered_json o;
  o["criterion"] = plan_opt::CriterionName(rq.target_sigma.empty() ? rq.criterion
                                                                   : plan_opt::Criterion::kMinimax);
  o["mode"] = rq.target_sigma.empty() ? "budget" : "target-sigma";
  o["budget_s"] = out.budget_s;
  o["method"] = out.search.method;
  o["evaluations"] = out.search.evaluations;
  o["restarts"] = rq.search.restarts;
  o["criterion_value"] = out.optimized.criterion;
  o["reference_criterion_value"] = out.reference.criterion;
  for (std::size_t k = 0; k < out.names.size(); ++k) {
    const int i = static_cast<int>(k);
    o["scale_factor"][out.names[k]] = out.factor(i);
    o["search_sigma"][out.names[k]] = std::sqrt(out.optimized.evaluation.cov(i, i));
    if (out.reference.evaluation.cov.rows() > i)
      o["reference_search_sigma"][out.names[k]] = std::sqrt(out.reference.evaluation.cov(i, i));
    else
      o["reference_search_sigma"][out.names[k]] = nullptr;
  }
  o["worst_scaled_sigma"] = worst(r.optimized);
  o["reference_worst_scaled_sigma"] = worst(r.reference);
  o["gain"] = 1.0 - worst(r.optimized) / worst(r.reference);
  o["drift_search_order"] = DriftJson(out.drift_before_order, out.names);
  o["drift"] = DriftJson(out.optimized.drift, out.names);
  if (out.reference.evaluation.cov.size() > 0)
    o["reference_drift"] = DriftJson(out.reference.drift, out.names);
  j["optimize"] = o;
  j["reference"] = with_extras(r.reference);
  r.json = j;
  return r;
}

std::string OptimizedPlanYaml(const plan_opt::OptimizeRequest& rq,
                              const plan_opt::OptimizeOutcome& out,
                              const PlanOptimizeReport& report) {
  const nlohmann::ordered_json& o = report.json["optimize"];
  return FormatTestPlanYaml(
      out.plan, "optimised by dtgcal plan optimize",
      fmt::format("dtgcal plan optimize: criterion {}, {} search, stand time {:.0f} s (budget "
                  "{:.0f} s)\nworst scaled sigma {:.4g} (reference '{}': {:.4g})",
                  o["criterion"].get<std::string>(), out.search.method,
                  out.optimized.time.Total_s(), out.budget_s, o["worst_scaled_sigma"].get<double>(),
                  rq.reference.name, o["reference_worst_scaled_sigma"].get<double>()));
}

}  // namespace dtg::app
