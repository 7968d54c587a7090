// dtgcal plan optimize (--lat DEG | --site F) [--max-stand-time-h H | --target-sigma NAME=S ...]
//   [--criterion A|D|minimax] [--spec SPEC.yaml] [--weight NAME=W ...] [--fit-wh]
//   [--estimate-passport] [--level-prior-arcsec A] [--azimuths-deg LIST] [--theta-deg LIST]
//   [--phi-deg LIST] [--out PLAN.yaml] [--json REPORT.json] [--svg PLAN.svg] ...
// Searches the plans the stand can run for the one that determines the gyro parameters best
// within the stand time (issue 15): dtg/plan_optimize/. Registered under `plan`.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "dtg/app/plan_optimize.h"
#include "dtg/error.h"
#include "dtg/parameters.h"
#include "dtg/text_number.h"
#include "fit_options.h"
#include "plan_optimize_command.h"

namespace dtg::cli {

namespace {

struct OptimizeOptions {
  app::PlanOptimizeRequest request;
  SiteOptions site;  // bound to request.site on run
  // The command line's spellings of request fields: NAME=VALUE items, comma-separated lists,
  // numbers not given (CLI11 binds plain numbers; the request keeps "not given" apart).
  std::vector<std::string> targets, weights;
  std::string azimuths = "0", thetas, phis;
  double max_hours = FitOptions::kNotGiven, sigma_current_mA = FitOptions::kNotGiven,
         level_prior_arcsec = FitOptions::kNotGiven;
  bool no_drift_order = false;
};

std::optional<double> Given(double v) {
  return v == FitOptions::kNotGiven ? std::nullopt : std::optional<double>(v);
}

std::map<std::string, double> NamedValues(const std::vector<std::string>& items,
                                          const char* option) {
  std::map<std::string, double> out;
  for (const std::string& item : items) {
    const std::size_t eq = item.find('=');
    const std::optional<double> v =
        eq == std::string::npos ? std::nullopt : ParseFiniteDouble(item.substr(eq + 1));
    if (!v || eq == 0)
      ThrowBadInput("cli.usage", std::string(option) + " takes NAME=VALUE, not '" + item + "'");
    out[item.substr(0, eq)] = *v;
  }
  return out;
}

// "0,90,180" as numbers (the request checks them as angles).
std::vector<double> NumberList(const std::string& text, const char* option) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const std::optional<double> v = ParseFiniteDouble(item);
    if (!v) ThrowBadInput("cli.usage", std::string(option) + ": '" + item + "' is not a number");
    out.push_back(*v);
  }
  if (out.empty()) ThrowBadInput("cli.usage", std::string(option) + " needs at least one angle");
  return out;
}

std::string ResultTable(const app::PlanOptimizeOutcome& o) {
  const plan_opt::OptimizeRequest& rq = o.search;
  const plan_opt::OptimizeOutcome& out = o.result;
  const app::PlanOptimizeReport& report = o.report;
  std::string t =
      fmt::format("{:<10} {:>14} {:>14} {:>9}  unit\n", "1-sigma", rq.reference.name.substr(0, 14),
                  out.plan.name.substr(0, 14), "ratio");
  const auto& po = report.optimized.prediction.gyros.front().parameters;
  const auto& pr = report.reference.prediction.gyros.front().parameters;
  for (const std::string& name : out.names) {
    const Estimate *a = pr.Find(name), *b = po.Find(name);
    if (!a || !b || !a->sigma || !b->sigma) continue;
    t += fmt::format("{:<10} {:>14.6g} {:>14.6g} {:>9.3f}  {}\n", name, *a->sigma, *b->sigma,
                     *b->sigma / *a->sigma, FindGyroParameter(name)->unit);
  }
  t += fmt::format("{:<10} {:>14.0f} {:>14.0f}  s\n", "stand time", report.reference.duration_s,
                   report.optimized.duration_s);
  t += fmt::format("{:<10} {:>14} {:>14}\n", "positions",
                   std::to_string(report.reference.plan.PositionCount()),
                   std::to_string(out.plan.PositionCount()));
  t += fmt::format("{:<10} {:>14} {:>14}\n", "starts", report.reference.plan.starts.size(),
                   out.plan.starts.size());
  const double gain = report.json["optimize"]["gain"].get<double>();
  t += fmt::format(
      "worst scaled sigma {:.4g} against {:.4g} for '{}': {:.1f} % {} ({} search, "
      "{} evaluations)\n",
      report.json["optimize"]["worst_scaled_sigma"].get<double>(),
      report.json["optimize"]["reference_worst_scaled_sigma"].get<double>(), rq.reference.name,
      100.0 * std::abs(gain), gain >= 0 ? "lower" : "higher", out.search.method,
      out.search.evaluations);
  // The reference need not lie in the search space (its own order, dwells or stops): say so
  // rather than call a worse plan optimised.
  if (gain < 0)
    t += fmt::format(
        "note: no plan of this search space beats '{}' within the stand time (the reference's "
        "order, dwells or stops are outside it, e.g. its travel); widen the space or keep the "
        "reference\n",
        rq.reference.name);
  t += fmt::format(
      "linear drift: worst scaled bias {:.4g} per deg/h/h (search order {:.4g}, "
      "reference {:.4g})\n",
      out.optimized.drift.linear, out.drift_before_order.linear, out.reference.drift.linear);
  return t;
}

