// The `plan optimize` workflow: the plan the stand can run that determines the gyro parameters
// best within a stand time, or reaches target sigmas in the least time (plan search,
// dtg/plan_optimize/optimize.h), with its dtg-plan-report/1 beside the reference plan's
// (plan_optimize_report.h), its dtg-test-plan/1 YAML and its time line. The CLI fills a
// PlanOptimizeRequest from its options, Python from its keyword arguments (the field names are
// the keywords); neither calls a workflow step itself.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dtg/app/plan_optimize_report.h"
#include "dtg/app/site_spec.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/plan_optimize/optimize.h"
#include "dtg/sim/gyro_description.h"

namespace dtg::app {

// The stand-time budget in hours: plan search's kBudgetRange_s.
inline constexpr Range kMaxStandTimeRange_h{plan_opt::kBudgetRange_s.lo / 3600.0,
                                            plan_opt::kBudgetRange_s.hi / 3600.0, true, false};
// The operator's time for one base turn, s (0: the simulator's).
inline constexpr Range kBaseTurnRange_s{0.0, 86400.0};

struct PlanOptimizeRequest {
  // The site (fields lat_deg, height_m, site) or a site read already.
  SiteSpec site;
  std::optional<Site> site_value;
  // The gyro and its noise: a description file or a value; neither: the shipped
  // gyros/table2.yaml, else its built-in copy.
  std::string gyro;
  std::optional<sim::GyroDescription> gyro_value;
  // The passport (a file, or a value with the name messages use); neither: the ideal stand. A
  // free passport's unlisted positions count as ideal; a kinematic one predicts every reachable
  // position.
  std::string passport;
  std::optional<StandPassport> passport_value;
  std::string passport_source = "passport";
  // The plan to beat and the default budget: a file or a value; neither: the shipped
  // plans/eight-position.yaml (else its built-in copy).
  std::string reference;
  std::optional<TestPlan> reference_value;
  // The budget, h (kMaxStandTimeRange_h; default: the reference's stand time); with targets the
  // longest plan searched (default 24 h).
  std::optional<double> max_stand_time_h;
  // NAME -> sigma in the parameter's unit: the shortest plan reaching every target (minimax).
  std::map<std::string, double> target_sigma;
  std::string criterion = "minimax";  // A | D | minimax
  // Each sigma scaled by a tolerance (parameters without one are not scored): a gyro
  // specification (dtg-gyro-spec/1, gyro_spec.h; OptimizePlan reads its tolerances) or
  // NAME -> tolerance; neither: the reference plan's own sigmas.
  std::string spec;
  std::map<std::string, double> scale;
  std::map<std::string, double> weight;  // NAME -> W multiplying its scaled sigma (0: unscored)
  bool fit_wh = false;
  bool estimate_passport = false;
  std::string stand_model = "free";  // free | kinematic (needs estimate_passport)
  std::optional<double> level_prior_arcsec;
  std::optional<double> sigma_current_mA;
  // The search space: base azimuths, frame stops (theta, multiples of 45 within +-135) and
  // platform stops (phi, multiples of 45), deg; theta and phi empty: every stop.
  std::vector<double> azimuths_deg = {0.0};
  std::vector<double> theta_deg, phi_deg;
  // Visit rules and timing, s and Hz (each within a plan's limits, dtg/plan.h).
  double settle_s = 30.0;
  double dwell_step_s = 10.0;
  double min_dwell_s = 30.0;
  double sample_rate_hz = 100.0;
  double base_turn_s = 0.0;  // kBaseTurnRange_s
  // The search (plan_opt::SearchOptions' ranges).
  int max_starts = 6;
  int max_positions_per_start = 8;
  int restarts = 40;
  std::uint64_t seed = 1;
  bool drift_order = true;  // order the starts' visits against drift
  std::string name = "optimized";
  // Write the plan (dtg-test-plan/1 YAML), the report (dtg-plan-report/1 JSON) and the time line
  // (SVG) here; empty: not written.
  std::string out, json, svg;
  // Called after each restart of the search (done, of, best criterion so far), one call at a
  // time, from the thread that finished it.
  std::function<void(int done, int of, double best)> progress;

  // Every field and their combinations (plan search's own Validate included); throws dtg::Error
  // (bad input, request.<field>). OptimizePlan calls it first.
  void Validate() const;
};

struct PlanOptimizeOutcome {
  plan_opt::OptimizeRequest search;  // what was searched, its inputs read
  plan_opt::OptimizeOutcome result;
  PlanOptimizeReport report;  // report.json: the dtg-plan-report/1 document
  std::string yaml;           // the plan, dtg-test-plan/1
  std::string svg;            // its time line
};

// Throws dtg::Error: bad input (the request, the files: `spec.*` for the specification, with
// file:line:column), unanswerable (plan search's: no plan
// within the budget, targets out of reach, a reference that cannot scale the criterion). Writes
// the outputs only after everything is formatted.
PlanOptimizeOutcome OptimizePlan(const PlanOptimizeRequest& request);

}  // namespace dtg::app
