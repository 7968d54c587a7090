// dtgcal plan PLAN.yaml [PLAN2.yaml ...] --lat DEG [--passport S.json] [--gyro G.yaml]
//   [--sigma-current-mA S] [--estimate-passport] [--level-prior-arcsec A] [--fit-wh] [--json OUT]
//   [--allan A.json]
// Predicted 1-sigma (Cramér–Rao bound) of every joint-model parameter, rank, unobservable
// directions and stand time, for one plan or several side by side.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/allan/dwell_recommendation.h"
#include "dtg/app/plan_evaluate.h"
#include "dtg/error.h"
#include "fit_options.h"
#include "plan_optimize_command.h"

namespace dtg::cli {

namespace {

using app::PlanReport;

struct PlanOptions {
  app::PlanRequest request;
  SiteOptions site;  // bound to request.site on run
  // Not given: unset (CLI11 binds plain numbers; the request keeps "not given" apart).
  double sigma_current_mA = FitOptions::kNotGiven, level_prior_arcsec = FitOptions::kNotGiven;
};

std::optional<double> Given(double v) {
  return v == FitOptions::kNotGiven ? std::nullopt : std::optional<double>(v);
}

std::string Cell(const Estimate& e) {
  return e.sigma ? fmt::format("{:>14.6g}", *e.sigma) : fmt::format("{:>14}", "unobservable");
}

// Table: one column per plan.
std::string PlanTable(const app::PlanRequest& request, const app::PlanOutcome& outcome) {
  const std::vector<PlanReport>& reports = outcome.reports;
  const std::optional<allan::DwellRecommendation>& dwell = outcome.dwell;
  std::string out = fmt::format("{:<18}", "predicted 1-sigma");
  for (const PlanReport& r : reports) out += fmt::format(" {:>14}", r.plan.name.substr(0, 14));
  out += "  unit\n";
  for (const ParameterInfo& info : kGyroParameterTable) {
    const char* name = info.name;
    const auto& p0 = reports.front().prediction.gyros.front().parameters;
    if (!p0.contains(name) || !p0.at(name).fitted) continue;
    out += fmt::format("{:<18}", name);
    for (const PlanReport& r : reports)
      out += " " + Cell(r.prediction.gyros.front().parameters.at(name));
    out += fmt::format("  {}\n", info.unit);
  }
  auto line = [&](const char* what, auto value) {
    out += fmt::format("{:<18}", what);
    for (const PlanReport& r : reports) out += fmt::format(" {:>14}", value(r));
    out += "\n";
  };
  line("positions", [](const PlanReport& r) { return std::to_string(r.plan.PositionCount()); });
  line("starts", [](const PlanReport& r) { return std::to_string(r.plan.starts.size()); });
  if (request.estimate_passport)
    line("stand params", [](const PlanReport& r) { return std::to_string(r.stand_names.size()); });
  line("rank", [](const PlanReport& r) {
    return fmt::format("{}/{}", r.prediction.rank, r.prediction.parameter_count);
  });
  line("unobservable",
       [](const PlanReport& r) { return std::to_string(r.prediction.unobservable.size()); });
  line("stand time (h)",
       [](const PlanReport& r) { return fmt::format("{:.2f}", r.duration_s / 3600); });
  if (dwell) {
    line("dwell (s)", [](const PlanReport& r) {
      const auto [lo, hi] = app::DwellRange_s(r.plan);
      return lo == hi ? fmt::format("{:g}", lo) : fmt::format("{:g}-{:g}", lo, hi);
    });
    if (dwell->bottom_reached)
      out += fmt::format(
          "Allan ({}): the curves bottom out at tau = {:g} s ({}): recommended dwell {:g} s per "
          "position (longer averaging no longer lowers the noise of a mean)\n",
          request.allan, dwell->dwell_s, dwell->series, dwell->dwell_s);
    else
      out += fmt::format(
          "Allan ({}): no curve bottoms out within its data (longest tau {:g} s, {}): the "
          "recommended dwell is at least {:g} s per position\n",
          request.allan, dwell->dwell_s, dwell->series, dwell->dwell_s);
  }
  for (const PlanReport& r : reports)
    for (const UnobservableDirection& d : r.prediction.unobservable) {
      // The joint fit lists weak directions too (null below its default 1e-8); the kinematic
      // bound, from the information matrix, lists its null space only.
      const bool null = r.stand_model == StandModel::kKinematic || d.relative_singular_value < 1e-8;
      out += fmt::format("{}: {} direction mixes", r.plan.name, null ? "unobservable" : "weak");
      for (const std::string& p : d.parameters) out += " " + p;
      out += "\n";
    }
  return out;
}

int RunPlan(PlanOptions o) {
  app::PlanRequest& r = o.request;
  r.site = o.site;
  r.sigma_current_mA = Given(o.sigma_current_mA);
  r.level_prior_arcsec = Given(o.level_prior_arcsec);
  const app::PlanOutcome out = app::EvaluatePlans(r);
  TextOut() << PlanTable(r, out);
  return 0;
}

void RegisterPlan(CLI::App& app, Action* action) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Predict what test plans can determine: the Cramér–Rao 1-sigma of every joint-model "
      "parameter (K* deg/h/mA, wg*/wkv* deg/h/g, w0 deg/h, angles deg), the rank, the "
      "unobservable directions and the stand time; several plans side by side");
  app::PlanRequest& r = o->request;
  sub->add_option("plans", r.plans, "test plans (YAML, dtg-test-plan/1)");
  o->site.Register(sub);
  sub->add_option("--passport", r.passport,
                  "stand passport JSON: nominal angles (deg) and, with sigmas, priors");
  sub->add_option(
      "--gyro", r.gyro,
      "gyro description (YAML, dtg-gyro/1) with its noise; default data/gyros/table2.yaml");
  sub->add_option("--sigma-current-mA", o->sigma_current_mA,
                  "white noise of one current sample, mA (1-sigma, per axis); then the only noise "
                  "(no ADC, drift walk or lock error): each position mean has S/sqrt(dwell_s x "
                  "sample_rate_hz)");
  sub->add_flag("--estimate-passport", r.estimate_passport,
                "the stand's angles are parameters too (passport sigmas are priors)");
  sub->add_option("--level-prior-arcsec", o->level_prior_arcsec,
                  "inclinometer prior on alpha and beta of every position, arcsec (1-sigma)");
  sub->add_option("--stand-model", r.stand_model,
                  "with --estimate-passport, what is estimated: free (default; alpha, beta, gamma "
                  "per position label, the joint fit's bound) or kinematic (the stand's error "
                  "sources, the minimal set of the stops the plan visits, docs/physics.md 9a; "
                  "the closed-form bound, the level prior on the angles they predict)");
  sub->add_flag("--fit-wh", r.fit_wh, "include the anisoelastic term wh (deg/h/g^2)");
  sub->add_option("--json", r.json, "write dtg-plan-report/1 JSON (an array for several plans)");
  sub->add_option("--allan", r.allan,
                  "dtg-allan/1 analysis of a session (dtgcal allan --json): print the dwell where "
                  "its curves bottom out (s) beside the plan's dwell");
  RegisterPlanOptimize(sub, action);
  sub->callback([o, action, sub] {
    if (sub->got_subcommand("optimize")) return;  // its own callback set the action
    *action = [o] {
      if (o->request.plans.empty())
        ThrowBadInput("cli.usage", "plan: give one or more test plans (or 'plan optimize')");
      return RunPlan(*o);
    };
  });
}

const CommandRegistration kRegistration("plan", &RegisterPlan);

}  // namespace
}  // namespace dtg::cli
