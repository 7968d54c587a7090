#include "dtg/app/plan_optimize.h"

#include <algorithm>
#include <cmath>

#include "dtg/app/gyro_spec.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/plan_source.h"
#include "dtg/app/shipped_data.h"
#include "dtg/error.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/output_set.h"
#include "dtg/plan_optimize/plan_svg.h"
#include "dtg/request_checks.h"

namespace dtg::app {

namespace {

// Stops given in deg as index steps of 45 deg (sorted, once each); the frame's are checked
// against its travel by StandSpace::Validate, the platform's taken modulo its 8 stops.
std::vector<int> GridIndices(const std::vector<double>& angles_deg, const char* field, bool frame) {
  std::vector<int> out;
  for (const double a : angles_deg) {
    CheckInRange("request." + std::string(field), field, a, kPlanAngleRange_deg, "deg");
    const double steps = a / 45.0;
    if (std::abs(steps - std::round(steps)) > 1e-9)
      ThrowBadField("request." + std::string(field),
                    RequestField(field) + " " + ValueText(a) +
                        " deg is not a stop of the stand (its Geneva drives stop every 45 deg)",
                    {field, ValueText(a), "multiples of 45", "deg", {}});
    const int k = static_cast<int>(std::lround(steps));
    out.push_back(frame ? k : ((k % 8) + 8) % 8);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The request in plan search's terms, without the inputs that are files (site, gyro, passport,
// reference). Call after the fields it divides by are checked.
plan_opt::OptimizeRequest SearchRequest(const PlanOptimizeRequest& r) {
  plan_opt::OptimizeRequest rq;
  rq.information.fit_wh = r.fit_wh;
  rq.information.estimate_passport = r.estimate_passport;
  rq.information.stand_model =
      r.stand_model == "kinematic" ? StandModel::kKinematic : StandModel::kFree;
  rq.information.level_prior_arcsec = r.level_prior_arcsec;
  rq.information.sigma_current_mA = r.sigma_current_mA;
  rq.criterion = plan_opt::ParseCriterion(r.criterion);
  rq.space = plan_opt::FullStandSpace(r.azimuths_deg);
  if (!r.theta_deg.empty()) rq.space.xi = GridIndices(r.theta_deg, "theta_deg", true);
  if (!r.phi_deg.empty()) rq.space.z = GridIndices(r.phi_deg, "phi_deg", false);
  rq.rules.settle_s = r.settle_s;
  rq.rules.dwell_unit_s = r.dwell_step_s;
  rq.rules.min_dwell_units =
      std::max(1, static_cast<int>(std::ceil(r.min_dwell_s / r.dwell_step_s - 1e-9)));
  rq.rules.sample_rate_hz = r.sample_rate_hz;
  rq.timing.base_turn_s = r.base_turn_s;
  rq.search.max_starts = r.max_starts;
  rq.search.max_visits_per_start = r.max_positions_per_start;
  rq.search.restarts = r.restarts;
  rq.search.seed = r.seed;
  rq.search.progress = r.progress;
  if (r.max_stand_time_h) rq.budget_s = *r.max_stand_time_h * 3600.0;
  rq.target_sigma = r.target_sigma;
  rq.weight = r.weight;
  rq.scale = r.scale;
  rq.order_against_drift = r.drift_order;
  rq.name = r.name;
  return rq;
}

}  // namespace

void PlanOptimizeRequest::Validate() const {
  CheckOutputPaths({{"gyro", gyro},
                    {"passport", passport},
                    {"site", site.site_file},
                    {"spec", spec},
                    {"reference", reference}},
                   {{"out", out}, {"json", json}, {"svg", svg}});
  CheckExclusive("request.site", "lat_deg", !site.latitude_text.empty(), "site",
                 !site.site_file.empty() || site_value.has_value());
  CheckExclusive("request.spec", "spec", !spec.empty(), "scale", !scale.empty());
  CheckOneOf("request.stand_model", "stand_model", stand_model, {"free", "kinematic"});
  if (max_stand_time_h)
    CheckInRange("request.max_stand_time_h", "max_stand_time_h", *max_stand_time_h,
                 kMaxStandTimeRange_h, "h");
  CheckInRange("request.dwell_step_s", "dwell_step_s", dwell_step_s, kPlanDwellRange_s, "s");
  CheckInRange("request.min_dwell_s", "min_dwell_s", min_dwell_s, kPlanDwellRange_s, "s");
  CheckInRange("request.base_turn_s", "base_turn_s", base_turn_s, kBaseTurnRange_s, "s");
  // The rest in plan search's own checks, whose fields are these where they mean the same.
  SearchRequest(*this).Validate();
}

PlanOptimizeOutcome OptimizePlan(const PlanOptimizeRequest& r) {
  r.Validate();
  PlanOptimizeOutcome out;
  plan_opt::OptimizeRequest& rq = out.search;
  rq = SearchRequest(r);
  // The specification first, as a bad one is the request's mistake, not the search's.
  if (!r.spec.empty())
    for (const auto& [name, limit] : ReadGyroSpecWithLimits(r.spec).limits)
      rq.scale[name] = limit.tolerance;
  rq.site = r.site_value ? *r.site_value : r.site.Resolve();
  if (r.passport_value) {
    rq.passport = *r.passport_value;
    rq.passport_source = r.passport_source;
  } else if (!r.passport.empty()) {
    rq.passport = ReadStandFile(r.passport);
    rq.passport_source = r.passport;
  }
  // Default: the shipped Table 2 gyro, else its built-in copy (LoadSimGyro of "").
  rq.gyro = r.gyro_value
                ? *r.gyro_value
                : hw::LoadSimGyro(r.gyro.empty() ? FindShippedData("gyros/table2.yaml") : r.gyro);
  std::string reference_path;
  if (r.reference_value)
    rq.reference = *r.reference_value;
  else
    rq.reference = ParseTestPlanYaml(LoadPlanText(r.reference, &reference_path), reference_path);

  out.result = plan_opt::OptimizePlan(rq);
  out.report = MakePlanOptimizeReport(rq, out.result, r.out, reference_path);
  // Everything is formatted before the first file is written.
  out.yaml = OptimizedPlanYaml(rq, out.result, out.report);
  out.svg = plan_opt::PlanTimelineSvg(out.result.plan, rq.timing);
  const std::string json = out.report.json.dump(2) + "\n";
  OutputSet files;  // renamed together: a failure or a signal leaves none of them
  if (!r.out.empty()) files.Add(r.out, out.yaml);
  if (!r.json.empty()) files.Add(r.json, json);
  if (!r.svg.empty()) files.Add(r.svg, out.svg);
  files.Commit();
  return out;
}

}  // namespace dtg::app
