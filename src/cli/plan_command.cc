// dtgcal plan PLAN.yaml [PLAN2.yaml ...] --lat DEG [--passport S.json] [--gyro G.yaml]
//   [--sigma-current-mA S] [--estimate-passport] [--level-prior-arcsec A] [--fit-wh] [--json OUT]
//   [--allan A.json]
// Predicted 1-sigma (Cramér–Rao bound) of every joint-model parameter, rank, unobservable
// directions and stand time, for one plan or several side by side.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "dtg/allan/dwell_recommendation.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/plan_report.h"
#include "dtg/app/shipped_data.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/study/plan_design.h"
#include "plan_optimize_command.h"

namespace dtg::cli {

namespace {

using app::PlanReport;

struct PlanOptions {
  std::vector<std::string> plans;
  SiteOptions site;
  std::string passport, gyro, json_out, allan, stand_model = "free";
  double sigma_current_mA = -1, level_prior_arcsec = -1;
  bool estimate_passport = false, fit_wh = false;
};

// The shortest and longest dwell of the plan's positions, s.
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

// The plan report's JSON with the --allan dwell recommendation beside the plan's dwells.
nlohmann::ordered_json ReportJson(const PlanReport& r,
                                  const std::optional<allan::DwellRecommendation>& dwell) {
  nlohmann::ordered_json j = app::PlanReportJson(r);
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

std::string Cell(const Estimate& e) {
  return e.sigma ? fmt::format("{:>14.6g}", *e.sigma) : fmt::format("{:>14}", "unobservable");
}

int RunPlan(const PlanOptions& o) {
  std::vector<app::NamedPath> inputs = {
      {"--passport", o.passport}, {"--gyro", o.gyro}, {"--site", o.site.site_file}};
  for (const std::string& p : o.plans) inputs.push_back({"plan", p});
  inputs.push_back({"--allan", o.allan});
  app::CheckOutputPaths(inputs, {{"--json", o.json_out}});
  const Site site = o.site.Resolve();
  const StandPassport passport = o.passport.empty() ? StandPassport{} : ReadStandFile(o.passport);
  // Default: the shipped Table 2 gyro, else its built-in copy (LoadSimGyro of "").
  const sim::GyroDescription gyro =
      hw::LoadSimGyro(o.gyro.empty() ? app::FindShippedData("gyros/table2.yaml") : o.gyro);
  study::PlanDesignOptions po;
  po.estimate_passport = o.estimate_passport;
  po.stand_model = ParseStandModel(o.stand_model, "--stand-model");
  if (po.stand_model == StandModel::kKinematic && !o.estimate_passport)
    ThrowBadInput("cli.stand-model", "--stand-model kinematic needs --estimate-passport");
  po.fit_wh = o.fit_wh;
  if (o.sigma_current_mA >= 0) {
    if (!(o.sigma_current_mA > 0))
      ThrowBadInput("cli.sigma", "--sigma-current-mA must be positive");
    po.sigma_current_mA = o.sigma_current_mA;
  }
  if (o.level_prior_arcsec >= 0) {
    if (!(o.level_prior_arcsec > 0))
      ThrowBadInput("cli.level", "--level-prior-arcsec must be positive");
    po.level_prior_arcsec = o.level_prior_arcsec;
  }
  std::optional<allan::DwellRecommendation> dwell;
  if (!o.allan.empty()) dwell = allan::ReadAllanDwell(o.allan);
  std::vector<PlanReport> reports;
  for (const std::string& path : o.plans) {
    const TestPlan plan = ReadTestPlanYaml(path);
    // MakePlanReport applies the passport rule for every caller (PassportForFit); checked here
    // first so that a refusal names the file.
    PassportForFit(passport, StandStopsOf(plan), o.estimate_passport, o.passport);
    reports.push_back(app::MakePlanReport(path, plan, gyro, passport, site, po));
  }
  // Table: one column per plan.
  std::string out = fmt::format("{:<18}", "predicted 1-sigma");
  for (const PlanReport& r : reports) out += fmt::format(" {:>14}", r.plan.name.substr(0, 14));
  out += "  unit\n";
  for (const ParameterInfo& info : kGyroParameterTable) {
    const char* name = info.name;
    const auto& p0 = reports.front().prediction.gyros.front().parameters;
    if (!p0.count(name) || !p0.at(name).fitted) continue;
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
  if (o.estimate_passport)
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
      const auto [lo, hi] = DwellRange_s(r.plan);
      return lo == hi ? fmt::format("{:g}", lo) : fmt::format("{:g}-{:g}", lo, hi);
    });
    if (dwell->bottom_reached)
      out += fmt::format(
          "Allan ({}): the curves bottom out at tau = {:g} s ({}): recommended dwell {:g} s per "
          "position (longer averaging no longer lowers the noise of a mean)\n",
          o.allan, dwell->dwell_s, dwell->series, dwell->dwell_s);
    else
      out += fmt::format(
          "Allan ({}): no curve bottoms out within its data (longest tau {:g} s, {}): the "
          "recommended dwell is at least {:g} s per position\n",
          o.allan, dwell->dwell_s, dwell->series, dwell->dwell_s);
  }
  for (const PlanReport& r : reports)
    for (const UnobservableDirection& d : r.prediction.unobservable) {
      out += fmt::format("{}: {} direction mixes", r.plan.name,
                         d.relative_singular_value < 1e-8 ? "unobservable" : "weak");
      for (const std::string& p : d.parameters) out += " " + p;
      out += "\n";
    }
  if (!o.json_out.empty()) {
    nlohmann::ordered_json j;
    if (reports.size() == 1) {
      j = ReportJson(reports.front(), dwell);
    } else {
      j = nlohmann::ordered_json::array();
      for (const PlanReport& r : reports) j.push_back(ReportJson(r, dwell));
    }
    WriteFileAtomically(o.json_out, j.dump(2) + "\n");
  }
  std::cout << out;
  return 0;
}

void RegisterPlan(CLI::App& app, Action* action) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Predict what test plans can determine: the Cramér–Rao 1-sigma of every joint-model "
      "parameter (K* deg/h/mA, wg*/wkv* deg/h/g, w0 deg/h, angles deg), the rank, the "
      "unobservable directions and the stand time; several plans side by side");
  sub->add_option("plans", o->plans, "test plans (YAML, dtg-test-plan/1)");
  o->site.Register(sub);
  sub->add_option("--passport", o->passport,
                  "stand passport JSON: nominal angles (deg) and, with sigmas, priors");
  sub->add_option(
      "--gyro", o->gyro,
      "gyro description (YAML, dtg-gyro/1) with its noise; default data/gyros/table2.yaml");
  sub->add_option("--sigma-current-mA", o->sigma_current_mA,
                  "white noise of one current sample, mA (1-sigma, per axis); then the only noise "
                  "(no ADC, drift walk or lock error): each position mean has S/sqrt(dwell_s x "
                  "sample_rate_hz)");
  sub->add_flag("--estimate-passport", o->estimate_passport,
                "the stand's angles are parameters too (passport sigmas are priors)");
  sub->add_option("--level-prior-arcsec", o->level_prior_arcsec,
                  "inclinometer prior on alpha and beta of every position, arcsec (1-sigma)");
  sub->add_option("--stand-model", o->stand_model,
                  "with --estimate-passport, what is estimated: free (default; alpha, beta, gamma "
                  "per position label, the joint fit's bound) or kinematic (the stand's error "
                  "sources, the minimal set of the stops the plan visits, docs/physics.md 9a; "
                  "the closed-form bound, the level prior on the angles they predict)");
  sub->add_flag("--fit-wh", o->fit_wh, "include the anisoelastic term wh (deg/h/g^2)");
  sub->add_option("--json", o->json_out,
                  "write dtg-plan-report/1 JSON (an array for several plans)");
  sub->add_option("--allan", o->allan,
                  "dtg-allan/1 analysis of a session (dtgcal allan --json): print the dwell where "
                  "its curves bottom out (s) beside the plan's dwell");
  RegisterPlanOptimize(sub, action);
  sub->callback([o, action, sub] {
    if (sub->got_subcommand("optimize")) return;  // its own callback set the action
    *action = [o] {
      if (o->plans.empty())
        ThrowBadInput("cli.usage", "plan: give one or more test plans (or 'plan optimize')");
      return RunPlan(*o);
    };
  });
}

const CommandRegistration kRegistration("plan", &RegisterPlan);

}  // namespace
}  // namespace dtg::cli