int RunOptimize(OptimizeOptions o) {
  app::PlanOptimizeRequest& r = o.request;
  r.site = o.site;
  r.max_stand_time_h = Given(o.max_hours);
  r.sigma_current_mA = Given(o.sigma_current_mA);
  r.level_prior_arcsec = Given(o.level_prior_arcsec);
  r.target_sigma = NamedValues(o.targets, "--target-sigma");
  r.weight = NamedValues(o.weights, "--weight");
  r.azimuths_deg = NumberList(o.azimuths, "--azimuths-deg");
  if (!o.thetas.empty()) r.theta_deg = NumberList(o.thetas, "--theta-deg");
  if (!o.phis.empty()) r.phi_deg = NumberList(o.phis, "--phi-deg");
  r.drift_order = !o.no_drift_order;
  r.progress = [](int done, int of, double best) {
    if (done % std::max(1, of / 10) != 0 && done != of) return;  // every 10 %
    std::cerr << fmt::format("plan optimize: restart {}/{}, best criterion {:.6g}\n", done, of,
                             best);
  };
  const app::PlanOptimizeOutcome out = app::OptimizePlan(r);
  TextOut() << ResultTable(out);
  return 0;
}

}  // namespace

void RegisterPlanOptimize(CLI::App* plan, Action* action) {
  auto o = std::make_shared<OptimizeOptions>();
  app::PlanOptimizeRequest& r = o->request;
  CLI::App* sub = plan->add_subcommand(
      "optimize",
      "Search the plans the stand can run (frame and platform stops in 45 deg steps, the allowed "
      "base azimuths, starts, dwell, order) for the one that determines the gyro parameters best "
      "within a stand time, or reaches target sigmas in the least time");
  o->site.Register(sub);
  sub->add_option("--max-stand-time-h", o->max_hours,
                  "stand-time budget, h (default: the reference plan's stand time); with "
                  "--target-sigma the longest plan searched (default 24 h)");
  sub->add_option("--target-sigma", o->targets,
                  "NAME=SIGMA in the parameter's unit (repeatable): the shortest plan reaching "
                  "every target");
  sub->add_option("--criterion", r.criterion,
                  "A (mean scaled variance), D (geometric mean), minimax (worst scaled sigma; "
                  "default)");
  sub->add_option("--spec", r.spec,
                  "gyro specification (dtg-gyro-spec/1): scale each sigma by its tolerance "
                  "(parameters it lacks are not scored); default: the reference plan's sigmas");
  sub->add_option("--weight", o->weights,
                  "NAME=W (repeatable): multiply that parameter's scaled sigma by W (0: not "
                  "scored)");
  sub->add_option("--reference", r.reference,
                  "the plan to beat and the default budget (default: the shipped "
                  "plans/eight-position.yaml)");
  sub->add_option("--gyro", r.gyro,
                  "gyro description (dtg-gyro/1) with its noise; default data/gyros/table2.yaml");
  sub->add_option("--passport", r.passport,
                  "stand passport (dtg-stand-passport/1 JSON, or a kinematic stand truth .yaml): "
                  "nominal angles (deg) and, with sigmas, priors. A free passport's unlisted "
                  "positions count as ideal; a kinematic one predicts every reachable position");
  sub->add_flag("--fit-wh", r.fit_wh, "include the anisoelastic term wh (deg/h/g^2)");
  sub->add_flag("--estimate-passport", r.estimate_passport,
                "the stand's angles are parameters too (passport sigmas are priors)");
  sub->add_option("--stand-model", r.stand_model,
                  "with --estimate-passport: free (default; angles per position label) or "
                  "kinematic (the minimal set of the stand's error sources of the stops a plan "
                  "visits, docs/physics.md 9a: the search may then choose stops no session "
                  "visited)");
  sub->add_option("--level-prior-arcsec", o->level_prior_arcsec,
                  "inclinometer prior on alpha and beta of every position, arcsec (1-sigma)");
  sub->add_option("--sigma-current-mA", o->sigma_current_mA,
                  "white noise of one current sample, mA: then the only noise (as `plan`)");
  sub->add_option("--azimuths-deg", o->azimuths,
                  "base azimuths the search may use, deg, comma-separated (default 0)");
  sub->add_option("--theta-deg", o->thetas,
                  "frame stops allowed, deg, comma-separated multiples of 45 within +-165 "
                  "(default all: -135..135)");
  sub->add_option("--phi-deg", o->phis,
                  "platform stops allowed, deg, comma-separated multiples of 45 (default all 8)");
  sub->add_option("--settle-s", r.settle_s, "settle time of every position, s (default 30)");
  sub->add_option("--dwell-step-s", r.dwell_step_s, "dwell resolution, s (default 10)");
  sub->add_option("--min-dwell-s", r.min_dwell_s, "shortest dwell of a position, s (default 30)");
  sub->add_option("--sample-rate-hz", r.sample_rate_hz,
                  "sample rate of the plan, Hz (default 100)");
  sub->add_option("--base-turn-s", r.base_turn_s,
                  "time of one base turn by the operator, s (default 0: the simulator's)");
  sub->add_option("--max-starts", r.max_starts, "most starts (turn-ons) of a plan (default 6)");
  sub->add_option("--max-positions-per-start", r.max_positions_per_start,
                  "most positions in one start, 1..8 (default 8)");
  sub->add_option("--restarts", r.restarts, "random restarts of the exchange search (default 40)");
  sub->add_option("--seed", r.seed, "seed of the restarts (default 1)");
  sub->add_flag("--no-drift-order", o->no_drift_order,
                "keep the search's order inside each start (no order against drift)");
  sub->add_option("--name", r.name, "name of the plan written (default optimized)");
  sub->add_option("--out", r.out, "write the plan, dtg-test-plan/1 YAML");
  sub->add_option("--json", r.json,
                  "write dtg-plan-report/1 JSON with the search and the reference plan");
  sub->add_option("--svg", r.svg, "write the plan's time line, SVG");
  sub->callback([o, action] { *action = [o] { return RunOptimize(*o); }; });
}

}  // namespace dtg::cli
