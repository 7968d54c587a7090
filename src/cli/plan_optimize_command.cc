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
#include "dtg/app/output_paths.h"
#include "dtg/app/plan_optimize_report.h"
#include "dtg/app/plan_source.h"
#include "dtg/app/shipped_data.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/parameters.h"
#include "dtg/plan_optimize/plan_svg.h"
#include "dtg/report/gyro_spec.h"
#include "dtg/text_number.h"
#include "plan_optimize_command.h"

namespace dtg::cli {

namespace {

struct OptimizeOptions {
  SiteOptions site;
  std::string gyro, passport, reference, spec, out, json_out, svg_out, name = "optimized";
  double max_hours = -1, sigma_current_mA = -1, level_prior_arcsec = -1;
  std::vector<std::string> targets, weights;
  std::string criterion = "minimax";
  std::string azimuths = "0", thetas, phis;
  double settle_s = 30, dwell_step_s = 10, min_dwell_s = 30, sample_rate_hz = 100;
  double base_turn_s = 0;
  int max_starts = 6, max_positions = 8, restarts = 40;
  std::uint64_t seed = 1;
  bool fit_wh = false, estimate_passport = false, no_drift_order = false;
  std::string stand_model = "free";
};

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

std::vector<double> NumberList(const std::string& text, const char* option) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const std::optional<double> v = ParseFiniteDouble(item);
    if (!v || std::fabs(*v) > 360)
      ThrowBadInput("cli.usage",
                    std::string(option) + ": '" + item + "' is not an angle in [-360, 360] deg");
    out.push_back(*v);
  }
  if (out.empty()) ThrowBadInput("cli.usage", std::string(option) + " needs at least one angle");
  return out;
}

