// dtgcal.evaluate_plan: the plan workflow (dtg/app/plan_evaluate.h) for one plan: the
// dtg-plan-report/1 document (predicted 1-sigma of every parameter, rank, unobservable
// directions, stand time), as `dtgcal plan --json`.
// dtgcal.optimize_plan: the plan optimize workflow (dtg/app/plan_optimize.h): {"plan": the
// dtg-test-plan/1 YAML text, "report": the dtg-plan-report/1 dict, "svg": the time line}.
// The requests' fields are the keywords (the same names the library's errors use).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/plan_evaluate.h"
#include "dtg/app/plan_optimize.h"
#include "inputs.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

// A keyword whose value the binding converts after the others are applied (a path or a dict).
Keywords& Keep(Keywords& k, const char* name, py::object* target) {
  return k.Custom(
      name, [target](const py::handle& v) { *target = py::reinterpret_borrow<py::object>(v); });
}

// The keywords of dtgcal.evaluate_plan beside its positional arguments.
Keywords PlanKeywords(app::PlanRequest* r, py::object* site, double* height_m) {
  Keywords k;
  Keep(k, "site", site)
      .Number("height_m", height_m)
      .OptionalNumber("sigma_current_mA", &r->sigma_current_mA)
      .Flag("estimate_passport", &r->estimate_passport)
      .OptionalNumber("level_prior_arcsec", &r->level_prior_arcsec)
      .Text("stand_model", &r->stand_model)
      .Flag("fit_wh", &r->fit_wh)
      .Path("allan", &r->allan)
      .Path("json", &r->json);
  return k;
}

py::object EvaluatePlan(const py::object& plan, const py::object& lat_deg,
                        const py::object& passport, const py::object& gyro,
                        const py::kwargs& kwargs) {
  app::PlanRequest r;
  py::object site = py::none();
  double height_m = 0.0;
  PlanKeywords(&r, &site, &height_m).Apply(kwargs);
  std::optional<TestPlan> plan_value;
  std::string plan_path;
  SetPlan(plan, "plan", &plan_path, &plan_value);
  if (plan_value) r.plan_values.push_back(*plan_value);
  if (!plan_path.empty()) r.plans.push_back(plan_path);
  SetSite(lat_deg, height_m, site, &r.site, &r.site_value);
  SetPassport(passport, &r.passport, &r.passport_value, &r.passport_source);
  SetGyro(gyro, &r.gyro, &r.gyro_value);
  app::PlanOutcome out;
  {
    py::gil_scoped_release release;
    out = app::EvaluatePlans(r);
  }
  return ToPython(out.json);
}

// Inputs given as a path or a dict, converted once the keywords are applied.
struct OptimizeInputs {
  py::object site = py::none(), gyro = py::none(), passport = py::none(), reference = py::none();
  double height_m = 0.0;
};

Keywords OptimizeKeywords(app::PlanOptimizeRequest* r, OptimizeInputs* in) {
  Keywords k;
  k.OptionalNumber("max_stand_time_h", &r->max_stand_time_h)
      .NamedNumbers("target_sigma", &r->target_sigma)
      .Text("criterion", &r->criterion)
      .Path("spec", &r->spec)
      .NamedNumbers("scale", &r->scale)
      .NamedNumbers("weight", &r->weight);
  Keep(k, "reference", &in->reference);
  Keep(k, "gyro", &in->gyro);
  Keep(k, "passport", &in->passport);
  k.Flag("fit_wh", &r->fit_wh)
      .Flag("estimate_passport", &r->estimate_passport)
      .Text("stand_model", &r->stand_model)
      .OptionalNumber("level_prior_arcsec", &r->level_prior_arcsec)
      .OptionalNumber("sigma_current_mA", &r->sigma_current_mA)
      .Numbers("azimuths_deg", &r->azimuths_deg)
      .Numbers("theta_deg", &r->theta_deg)
      .Numbers("phi_deg", &r->phi_deg)
      .Number("settle_s", &r->settle_s)
      .Number("dwell_step_s", &r->dwell_step_s)
      .Number("min_dwell_s", &r->min_dwell_s)
      .Number("sample_rate_hz", &r->sample_rate_hz)
      .Number("base_turn_s", &r->base_turn_s)
      .Integer("max_starts", &r->max_starts)
      .Integer("max_positions_per_start", &r->max_positions_per_start)
      .Integer("restarts", &r->restarts)
      .Unsigned("seed", &r->seed)
      .Flag("drift_order", &r->drift_order)
      .Text("name", &r->name);
  Keep(k, "site", &in->site);
  k.Number("height_m", &in->height_m)
      .Path("out", &r->out)
      .Path("json", &r->json)
      .Path("svg", &r->svg);
  return k;
}

py::dict OptimizePlan(const py::object& lat_deg, const py::kwargs& kwargs) {
  app::PlanOptimizeRequest r;
  OptimizeInputs in;
  OptimizeKeywords(&r, &in).Apply(kwargs);
  SetSite(lat_deg, in.height_m, in.site, &r.site, &r.site_value);
  SetPassport(in.passport, &r.passport, &r.passport_value, &r.passport_source);
  SetGyro(in.gyro, &r.gyro, &r.gyro_value);
  SetPlan(in.reference, "reference", &r.reference, &r.reference_value);
  app::PlanOptimizeOutcome out;
  {
    py::gil_scoped_release release;  // the search runs in C++ only
    out = app::OptimizePlan(r);
  }
  py::dict d;
  d["plan"] = out.yaml;
  d["report"] = ToPython(out.report.json);
  d["svg"] = out.svg;
  return d;
}

}  // namespace

void BindPlan(py::module_& m) {
  app::PlanOptimizeRequest optimize;
  OptimizeInputs inputs;
  const std::string optimize_doc =
      "dtgcal plan optimize: the best plan the stand can run within max_stand_time_h (default: "
      "the reference plan's stand time) or reaching target_sigma {name: sigma} in the least "
      "time; criterion A, D or minimax on sigmas scaled by the tolerances of `spec` (a "
      "dtg-gyro-spec/1 file) or `scale` {name: tolerance} (default: the reference plan's "
      "sigmas) and `weight` {name: w}. Returns {'plan': dtg-test-plan/1 "
      "YAML text, 'report': the dtg-plan-report/1 dict of --json, 'svg': the time line}. The "
      "search runs without the GIL. Keywords, as `dtgcal plan optimize --help` with - written "
      "_: " +
      OptimizeKeywords(&optimize, &inputs).Names() + ".";
  m.def("optimize_plan", &OptimizePlan, py::arg("lat_deg") = py::none(), optimize_doc.c_str());
  app::PlanRequest plan;
  py::object site;
  double height_m = 0;
  const std::string plan_doc =
      "dtgcal plan: what a test plan (file or dict) can determine, as the dtg-plan-report/1 "
      "dict of `dtgcal plan --json`: Cramér–Rao 1-sigma of every joint-model parameter, "
      "rank, unobservable directions, stand time (s). gyro: its description (file or dict), "
      "default the shipped Table 2 gyro. allan: a dtg-allan/1 file whose recommended dwell goes "
      "into the report's `dwell`. Keywords: " +
      PlanKeywords(&plan, &site, &height_m).Names() + ".";
  m.def("evaluate_plan", &EvaluatePlan, py::arg("plan"), py::arg("lat_deg") = py::none(),
        py::arg("passport") = py::none(), py::arg("gyro") = py::none(), plan_doc.c_str());
}

}  // namespace dtg::python
