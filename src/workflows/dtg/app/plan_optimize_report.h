// What `dtgcal plan optimize` (and dtgcal.optimize_plan) writes beside the plan: the
// dtg-plan-report/1 of the optimised plan with, under `optimize`, the search (criterion, budget,
// method, evaluations, scaling), the drift scores before and after the order pass, and under
// `reference` the same report of the reference (seed) plan; each report's sigmas come from plan
// design (dtg/study/plan_design.h, the joint fit's covariance), independent of the search's own
// closed-form information, which is listed too (`optimize.search_sigma`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/app/plan_report.h"
#include "dtg/plan_optimize/optimize.h"

namespace dtg::app {

struct PlanOptimizeReport {
  PlanReport optimized, reference;
  nlohmann::ordered_json json;
};

PlanOptimizeReport MakePlanOptimizeReport(const plan_opt::OptimizeRequest& request,
                                          const plan_opt::OptimizeOutcome& outcome,
                                          const std::string& plan_path,
                                          const std::string& reference_path);

// The optimised plan as dtg-test-plan/1 YAML, its first lines saying how it was made.
std::string OptimizedPlanYaml(const plan_opt::OptimizeRequest& request,
                              const plan_opt::OptimizeOutcome& outcome,
                              const PlanOptimizeReport& report);

// Per parameter of `report`: 1 / (sigma^2 x stand hours), the information per stand-hour.
nlohmann::ordered_json InformationPerStandHour(const PlanReport& report);

}  // namespace dtg::app
