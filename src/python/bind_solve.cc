// dtgcal.solve: the solve workflow (dtg/app/solve.h) with the request's fields as keywords
// (the same names the library's errors use), returning the dtg-calibration/1 document.
#include <pybind11/pybind11.h>

#include <string>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/solve.h"
#include "dtg/calibration_json.h"
#include "inputs.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

// The keywords of dtgcal.solve beside its positional arguments, each filling one request field.
Keywords SolveKeywords(app::SolveRequest* r, py::object* site, double* height_m) {
  Keywords k;
  k.Custom("site", [site](const py::handle& v) { *site = py::reinterpret_borrow<py::object>(v); })
      .Number("height_m", height_m)
      .Text("archive", &r->archive)
      .Texts("sessions", &r->sessions)
      .Flag("ideal_stand", &r->ideal_stand)
      .Number("tolerance", &r->tolerance)
      .Integer("max_iterations", &r->max_iterations)
      .Flag("estimate_passport", &r->estimate_passport)
      .Flag("fit_wh", &r->fit_wh)
      .Text("loss", &r->loss)
      .Number("loss_scale", &r->loss_scale)
      .Flag("allow_unobservable", &r->allow_unobservable)
      .Path("spec", &r->spec);
  AddFitKeywords(&k, &r->fit);
  return k;
}

py::object Solve(const py::object& measurements, const py::object& lat_deg,
                 const std::string& method, const py::object& passport, const py::object& json,
                 const py::kwargs& kwargs) {
  app::SolveRequest r;
  py::object site = py::none();
  double height_m = 0.0;
  SolveKeywords(&r, &site, &height_m).Apply(kwargs);
  r.method = method;
  r.json = OptionalPath(json, "json");
  if (!measurements.is_none()) AddMeasurements(measurements, &r.measurements, &r.measurement_sets);
  SetSite(lat_deg, height_m, site, &r.site, &r.site_value);
  SetPassport(passport, &r.passport, &r.passport_value, &r.passport_source);
  app::SolveOutcome out;
  {
    py::gil_scoped_release release;  // the fit runs in C++ only
    out = app::Solve(r);
  }
  return ToPython(ToJson(out.result));
}

}  // namespace

void BindSolve(py::module_& m) {
  app::SolveRequest r;
  py::object site;
  double height_m = 0;
  const std::string doc =
      "dtgcal solve: estimate the gyro's parameters from measurements (a dtg-measurements/1 "
      "file, a dict of numpy columns named as its columns, or a list of them: one joint fit) at "
      "lat_deg (or site); method analytic, iterative or joint; passport: a dtg-stand-passport/1 "
      "file or dict. Returns the dtg-calibration/1 result as a dict (and writes it to json when "
      "given); with spec (a dtg-gyro-spec/1 file) a value outside a plausible range raises "
      "dtgcal.Error fit.implausible instead. Keywords, as `dtgcal solve --help` with - written "
      "_: " +
      SolveKeywords(&r, &site, &height_m).Names() + ".";
  m.def("solve", &Solve, py::arg("measurements") = py::none(), py::arg("lat_deg") = py::none(),
        py::arg("method") = "analytic", py::arg("passport") = py::none(),
        py::arg("json") = py::none(), doc.c_str());
}

}  // namespace dtg::python
