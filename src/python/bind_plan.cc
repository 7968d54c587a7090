// dtgcal.evaluate_plan: `dtgcal plan` for one plan: the dtg-plan-report/1 document (predicted
// 1-sigma of every parameter, rank, unobservable directions, stand time), as the command's --json.
// dtgcal.optimize_plan: `dtgcal plan optimize` (issue 16): {"plan": the dtg-test-plan/1 YAML text,
// "report": the dtg-plan-report/1 dict of its --json, "svg": the time line}.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/plan_optimize_report.h"
#include "dtg/app/plan_report.h"
#include "dtg/app/plan_source.h"
#include "dtg/app/shipped_data.h"
#include "dtg/error.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/plan_optimize/plan_svg.h"
#include "inputs.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

py::dict EvaluatePlan(const py::object& plan_arg, const py::object& lat_deg,
                      const py::object& passport_arg, const py::object& gyro_arg,
                      const py::object& sigma_current_mA, bool estimate_passport,
                      const py::object& level_prior_arcsec, bool fit_wh, const py::object& site_arg,
                      double height_m) {
  const Site site = SiteArg(lat_deg, height_m, site_arg);
  const StandPassport passport = PassportArg(passport_arg);
  // As the command: the shipped Table 2 gyro by default, else its built-in copy.
  const sim::GyroDescription gyro = gyro_arg.is_none()
                                        ? hw::LoadSimGyro(app::FindShippedData("gyros/table2.yaml"))
                                        : GyroArg(gyro_arg);
  study::PlanDesignOptions options;
  options.estimate_passport = estimate_passport;
  options.fit_wh = fit_wh;
  if (!sigma_current_mA.is_none()) {
    options.sigma_current_mA = sigma_current_mA.cast<double>();
    if (!(*options.sigma_current_mA > 0))
      ThrowBadInput("cli.sigma", "sigma_current_mA must be positive");
  }
  if (!level_prior_arcsec.is_none()) {
    options.level_prior_arcsec = level_prior_arcsec.cast<double>();
    if (!(*options.level_prior_arcsec > 0))
      ThrowBadInput("cli.level", "level_prior_arcsec must be positive");
  }
  const std::string path = py::isinstance<py::dict>(plan_arg) ? "" : OptionalPath(plan_arg, "plan");
  const TestPlan plan = PlanArg(plan_arg);
  nlohmann::ordered_json report;
  {
    py::gil_scoped_release release;
    report = app::PlanReportJson(app::MakePlanReport(path, plan, gyro, passport, site, options));
  }
  return ToPython(report);
}

std::map<std::string, double> NamedArg(const py::object& d) {
  std::map<std::string, double> out;
  if (d.is_none()) return out;
  for (const auto& [k, v] : d.cast<py::dict>()) out[k.cast<std::string>()] = v.cast<double>();
  return out;
}

std::vector<int> GridArg(const py::object& list, bool frame) {
  std::vector<int> out;
  for (const py::handle& a : list) {
    const double deg = a.cast<double>();
    out.push_back(frame ? hw::XiIndexOfTheta(deg) : hw::ZIndexOfPhi(deg));
  }
  return out;
}

