#include "dtg/plan_optimize/optimize.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "dtg/error.h"
#include "dtg/parameters.h"
#include "dtg/request_checks.h"
#include "dtg/text_number.h"

namespace dtg::plan_opt {

namespace {

// The index of `name` among the model's gyro parameters (OptimizeRequest::Validate checked it).
int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  assert(it != names.end());
  return static_cast<int>(it - names.begin());
}

// Every name of `values` is a gyro parameter of the search (`names`), every value in `range`
// (in the parameter's unit for a target).
void CheckNamedValues(const std::map<std::string, double>& values, const std::string& field,
                      const Range& range, bool in_unit, const std::vector<std::string>& names,
                      bool fit_wh) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : " ") + n;
  for (const auto& [name, v] : values) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      ThrowBadField("request." + field,
                    RequestField(field) + ": '" + name +
                        "' is not a gyro parameter of this search (" + list +
                        (fit_wh ? "" : "; wh needs " + RequestField("fit_wh", "true")) + ")",
                    {field, name, list, "", {}});
    const std::string unit = in_unit ? FindGyroParameter(name)->unit : "";
    if (!range.Contains(v))
      ThrowBadField("request." + field,
                    RequestField(field) + " " + name + "=" + ValueText(v) + " is outside " +
                        range.Text() + (unit.empty() ? "" : " " + unit),
                    {field, name + "=" + ValueText(v), range.Text(), unit, {}});
  }
}

PlanScore ScoreOf(const InformationModel& model, const TestPlan& plan, const Problem& p,
                  const StandTiming& timing) {
  PlanScore s;
  s.time = PlanStandTime(plan, timing);
  const std::optional<Evaluation> e = model.EvaluatePlan(plan, true);
  if (!e) {  // the reference without tilted positions, with --fit-wh: wh undetermined
    s.criterion = s.worst_scaled_sigma = std::numeric_limits<double>::infinity();
    return s;
  }
  s.evaluation = *e;
  s.criterion = CriterionValue(p.criterion, e->cov, p.factor);
  s.worst_scaled_sigma = WorstScaledSigma(e->cov, p.factor);
  s.drift = DriftOf(*e, model.gyro().parameters.K(),
                    model.gyro().noise.drift_random_walk_deg_h_per_rth, p.factor);
  return s;
}

}  // namespace

StandPassport SearchPassport(const StandPassport& passport, const StandSpace& space,
                             const std::string& source) {
  if (!passport.kinematic) return passport;
  std::vector<StandStop> stops;
  for (const int xi : space.xi)
    for (const int z : space.z) stops.push_back(GridStop(xi, z));
  return PassportAtPositions(passport, stops, source);
}

void OptimizeRequest::Validate() const {
  information.Validate();
  space.Validate();
  rules.Validate();
  search.Validate();
  if (budget_s) CheckInRange("request.budget_s", "budget_s", *budget_s, kBudgetRange_s, "s");
  const std::vector<std::string> names = GyroParameterNames(information.fit_wh);
  CheckNamedValues(target_sigma, "target_sigma", kTargetSigmaRange, true, names,
                   information.fit_wh);
  CheckNamedValues(weight, "weight", kWeightRange, false, names, information.fit_wh);
  CheckInRange("request.enumeration_limit", "enumeration_limit",
               static_cast<double>(enumeration_limit), kCountRange, "");
  if (name.empty())
    ThrowBadField("request.name", RequestField("name") + " is empty: the plan made needs a name",
                  {"name", "", "", "", {}});
}