// Angles on the stand's 45 deg grid as index steps (the frame within its travel).
std::vector<int> GridIndices(const std::string& text, const char* option, bool frame) {
  std::vector<int> out;
  for (const double a : NumberList(text, option)) {
    try {
      out.push_back(frame ? hw::XiIndexOfTheta(a) : hw::ZIndexOfPhi(a));
    } catch (const Error& e) {
      ThrowBadInput("cli.usage", std::string(option) + ": " + e.what());
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void Positive(double v, const char* option) {
  if (!(v > 0)) ThrowBadInput("cli.usage", std::string(option) + " must be positive");
}

int RunOptimize(const OptimizeOptions& o) {
  app::CheckOutputPaths({{"--gyro", o.gyro},
                         {"--passport", o.passport},
                         {"--site", o.site.site_file},
                         {"--spec", o.spec},
                         {"--reference", o.reference}},
                        {{"--out", o.out}, {"--json", o.json_out}, {"--svg", o.svg_out}});
  plan_opt::OptimizeRequest rq;
  rq.site = o.site.Resolve();
  rq.passport = o.passport.empty() ? StandPassport{} : ReadStandFile(o.passport);
  rq.passport_source = o.passport;
  rq.gyro = hw::LoadSimGyro(o.gyro.empty() ? app::FindShippedData("gyros/table2.yaml") : o.gyro);
  std::string reference_path;
  rq.reference = ParseTestPlanYaml(app::LoadPlanText(o.reference, &reference_path), reference_path);
  rq.information.fit_wh = o.fit_wh;
  rq.information.estimate_passport = o.estimate_passport;
  rq.information.stand_model = ParseStandModel(o.stand_model, "--stand-model");
  if (rq.information.stand_model == StandModel::kKinematic && !o.estimate_passport)
    ThrowBadInput("cli.stand-model", "--stand-model kinematic needs --estimate-passport");
  if (o.sigma_current_mA >= 0) {
    Positive(o.sigma_current_mA, "--sigma-current-mA");
    rq.information.sigma_current_mA = o.sigma_current_mA;
  }
  if (o.level_prior_arcsec >= 0) {
    Positive(o.level_prior_arcsec, "--level-prior-arcsec");
    rq.information.level_prior_arcsec = o.level_prior_arcsec;
  }
  rq.criterion = plan_opt::ParseCriterion(o.criterion);
  rq.space = plan_opt::FullStandSpace(NumberList(o.azimuths, "--azimuths-deg"));
  if (!o.thetas.empty()) rq.space.xi = GridIndices(o.thetas, "--theta-deg", true);
  if (!o.phis.empty()) rq.space.z = GridIndices(o.phis, "--phi-deg", false);
  Positive(o.dwell_step_s, "--dwell-step-s");
  Positive(o.min_dwell_s, "--min-dwell-s");
  Positive(o.sample_rate_hz, "--sample-rate-hz");
  if (!(o.settle_s >= 0)) ThrowBadInput("cli.usage", "--settle-s must be >= 0");
  if (!(o.base_turn_s >= 0)) ThrowBadInput("cli.usage", "--base-turn-s must be >= 0");
  rq.rules.settle_s = o.settle_s;
  rq.rules.dwell_unit_s = o.dwell_step_s;
  rq.rules.min_dwell_units =
      std::max(1, static_cast<int>(std::ceil(o.min_dwell_s / o.dwell_step_s - 1e-9)));
  rq.rules.sample_rate_hz = o.sample_rate_hz;
  rq.timing.base_turn_s = o.base_turn_s;
  if (o.max_starts < 1 || o.max_starts > 50) ThrowBadInput("cli.usage", "--max-starts: 1..50");
  if (o.max_positions < 1 || o.max_positions > 8)
    ThrowBadInput("cli.usage", "--max-positions-per-start: 1..8");
  if (o.restarts < 1 || o.restarts > 1000) ThrowBadInput("cli.usage", "--restarts: 1..1000");
  rq.search.max_starts = o.max_starts;
  rq.search.max_visits_per_start = o.max_positions;
  rq.search.restarts = o.restarts;
  rq.search.seed = o.seed;
  rq.search.progress = [](int done, int of, double best) {
    if (done % std::max(1, of / 10) != 0 && done != of) return;  // every 10 %
    std::cerr << fmt::format("plan optimize: restart {}/{}, best criterion {:.6g}\n", done, of,
                             best);
  };
  if (o.max_hours >= 0) {
    Positive(o.max_hours, "--max-stand-time-h");
    rq.budget_s = o.max_hours * 3600.0;
  }
  rq.target_sigma = NamedValues(o.targets, "--target-sigma");
  rq.weight = NamedValues(o.weights, "--weight");
  if (!o.spec.empty())
    for (const auto& [name, limit] : report::ReadGyroSpec(o.spec).limits)
      rq.scale[name] = limit.tolerance;
  rq.order_against_drift = !o.no_drift_order;
  rq.name = o.name;

  const plan_opt::OptimizeOutcome out = plan_opt::OptimizePlan(rq);
  const app::PlanOptimizeReport report =
      app::MakePlanOptimizeReport(rq, out, o.out, reference_path);
  // Everything is formatted before the first file is written.
  const std::string yaml = app::OptimizedPlanYaml(rq, out, report);
  const std::string svg = o.svg_out.empty() ? "" : plan_opt::PlanTimelineSvg(out.plan, rq.timing);
  const std::string json = report.json.dump(2) + "\n";
  if (!o.out.empty()) WriteFileAtomically(o.out, yaml);
  if (!o.json_out.empty()) WriteFileAtomically(o.json_out, json);
  if (!o.svg_out.empty()) WriteFileAtomically(o.svg_out, svg);

  std::string t =
      fmt::format("{:<10} {:>14} {:>14} {:>9}  unit\n", "1-sigma", rq.reference.name.substr(0, 14),
                  out.plan.name.substr(0, 14), "ratio");
  const auto& po = report.optimized.prediction.gyros.front().parameters;
  const auto& pr = report.reference.prediction.gyros.front().parameters;
  for (const std::string& name : out.names) {
    const auto a = pr.find(name), b = po.find(name);
    if (a == pr.end() || b == po.end() || !a->second.sigma || !b->second.sigma) continue;
    t += fmt::format("{:<10} {:>14.6g} {:>14.6g} {:>9.3f}  {}\n", name, *a->second.sigma,
                     *b->second.sigma, *b->second.sigma / *a->second.sigma,
                     FindGyroParameter(name)->unit);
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
  std::cout << t;
  return 0;
}

}  // namespace

void RegisterPlanOptimize(CLI::App* plan, Action* action) {
  auto o = std::make_shared<OptimizeOptions>();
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
  sub->add_option("--criterion", o->criterion,
                  "A (mean scaled variance), D (geometric mean), minimax (worst scaled sigma; "
                  "default)");
  sub->add_option("--spec", o->spec,
                  "gyro specification (dtg-gyro-spec/1): scale each sigma by its tolerance "
                  "(parameters it lacks are not scored); default: the reference plan's sigmas");
  sub->add_option("--weight", o->weights,
                  "NAME=W (repeatable): multiply that parameter's scaled sigma by W (0: not "
                  "scored)");
  sub->add_option("--reference", o->reference,
                  "the plan to beat and the default budget (default: the shipped "
                  "plans/eight-position.yaml)");
  sub->add_option("--gyro", o->gyro,
                  "gyro description (dtg-gyro/1) with its noise; default data/gyros/table2.yaml");
  sub->add_option("--passport", o->passport,
                  "stand passport (dtg-stand-passport/1 JSON, or a kinematic stand truth .yaml): "
                  "nominal angles (deg) and, with sigmas, priors. A free passport's unlisted "
                  "positions count as ideal; a kinematic one predicts every reachable position");
  sub->add_flag("--fit-wh", o->fit_wh, "include the anisoelastic term wh (deg/h/g^2)");
  sub->add_flag("--estimate-passport", o->estimate_passport,
                "the stand's angles are parameters too (passport sigmas are priors)");
  sub->add_option("--stand-model", o->stand_model,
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
  sub->add_option("--settle-s", o->settle_s, "settle time of every position, s (default 30)");
  sub->add_option("--dwell-step-s", o->dwell_step_s, "dwell resolution, s (default 10)");
  sub->add_option("--min-dwell-s", o->min_dwell_s, "shortest dwell of a position, s (default 30)");
  sub->add_option("--sample-rate-hz", o->sample_rate_hz,
                  "sample rate of the plan, Hz (default 100)");
  sub->add_option("--base-turn-s", o->base_turn_s,
                  "time of one base turn by the operator, s (default 0: the simulator's)");
  sub->add_option("--max-starts", o->max_starts, "most starts (turn-ons) of a plan (default 6)");
  sub->add_option("--max-positions-per-start", o->max_positions,
                  "most positions in one start, 1..8 (default 8)");
  sub->add_option("--restarts", o->restarts, "random restarts of the exchange search (default 40)");
  sub->add_option("--seed", o->seed, "seed of the restarts (default 1)");
  sub->add_flag("--no-drift-order", o->no_drift_order,
                "keep the search's order inside each start (no order against drift)");
  sub->add_option("--name", o->name, "name of the plan written (default optimized)");
  sub->add_option("--out", o->out, "write the plan, dtg-test-plan/1 YAML");
  sub->add_option("--json", o->json_out,
                  "write dtg-plan-report/1 JSON with the search and the reference plan");
  sub->add_option("--svg", o->svg_out, "write the plan's time line, SVG");
  sub->callback([o, action] { *action = [o] { return RunOptimize(*o); }; });
}

}  // namespace dtg::cli
