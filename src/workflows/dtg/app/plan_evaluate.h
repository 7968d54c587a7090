// The `plan` workflow: what test plans can determine before the stand runs (plan design's
// Cramér–Rao 1-sigma of every parameter, rank, unobservable directions, stand time: one
// PlanReport per plan), optionally beside the dwell an Allan analysis recommends, and their
// dtg-plan-report/1 JSON. The CLI fills a PlanRequest from its options, Python from its keyword
// arguments (the field names are the keywords); neither calls a workflow step itself.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dtg/allan/dwell_recommendation.h"
#include "dtg/app/plan_report.h"
#include "dtg/app/site_spec.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"

namespace dtg::app {

struct PlanRequest {
  // The plans: files (dtg-test-plan/1) and plans read already (their reports name no file),
  // reported in that order.
  std::vector<std::string> plans;
  std::vector<TestPlan> plan_values;
  // The site (fields lat_deg, height_m, site) or a site read already.
  SiteSpec site;
  std::optional<Site> site_value;
  // The passport: a file (JSON, or a kinematic stand truth .yaml) or a value read already (with
  // the name messages use); neither: the ideal stand. Its sigmas are priors.
  std::string passport;
  std::optional<StandPassport> passport_value;
  std::string passport_source = "passport";
  // The gyro and its noise: a description file or a value; neither: the shipped
  // gyros/table2.yaml, else its built-in copy.
  std::string gyro;
  std::optional<sim::GyroDescription> gyro_value;
  // White noise of one current sample, mA, then the only noise (sim::kSigmaCurrentRange_mA).
  std::optional<double> sigma_current_mA;
  bool estimate_passport = false;            // the stand's angles are parameters too
  std::optional<double> level_prior_arcsec;  // kAnglePriorRange_arcsec
  std::string stand_model = "free";          // free | kinematic (needs estimate_passport)
  bool fit_wh = false;
  // The dwell recommendation of a session's Allan analysis goes beside the plans' dwells: a
  // dtg-allan/1 file (`dtgcal allan --json`; EvaluatePlans reads its `dwell`) or a
  // recommendation read already; neither: no recommendation.
  std::string allan;
  std::optional<allan::DwellRecommendation> allan_dwell;
  // Write the dtg-plan-report/1 JSON here (an array for several plans); empty: not written.
  std::string json;

  // Every field and their combinations; throws dtg::Error (bad input, request.<field>) naming
  // the field. EvaluatePlans calls it first.
  void Validate() const;
};

struct PlanOutcome {
  std::vector<PlanReport> reports;
  std::optional<allan::DwellRecommendation> dwell;  // allan's, or allan_dwell
  // dtg-plan-report/1: one plan's object, or an array for several, each with `dwell` when
  // allan or allan_dwell was given.
  nlohmann::ordered_json json;
};

// Throws dtg::Error: bad input (the request, the files: `allan.*` for the Allan file, naming it,
// a passport lacking a position of a plan whose angles are not estimated).
PlanOutcome EvaluatePlans(const PlanRequest& request);

// The shortest and longest dwell of the plan's positions, s.
std::pair<double, double> DwellRange_s(const TestPlan& plan);

}  // namespace dtg::app
