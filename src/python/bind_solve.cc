// dtgcal.solve: `dtgcal solve` (src/cli/solve_command.cc) with the same options, names and
// units, through the one estimator entry Calibrate; returns the dtg-calibration/1 document.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/session_site.h"
#include "dtg/calibration.h"
#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/passport_priors.h"
#include "dtg/units.h"
#include "inputs.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

std::optional<double> PriorRad(const py::object& arcsec, const char* name) {
  if (arcsec.is_none()) return std::nullopt;
  return CheckedPriorArcsec(arcsec.cast<double>(), name) * kArcsecToRad;
}

py::object Solve(const py::object& measurements, const py::object& lat_deg,
                 const std::string& method_name, const py::object& passport_arg,
                 const py::object& json, const py::object& site_arg, double height_m,
                 bool estimate_passport, bool fit_wh, const std::string& loss, double loss_scale,
                 bool allow_unobservable, double tolerance, int max_iterations,
                 double consistency_alpha, bool accept_inconsistent,
                 const py::object& drift_walk_deg_h_rth, const py::object& level_prior_arcsec,
                 const py::object& azimuth_prior_arcsec, int threads) {
  const std::string json_out = OptionalPath(json, "json");
  const Site site = SiteArg(lat_deg, height_m, site_arg);
  const std::optional<Method> method = MethodFromName(method_name);
  if (!method) ThrowBadInput("cli.method", "method " + method_name + " is not available");
  const bool priors = !level_prior_arcsec.is_none() || !azimuth_prior_arcsec.is_none();
  if (*method != Method::kJoint &&
      (estimate_passport || fit_wh || loss != "none" || allow_unobservable))
    ThrowBadInput("cli.joint-only",
                  "estimate_passport, fit_wh, loss and allow_unobservable need method='joint'");
  if (priors && !estimate_passport)
    ThrowBadInput("cli.prior",
                  "level_prior_arcsec and azimuth_prior_arcsec need method='joint', "
                  "estimate_passport=True");
  if (loss != "none" && loss != "huber" && loss != "cauchy")
    ThrowBadInput("cli.loss", "loss must be none, huber or cauchy, not " + loss);
  if (!(consistency_alpha > 0.0 && consistency_alpha < 1.0))
    ThrowBadInput("cli.consistency-alpha", "consistency_alpha must lie in (0, 1), e.g. 1e-3");
  const MeasurementSet set = MeasurementsArg(measurements);
  std::string passport_source;
  StandPassport passport = PassportArg(passport_arg, &passport_source);
  passport = PassportForFit(passport, StandStopsOf(set), estimate_passport, passport_source);
  if (priors) {
    std::vector<std::string> labels;
    for (const MeasurementRow& r : set.rows) labels.push_back(r.position);
    passport = WithAnglePriors(passport, labels, PriorRad(level_prior_arcsec, "level_prior_arcsec"),
                               PriorRad(azimuth_prior_arcsec, "azimuth_prior_arcsec"));
  }
  CalibrationOptions options;
  options.method = *method;
  options.gate.alpha = consistency_alpha;
  options.gate.accept_inconsistent = accept_inconsistent;
  if (!drift_walk_deg_h_rth.is_none()) {
    const double q = drift_walk_deg_h_rth.cast<double>();
    if (!(q >= 0.0 && q < 100.0))
      ThrowBadInput("cli.drift-walk", "drift_walk_deg_h_rth must lie in [0, 100) deg/h/rt(h)");
    options.drift_walk_deg_h_rth = q;
  }
  options.iterative.tolerance = tolerance;
  options.iterative.max_iterations = max_iterations;
  options.joint.estimate_passport = estimate_passport;
  options.joint.fit_wh = fit_wh;
  options.joint.loss = loss == "huber"    ? JointLoss::kHuber
                       : loss == "cauchy" ? JointLoss::kCauchy
                                          : JointLoss::kNone;
  options.joint.loss_scale = loss_scale;
  options.joint.allow_unobservable = allow_unobservable;
  options.joint.num_threads = threads;
  CalibrationResult result;
  {
    py::gil_scoped_release release;  // the fit runs in C++ only
    result = Calibrate(set, passport, site, options);
    result.site = app::SiteJson(site);
    if (!json_out.empty()) WriteCalibrationJson(json_out, result);
  }
  return ToPython(ToJson(result));
}

}  // namespace

void BindSolve(py::module_& m) {
  const JointOptions joint;
  const IterativeOptions iterative;
  m.def("solve", &Solve, py::arg("measurements"), py::arg("lat_deg") = py::none(),
        py::arg("method") = "analytic", py::arg("passport") = py::none(),
        py::arg("json") = py::none(), py::kw_only(), py::arg("site") = py::none(),
        py::arg("height_m") = 0.0, py::arg("estimate_passport") = false, py::arg("fit_wh") = false,
        py::arg("loss") = "none", py::arg("loss_scale") = joint.loss_scale,
        py::arg("allow_unobservable") = false, py::arg("tolerance") = iterative.tolerance,
        py::arg("max_iterations") = iterative.max_iterations, py::arg("consistency_alpha") = 1e-3,
        py::arg("accept_inconsistent") = false, py::arg("drift_walk_deg_h_rth") = py::none(),
        py::arg("level_prior_arcsec") = py::none(), py::arg("azimuth_prior_arcsec") = py::none(),
        py::arg("threads") = joint.num_threads,
        "dtgcal solve: estimate the gyro's parameters from measurements (a dtg-measurements/1 "
        "file or a dict of numpy columns named as its columns) at lat_deg (or site); method "
        "analytic, iterative or joint; passport: a dtg-stand-passport/1 file or dict. Returns "
        "the dtg-calibration/1 result as a dict (and writes it to json when given). Options as "
        "`dtgcal solve --help`, with - written _.");
}

}  // namespace dtg::python
