// dtgcal.simulate: the simulate workflow (dtg/app/simulate.h, the static generator): the
// measurements as a dict of numpy columns, the truth (dtg-sim-truth/1) and, on request, every
// current sample; the same seed gives the same numbers as `dtgcal simulate`. The request's
// fields are the keywords.
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/simulate.h"
#include "inputs.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

// The keywords of dtgcal.simulate beside its positional arguments.
Keywords SimulateKeywords(app::SimulateRequest* r, py::object* site, double* height_m) {
  Keywords k;
  k.Custom("site", [site](const py::handle& v) { *site = py::reinterpret_borrow<py::object>(v); })
      .Number("height_m", height_m)
      .OptionalText("gyro_id", &r->gyro_id)
      .Path("csv", &r->csv)
      .Path("truth_json", &r->truth_json)
      .Path("samples_out", &r->samples_out);
  return k;
}

py::dict Simulate(const py::object& plan, const py::object& gyro, const py::object& lat_deg,
                  const py::object& passport, std::uint64_t seed, const std::string& level,
                  bool samples, const py::kwargs& kwargs) {
  app::SimulateRequest r;
  py::object site = py::none();
  double height_m = 0.0;
  SimulateKeywords(&r, &site, &height_m).Apply(kwargs);
  r.seed = seed;
  r.level = level;
  r.samples = samples || !r.samples_out.empty();  // returned too, as before
  r.made_by = "dtgcal.simulate";
  SetPlan(plan, "plan", &r.plan, &r.plan_value);
  SetGyro(gyro, &r.gyro, &r.gyro_value);
  SetSite(lat_deg, height_m, site, &r.site, &r.site_value);
  SetPassport(passport, &r.passport, &r.passport_value, &r.passport_source);
  app::SimulateOutcome out;
  {
    py::gil_scoped_release release;
    out = app::Simulate(r);
  }
  py::dict d;
  d["measurements"] = CsvColumns(out.measurements_csv);
  d["truth"] = ToPython(out.truth);
  if (r.samples) d["samples"] = CsvColumns(out.samples_csv);
  return d;
}

}  // namespace

void BindSimulate(py::module_& m) {
  app::SimulateRequest r;
  py::object site;
  double height_m = 0;
  const std::string doc =
      "dtgcal simulate: synthetic measurements of a simulated gyro (plan: dtg-test-plan/1 "
      "file or dict; gyro: gyro description file or dict) on a stand (passport). Returns "
      "{'measurements': dict of numpy columns, 'truth': dtg-sim-truth/1 dict, and with "
      "samples=True 'samples': columns start, position, t_s, Jx_mA, Jy_mA}; csv, truth_json "
      "and samples_out also write the files. Keywords: " +
      SimulateKeywords(&r, &site, &height_m).Names() + ".";
  m.def("simulate", &Simulate, py::arg("plan"), py::arg("gyro"), py::arg("lat_deg") = py::none(),
        py::arg("passport") = py::none(), py::arg("seed") = 1, py::arg("level") = "samples",
        py::arg("samples") = false, doc.c_str());
}

}  // namespace dtg::python