py::dict OptimizePlan(const py::object& lat_deg, const py::object& max_stand_time_h,
                      const py::object& target_sigma, const std::string& criterion,
                      const py::object& scale, const py::object& weight,
                      const py::object& reference, const py::object& gyro_arg,
                      const py::object& passport_arg, bool fit_wh, bool estimate_passport,
                      const py::object& level_prior_arcsec, const py::object& sigma_current_mA,
                      const std::vector<double>& azimuths_deg, const py::object& theta_deg,
                      const py::object& phi_deg, double settle_s, double dwell_step_s,
                      double min_dwell_s, double base_turn_s, int max_starts,
                      int max_positions_per_start, int restarts, std::uint64_t seed,
                      bool drift_order, const std::string& name, const py::object& site_arg,
                      double height_m) {
  plan_opt::OptimizeRequest rq;
  rq.site = SiteArg(lat_deg, height_m, site_arg);
  rq.passport = PassportArg(passport_arg, &rq.passport_source);
  rq.gyro = gyro_arg.is_none() ? hw::LoadSimGyro(app::FindShippedData("gyros/table2.yaml"))
                               : GyroArg(gyro_arg);
  std::string reference_path;
  if (reference.is_none())
    rq.reference = ParseTestPlanYaml(app::LoadPlanText("", &reference_path), reference_path);
  else
    rq.reference = PlanArg(reference);
  rq.information.fit_wh = fit_wh;
  rq.information.estimate_passport = estimate_passport;
  if (!level_prior_arcsec.is_none())
    rq.information.level_prior_arcsec = level_prior_arcsec.cast<double>();
  if (!sigma_current_mA.is_none())
    rq.information.sigma_current_mA = sigma_current_mA.cast<double>();
  rq.criterion = plan_opt::ParseCriterion(criterion);
  if (azimuths_deg.empty()) ThrowBadInput("cli.usage", "azimuths_deg needs at least one angle");
  rq.space = plan_opt::FullStandSpace(azimuths_deg);
  if (!theta_deg.is_none()) rq.space.xi = GridArg(theta_deg, true);
  if (!phi_deg.is_none()) rq.space.z = GridArg(phi_deg, false);
  if (!(dwell_step_s > 0) || !(min_dwell_s > 0) || !(settle_s >= 0) || !(base_turn_s >= 0))
    ThrowBadInput("cli.usage",
                  "dwell_step_s, min_dwell_s must be positive, settle_s and "
                  "base_turn_s >= 0");
  rq.rules.settle_s = settle_s;
  rq.rules.dwell_unit_s = dwell_step_s;
  rq.rules.min_dwell_units =
      std::max(1, static_cast<int>(std::ceil(min_dwell_s / dwell_step_s - 1e-9)));
  rq.timing.base_turn_s = base_turn_s;
  if (max_starts < 1 || max_positions_per_start < 1 || max_positions_per_start > 8 || restarts < 1)
    ThrowBadInput("cli.usage", "max_starts, restarts >= 1; max_positions_per_start 1..8");
  rq.search.max_starts = max_starts;
  rq.search.max_visits_per_start = max_positions_per_start;
  rq.search.restarts = restarts;
  rq.search.seed = seed;
  if (!max_stand_time_h.is_none()) {
    const double h = max_stand_time_h.cast<double>();
    if (!(h > 0)) ThrowBadInput("cli.usage", "max_stand_time_h must be positive");
    rq.budget_s = h * 3600.0;
  }
  rq.target_sigma = NamedArg(target_sigma);
  rq.weight = NamedArg(weight);
  rq.scale = NamedArg(scale);
  rq.order_against_drift = drift_order;
  rq.name = name;
  std::string yaml, svg;
  nlohmann::ordered_json report;
  {
    py::gil_scoped_release release;
    const plan_opt::OptimizeOutcome out = plan_opt::OptimizePlan(rq);
    const app::PlanOptimizeReport r = app::MakePlanOptimizeReport(rq, out, "", reference_path);
    yaml = app::OptimizedPlanYaml(rq, out, r);
    svg = plan_opt::PlanTimelineSvg(out.plan, rq.timing);
    report = r.json;
  }
  py::dict d;
  d["plan"] = yaml;
  d["report"] = ToPython(report);
  d["svg"] = svg;
  return d;
}

}  // namespace

void BindPlan(py::module_& m) {
  m.def("optimize_plan", &OptimizePlan, py::arg("lat_deg") = py::none(), py::kw_only(),
        py::arg("max_stand_time_h") = py::none(), py::arg("target_sigma") = py::none(),
        py::arg("criterion") = "minimax", py::arg("scale") = py::none(),
        py::arg("weight") = py::none(), py::arg("reference") = py::none(),
        py::arg("gyro") = py::none(), py::arg("passport") = py::none(), py::arg("fit_wh") = false,
        py::arg("estimate_passport") = false, py::arg("level_prior_arcsec") = py::none(),
        py::arg("sigma_current_mA") = py::none(),
        py::arg("azimuths_deg") = std::vector<double>{0.0}, py::arg("theta_deg") = py::none(),
        py::arg("phi_deg") = py::none(), py::arg("settle_s") = 30.0, py::arg("dwell_step_s") = 10.0,
        py::arg("min_dwell_s") = 30.0, py::arg("base_turn_s") = 0.0, py::arg("max_starts") = 6,
        py::arg("max_positions_per_start") = 8, py::arg("restarts") = 40, py::arg("seed") = 1,
        py::arg("drift_order") = true, py::arg("name") = "optimized", py::arg("site") = py::none(),
        py::arg("height_m") = 0.0,
        "dtgcal plan optimize: the best plan the stand can run within max_stand_time_h (default: "
        "the reference plan's stand time) or reaching target_sigma {name: sigma} in the least "
        "time; criterion A, D or minimax on sigmas scaled by `scale` {name: tolerance} (default: "
        "the reference plan's sigmas) and `weight` {name: w}. Returns {'plan': dtg-test-plan/1 "
        "YAML text, 'report': the dtg-plan-report/1 dict of --json, 'svg': the time line}. The "
        "search runs without the GIL.");
  m.def("evaluate_plan", &EvaluatePlan, py::arg("plan"), py::arg("lat_deg") = py::none(),
        py::arg("passport") = py::none(), py::arg("gyro") = py::none(), py::kw_only(),
        py::arg("sigma_current_mA") = py::none(), py::arg("estimate_passport") = false,
        py::arg("level_prior_arcsec") = py::none(), py::arg("fit_wh") = false,
        py::arg("site") = py::none(), py::arg("height_m") = 0.0,
        "dtgcal plan: what a test plan (file or dict) can determine, as the dtg-plan-report/1 "
        "dict of `dtgcal plan --json`: Cramér–Rao 1-sigma of every joint-model parameter, "
        "rank, unobservable directions, stand time (s). gyro: its description (file or dict), "
        "default the shipped Table 2 gyro.");
}

}  // namespace dtg::python
