// `dtgcal plan optimize` as a library call (issue 15): the request (stand space, visit rules,
// budget or target sigmas, criterion and scaling, information options), the search (exchange,
// or enumeration where the space is small), the order against drift, and the outcome beside the
// reference (seed) plan, all from the closed-form information of information.h.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "dtg/plan_optimize/drift.h"
#include "dtg/plan_optimize/order.h"
#include "dtg/plan_optimize/search.h"

namespace dtg::plan_opt {

// The stand-time budget, s ((0, 1e6]: ~11 days, the longest dwell a plan may give one position),
// at most this many dwell units within it, a target sigma (in its parameter's unit) and a weight.
inline constexpr Range kBudgetRange_s{0.0, 1e6, true, false};
inline constexpr double kMaxDwellUnits = 1e6;
inline constexpr Range kTargetSigmaRange{0.0, 1e6, true, false};
inline constexpr Range kWeightRange{0.0, 1e6};

struct OptimizeRequest {
  sim::GyroDescription gyro;
  // A free passport gives the angles (and, with sigmas, priors) of the positions it lists; the
  // others are taken as ideal (no prior but the level prior). A kinematic one predicts every
  // reachable position, its sigmas as priors (SearchPassport).
  StandPassport passport;
  std::string passport_source;  // names the passport in messages
  Site site;
  InformationOptions information;
  StandSpace space;
  VisitRules rules;
  StandTiming timing;
  Criterion criterion = Criterion::kMinimax;
  // s_p per parameter (a gyro specification's tolerances); parameters it lacks, and those
  // without a positive s_p, are not scored. Empty: the reference plan's own sigmas, so that the
  // reference scores 1 on every parameter.
  std::map<std::string, double> scale;
  // w_p, default 1; 0 leaves the parameter out; kWeightRange.
  std::map<std::string, double> weight;
  std::optional<double> budget_s;  // default: the reference plan's stand time; kBudgetRange_s
  // Minimum-time mode: the shortest plan whose every listed sigma is at most its target
  // (kTargetSigmaRange; budget_s then bounds the search, default 24 h).
  std::map<std::string, double> target_sigma;
  TestPlan reference;
  SearchOptions search;
  long enumeration_limit = 20000;  // enumerate when the canonical space has at most this many
  bool order_against_drift = true;
  std::string name = "optimized";  // of the plan made; not empty

  // Every option and its parts' (information, space, rules, search); a weight or target naming
  // no gyro parameter of the search (GyroParameterNames). Throws dtg::Error (bad input,
  // request.<field>, in the field names of dtg/app/plan_optimize.h where they mean the same).
  void Validate() const;
};

struct PlanScore {
  Evaluation evaluation;  // with the gain; empty (criterion +inf) when the plan is singular
  StandTimeSplit time;
  double criterion = 0.0, worst_scaled_sigma = 0.0;
  DriftScore drift;
};

struct OptimizeOutcome {
  std::vector<std::string> names;  // gyro parameters, information order
  Eigen::VectorXd factor;          // w_p / s_p
  double budget_s = 0.0;
  SearchResult search;
  Design design;
  TestPlan plan;
  PlanScore optimized, reference;
  DriftScore drift_before_order;  // the search's own order
};

// The passport of every reachable position of the search: a kinematic passport's prediction
// (PassportAtPositions) at each grid stop, with its per-position sigmas; a free one as it is.
StandPassport SearchPassport(const StandPassport& passport, const StandSpace& space,
                             const std::string& source);

// Validates the request, then searches. Throws dtg::Error (bad input) for what Validate refuses,
// no parameter scored, a dwell step too fine for the budget; (unanswerable) when no plan within
// the budget determines every parameter or reaches the targets, or when the reference cannot
// scale the criterion.
OptimizeOutcome OptimizePlan(const OptimizeRequest& request);

}  // namespace dtg::plan_opt
