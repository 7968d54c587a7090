#include "dtg/app/plan_evaluate.h"

#include <algorithm>

#include "dtg/app/output_paths.h"
#include "dtg/app/shipped_data.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/request_checks.h"
#include "dtg/study/plan_design.h"

namespace dtg::app {

namespace {

study::PlanDesignOptions DesignOptions(const PlanRequest& r) {
  study::PlanDesignOptions o;
  o.estimate_passport = r.estimate_passport;
  o.stand_model = r.stand_model == "kinematic" ? StandModel::kKinematic : StandModel::kFree;
  o.fit_wh = r.fit_wh;
  o.sigma_current_mA = r.sigma_current_mA;
  o.level_prior_arcsec = r.level_prior_arcsec;
  return o;
}

// A plan report's JSON with the Allan dwell recommendation beside the plan's dwells.
nlohmann::ordered_json ReportJson(const PlanReport& r,
                                  const std::optional<allan::DwellRecommendation>& dwell) {
  nlohmann::ordered_json j = PlanReportJson(r);
  if (dwell) {
    const auto [lo, hi] = DwellRange_s(r.plan);
    j["dwell"] = {{"plan_min_s", lo},
                  {"plan_max_s", hi},
                  {"recommended_s", dwell->dwell_s},
                  {"bottom_reached", dwell->bottom_reached},
                  {"series", dwell->series}};
  }
  return j;
}

}  // namespace

std::pair<double, double> DwellRange_s(const TestPlan& plan) {
  double lo = 0, hi = 0;
  bool first = true;
  for (const PlannedStart& s : plan.starts)
    for (const PlannedPosition& p : s.positions) {
      lo = first ? p.dwell_s : std::min(lo, p.dwell_s);
      hi = first ? p.dwell_s : std::max(hi, p.dwell_s);
      first = false;
    }
  return {lo, hi};
}

void PlanRequest::Validate() const {
  std::vector<NamedPath> inputs = {
      {"passport", passport}, {"gyro", gyro}, {"site", site.site_file}};
  for (const std::string& p : plans) inputs.push_back({"plans", p});
  inputs.push_back({"allan", allan});
  CheckOutputPaths(inputs, {{"json", json}});
  if (plans.empty() && plan_values.empty())
    ThrowBadField("request.plans", "give one or more test plans (" + RequestField("plans") + ")",
                  {"plans", "", "", "", {}});
  CheckExclusive("request.site", "lat_deg", !site.latitude_text.empty(), "site",
                 !site.site_file.empty() || site_value.has_value());
  CheckExclusive("request.allan", "allan", !allan.empty(), "allan_dwell", allan_dwell.has_value());
  CheckOneOf("request.stand_model", "stand_model", stand_model, {"free", "kinematic"});
  DesignOptions(*this).Validate();
}

PlanOutcome EvaluatePlans(const PlanRequest& r) {
  r.Validate();
  // The Allan file first: its dwell is what the plans are compared with.
  const std::optional<allan::DwellRecommendation> dwell =
      r.allan.empty() ? r.allan_dwell : allan::ReadAllanDwell(r.allan);
  const Site site = r.site_value ? *r.site_value : r.site.Resolve();
  StandPassport passport;
  std::string source = r.passport_source;
  if (r.passport_value) {
    passport = *r.passport_value;
  } else if (!r.passport.empty()) {
    passport = ReadStandFile(r.passport);
    source = r.passport;
  }
  // Default: the shipped Table 2 gyro, else its built-in copy (LoadSimGyro of "").
  const sim::GyroDescription gyro =
      r.gyro_value
          ? *r.gyro_value
          : hw::LoadSimGyro(r.gyro.empty() ? FindShippedData("gyros/table2.yaml") : r.gyro);
  const study::PlanDesignOptions options = DesignOptions(r);
  PlanOutcome out;
  out.dwell = dwell;
  for (const std::string& path : r.plans)
    out.reports.push_back(
        MakePlanReport(path, ReadTestPlanYaml(path), gyro, passport, site, options, source));
  for (const TestPlan& plan : r.plan_values)
    out.reports.push_back(MakePlanReport("", plan, gyro, passport, site, options, source));
  if (out.reports.size() == 1) {
    out.json = ReportJson(out.reports.front(), out.dwell);
  } else {
    out.json = nlohmann::ordered_json::array();
    for (const PlanReport& report : out.reports) out.json.push_back(ReportJson(report, out.dwell));
  }
  if (!r.json.empty()) WriteFileAtomically(r.json, out.json.dump(2) + "\n");
  return out;
}

}  // namespace dtg::app