OptimizeOutcome OptimizePlan(const OptimizeRequest& rq) {
  rq.Validate();
  // The model knows the allowed azimuths first, then any other azimuth of the reference plan.
  StandSpace model_space = rq.space;
  for (const PlannedStart& s : rq.reference.starts)
    if (std::none_of(model_space.azimuths_deg.begin(), model_space.azimuths_deg.end(),
                     [&](double a) { return std::abs(a - s.base_azimuth_deg) < 1e-9; }))
      model_space.azimuths_deg.push_back(s.base_azimuth_deg);
  const StandPassport passport = SearchPassport(rq.passport, model_space, rq.passport_source);
  const InformationModel model(rq.gyro, passport, rq.site, model_space, rq.rules, rq.information);
  OptimizeOutcome out;
  out.names = model.GyroParameterNames();
  const int ng = model.GyroCount();

  Problem p;
  p.model = &model;
  p.space = rq.space;
  p.rules = rq.rules;
  p.timing = rq.timing;
  p.criterion = rq.criterion;
  // Scaling: targets, a specification's tolerances, or the reference plan's sigmas.
  Eigen::VectorXd scale = Eigen::VectorXd::Zero(ng);
  const bool min_time = !rq.target_sigma.empty();
  if (min_time) {
    p.criterion = Criterion::kMinimax;
    for (const auto& [name, v] : rq.target_sigma) scale(IndexOf(out.names, name)) = v;
  } else if (!rq.scale.empty()) {
    for (const auto& [name, v] : rq.scale) {
      const auto it = std::find(out.names.begin(), out.names.end(), name);
      if (it == out.names.end()) continue;  // w0 or wh without --fit-wh: not a search target
      if (v > 0) scale(static_cast<int>(it - out.names.begin())) = v;
    }
  } else {
    // The reference's own sigmas. Its plan cannot see wh (no tilted positions, the seed's):
    // then the others come from the model without wh, and wh is scaled like wgx, the g-drift of
    // the same axis (a sigma of wh moves the rate by at most as much per g^2 as wgx per g).
    std::optional<Evaluation> e = model.EvaluatePlan(rq.reference);
    if (!e && rq.information.fit_wh) {
      InformationOptions without_wh = rq.information;
      without_wh.fit_wh = false;
      const InformationModel seed_model(rq.gyro, passport, rq.site, model_space, rq.rules,
                                        without_wh);
      e = seed_model.EvaluatePlan(rq.reference);
      if (e) {
        const int wh = IndexOf(out.names, "wh");
        const int wgx = IndexOf(out.names, "wgx");
        for (int k = 0, j = 0; k < ng; ++k)
          if (k != wh) scale(k) = std::sqrt(e->cov(j, j)), ++j;
        scale(wh) = scale(wgx);
      }
    } else if (e) {
      for (int k = 0; k < ng; ++k) scale(k) = std::sqrt(e->cov(k, k));
    }
    if (!e)
      ThrowUnanswerable("optimize.reference",
                        "the reference plan '" + rq.reference.name +
                            "' cannot determine every gyro parameter, so it cannot scale them: "
                            "give a specification's tolerances (" +
                            RequestField("scale") + "), " + RequestField("target_sigma") +
                            " or another " + RequestField("reference"),
                        Reason::kUnobservable, {},
                        {{"scale", ""}, {"target_sigma", ""}, {"reference", ""}});
  }
  out.factor = Eigen::VectorXd::Zero(ng);
  for (int k = 0; k < ng; ++k)
    if (scale(k) > 0) out.factor(k) = 1.0 / scale(k);
  for (const auto& [name, w] : rq.weight) out.factor(IndexOf(out.names, name)) *= w;
  if (!(out.factor.maxCoeff() > 0))
    ThrowBadField(
        "request.weight",
        "no gyro parameter is scored (every " + RequestField("weight") + " or tolerance is 0)",
        {"weight", "", "", "", {}});
  p.factor = out.factor;

  const StandTimeSplit reference_time = PlanStandTime(rq.reference, rq.timing);
  // Whole dwell units that an int counts.
  const double unit_s = rq.rules.dwell_unit_s;
  const double longest_s = rq.budget_s.value_or(std::max(reference_time.Total_s(), 24.0 * 3600.0));
  if (longest_s / unit_s > kMaxDwellUnits)
    ThrowBadField("request.dwell_step_s",
                  RequestField("dwell_step_s") + "=" + ValueText(unit_s) +
                      " s is too fine for a stand time of " + ValueText(longest_s) +
                      " s (more than " + ValueText(kMaxDwellUnits) + " dwell steps)",
                  {"dwell_step_s", ValueText(unit_s), "", "s", {{"max_stand_time_h", ""}}});
  if (min_time) {
    const double hi = rq.budget_s.value_or(24.0 * 3600.0);
    out.search = MinimumTimeSearch(p, rq.search, 1.0, std::min(reference_time.Total_s(), hi), hi,
                                   &out.budget_s);
    p.budget_s = out.budget_s;
  } else {
    p.budget_s = out.budget_s = rq.budget_s.value_or(reference_time.Total_s());
    SearchOptions canonical = rq.search;
    canonical.canonical = true;
    if (EnumerationSize(p, canonical, rq.enumeration_limit) <= rq.enumeration_limit)
      out.search = Enumerate(p, canonical);
    else
      out.search = ExchangeSearch(p, rq.search);
  }
  if (!std::isfinite(out.search.value))
    ThrowUnanswerable("optimize.infeasible",
                      "no plan the stand can run within " + FormatDouble(p.budget_s) +
                          " s determines every gyro parameter",
                      Reason::kUnobservable);
  out.design = out.search.design;
  out.drift_before_order = DesignDrift(p, out.design);
  if (rq.order_against_drift) OrderAgainstDrift(p, out.design);
  out.plan = ToTestPlan(out.design, rq.space, rq.rules, rq.name);
  out.optimized = ScoreOf(model, out.plan, p, rq.timing);
  out.reference = ScoreOf(model, rq.reference, p, rq.timing);
  return out;
}

}  // namespace dtg::plan_opt
