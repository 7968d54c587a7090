// dtgcal.allan: `dtgcal allan` through the same workflow (dtg/app/allan.h over dtg_allan's
// request, whose fields are the keywords): samples as a numpy array at rate_hz, a raw-samples
// CSV, or a session of an archive; returns the dtg-allan/1 document as a dict, each curve's points
// as numpy columns (and writes it to `json`, Kalibr's imu.yaml to `kalibr`, the figure to
// `plot`). dtgcal.oadev: one series in AllanTools' (taus, adev, adev_error, n) shape.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "dtg/allan/allan_run.h"
#include "dtg/app/allan.h"
#include "dtg/error.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An (N,) or (N, 2) array of currents (mA; columns Jx, Jy): one column is axis x alone.
allan::SampleSeries ArraySeries(const Array& a) {
  if (a.ndim() != 1 && !(a.ndim() == 2 && (a.shape(1) == 1 || a.shape(1) == 2)))
    ThrowBadField("request.samples",
                  RequestField("samples") +
                      " must be an array of shape (N,) or (N, 2) (Jx, Jy in mA), not of " +
                      std::to_string(a.ndim()) + " dimension(s)" +
                      (a.ndim() == 2 ? " with " + std::to_string(a.shape(1)) + " columns" : ""),
                  {"samples", "", "(N,) or (N, 2)", "mA", {}});
  const py::ssize_t n = a.shape(0), cols = a.ndim() == 1 ? 1 : a.shape(1);
  allan::SampleSeries s;
  const double* d = a.data();
  s.Jx_mA.reserve(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) s.Jx_mA.push_back(d[i * cols]);
  if (cols == 2)
    for (py::ssize_t i = 0; i < n; ++i) s.Jy_mA.push_back(d[i * cols + 1]);
  return s;
}

// The keywords of dtgcal.allan beside samples and rate_hz, each filling one request field.
Keywords AllanKeywords(allan::AllanRequest* r) {
  Keywords k;
  k.Text("session", &r->session)
      .Texts("positions", &r->positions)
      .Text("taus", &r->taus)
      .Custom("calibration",
              [r](const py::handle& v) {
                std::string text;
                if (const std::optional<std::string> path = PathOrText(v, "calibration", &text)) {
                  r->calibration = *path;
                } else {
                  r->calibration_json = nlohmann::json::parse(text);
                  r->calibration_name = "calibration (dict)";
                }
              })
      .Text("unit", &r->unit)
      .Path("json", &r->json)
      .Path("kalibr", &r->kalibr)
      .Path("plot", &r->plot);
  return k;
}

py::object Allan(const py::object& samples, const py::object& rate_hz, const py::kwargs& kwargs) {
  allan::AllanRequest r;
  AllanKeywords(&r).Apply(kwargs);
  py::dict positional;
  positional["rate_hz"] = rate_hz;
  Keywords().OptionalNumber("rate_hz", &r.rate_hz).Apply(py::kwargs(positional));
  if (py::isinstance<py::array>(samples) || py::isinstance<py::list>(samples))
    r.series = ArraySeries(samples.cast<Array>());
  else
    r.samples = OptionalPath(samples, "samples");
  nlohmann::ordered_json doc;
  {
    py::gil_scoped_release release;  // reading and the analysis run in C++ only
    doc = app::Allan(r).run.Json();
  }
  return ToPython(doc);
}

// AllanTools' oadev(data, rate, data_type="freq", taus=...) -> (taus, adev, adev_error, n) of one
// rate series, through the same workflow: adev_error as AllanTools writes it, adev / sqrt(n).
py::tuple Oadev(const py::object& samples, const py::object& rate_hz, const py::kwargs& kwargs) {
  allan::AllanRequest r;
  Keywords().Text("taus", &r.taus).Apply(kwargs);
  py::dict positional;
  positional["rate_hz"] = rate_hz;
  Keywords().OptionalNumber("rate_hz", &r.rate_hz).Apply(py::kwargs(positional));
  const Array a = samples.cast<Array>();
  if (a.ndim() != 1)
    ThrowBadField("request.samples",
                  RequestField("samples") + " must be one series, an array of shape (N,), not of " +
                      std::to_string(a.ndim()) + " dimensions (allan() analyses (N, 2))",
                  {"samples", "", "(N,)", "", {}});
  r.series = ArraySeries(a);
  std::vector<allan::AllanPoint> points;
  {
    py::gil_scoped_release release;
    points = app::Allan(r).run.series.front().points;
  }
  const auto n = static_cast<py::ssize_t>(points.size());
  py::array_t<double> taus(n), adev(n), error(n);
  py::array_t<std::int64_t> terms(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const allan::AllanPoint& p = points[static_cast<std::size_t>(i)];
    taus.mutable_at(i) = p.tau_s;
    adev.mutable_at(i) = p.adev;
    error.mutable_at(i) = p.adev / std::sqrt(static_cast<double>(p.terms));
    terms.mutable_at(i) = p.terms;
  }
  return py::make_tuple(taus, adev, error, terms);
}

}  // namespace

void BindAllan(py::module_& m) {
  allan::AllanRequest r;
  const std::string doc =
      "dtgcal allan: overlapping Allan deviation with Greenhall-Riley confidence intervals and "
      "the IEEE 952 noise terms. samples: a numpy array of currents (mA), shape (N,) or (N, 2) "
      "(Jx, Jy), sampled at rate_hz; or a raw-samples CSV path; or an archive path with "
      "session=NAME. taus: octave, decade or all. calibration: a dtg-calibration/1 result "
      "(path or dict) whose K gives deg/h; unit='deg/h' on a session takes its stored result. "
      "Returns the dtg-allan/1 document as a dict, each curve's points as numpy columns (tau_s, "
      "adev, ci68 (N, 2), ...; as_document() gives the JSON's records), the terms also in "
      "datasheet units for deg/h, and the pooled curve of each axis (written to json when given; "
      "Kalibr's imu.yaml to kalibr; the figure to plot.svg and plot.png when plot is given). "
      "Keywords, as `dtgcal allan --help` with - "
      "written _: " +
      AllanKeywords(&r).Names() + ".";
  m.def("allan", &Allan, py::arg("samples"), py::arg("rate_hz") = py::none(), doc.c_str());
  m.def("oadev", &Oadev, py::arg("samples"), py::arg("rate_hz") = py::none(),
        "The overlapping Allan deviation of one rate series in AllanTools' shape: (taus, adev, "
        "adev_error, n) numpy arrays, as allantools.oadev(samples, rate=rate_hz, "
        "data_type='freq') returns them (adev_error = adev / sqrt(n), AllanTools' estimate; the "
        "Greenhall-Riley intervals are allan()'s ci68 and ci95). samples: shape (N,). Keyword: "
        "taus (octave, decade or all).");
}

}  // namespace dtg::python
