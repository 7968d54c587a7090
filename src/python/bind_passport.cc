// dtgcal.estimate_passport: `dtgcal passport estimate`: one joint fit over measurement files and
// archive sessions, returning the dtg-stand-passport/1 document (values, sigmas, covariance,
// provenance) as a dict, and writing it to `out` when given.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/passport_estimate.h"
#include "dtg/error.h"
#include "dtg/passport.h"
#include "dtg/passport_priors.h"
#include "inputs.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

Keywords PassportKeywords(app::PassportEstimateRequest* r, py::object* site, double* height_m) {
  Keywords k;
  k.Custom("site", [site](const py::handle& v) { *site = py::reinterpret_borrow<py::object>(v); })
      .Number("height_m", height_m)
      .Text("archive", &r->archive)
      .Texts("sessions", &r->sessions)
      .Text("stand", &r->stand)
      .Text("model", &r->model)
      .OptionalNumber("unvisited_index_sigma_arcsec", &r->unvisited_index_sigma_arcsec)
      .OptionalNumber("gauge_prior_arcsec", &r->gauge_prior_arcsec)
      .Path("out", &r->out)
      .Flag("store", &r->store);
  AddFitKeywords(&k, &r->fit);
  return k;
}

py::dict EstimatePassport(const std::vector<std::string>& measurements, const py::object& lat_deg,
                          const py::kwargs& kwargs) {
  app::PassportEstimateRequest r;
  py::object site = py::none();
  double height_m = 0.0;
  PassportKeywords(&r, &site, &height_m).Apply(kwargs);
  r.files = measurements;
  SetSite(lat_deg, height_m, site, &r.site_spec, &r.site);
  std::string text;
  {
    py::gil_scoped_release release;
    text = FormatPassportJson(app::EstimatePassport(r).passport);
  }
  return ToPython(nlohmann::ordered_json::parse(text));
}

}  // namespace

void BindPassport(py::module_& m) {
  app::PassportEstimateRequest r;
  py::object site;
  double height_m = 0;
  const std::string doc =
      "dtgcal passport estimate: the stand's passport from one joint fit over measurement files "
      "(paths) and archive sessions (archive=, sessions=), as the dtg-stand-passport/1 dict "
      "(angles deg, covariance deg^2); written to `out` and/or stored (store=True) when given. "
      "Priors in arcsec. Keywords: " +
      PassportKeywords(&r, &site, &height_m).Names() + ".";
  m.def("estimate_passport", &EstimatePassport,
        py::arg("measurements") = std::vector<std::string>{}, py::arg("lat_deg") = py::none(),
        doc.c_str());
}

}  // namespace dtg::python
