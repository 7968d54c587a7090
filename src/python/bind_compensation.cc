// dtgcal.apply and dtgcal.coefficients: `dtgcal apply` and `dtgcal coefficients` through the
// same workflows (dtg/app/apply.h, dtg/app/coefficients.h), whose request fields are the
// keywords. apply takes a raw-samples file or the currents as numpy arrays and returns the rates
// as numpy columns; coefficients returns the dtg-coefficients/1 document as a dict (format
// "json") or the file's text (the other formats).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/apply.h"
#include "dtg/app/coefficients.h"
#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

[[noreturn]] void WrongShape(const std::string& field, const std::string& needed) {
  ThrowBadField("request.type", RequestField(field) + " must be " + needed,
                {field, "", needed, "", {}});
}

// A number or an array of numbers, flattened (row-major).
std::vector<double> NumbersOf(const py::handle& v, const std::string& field) {
  if (py::isinstance<py::str>(v) || py::isinstance<py::bool_>(v))
    WrongShape(field, "a number or an array of numbers");
  Array a;
  try {
    a = v.cast<Array>();
  } catch (const py::cast_error&) {
    WrongShape(field, "a number or an array of numbers");
  }
  return std::vector<double>(a.data(), a.data() + a.size());
}

// The result: a path, or a dict with the file's keys (read by the result's reader).
void SetResult(const py::handle& v, app::ApplyRequest* apply, app::CoefficientsRequest* coef) {
  std::string text;
  if (const std::optional<std::string> path = PathOrText(v, "result", &text)) {
    if (apply) apply->result = *path;
    if (coef) coef->result = *path;
    return;
  }
  const CalibrationResult r = CalibrationFromJsonText(text, "result (dict)");
  if (apply) apply->result_value = r;
  if (coef) coef->result_value = r;
}

// The currents: an (N, 2) array (Jx, Jy in mA) into the request's series.
app::ApplySeries CurrentsOf(const py::handle& samples) {
  Array a;
  try {
    a = samples.cast<Array>();
  } catch (const py::cast_error&) {
    WrongShape("samples", "a raw-samples file path or an array of shape (N, 2) (Jx, Jy in mA)");
  }
  if (a.ndim() != 2 || a.shape(1) != 2)
    WrongShape("samples", "an array of shape (N, 2) (Jx, Jy in mA)");
  app::ApplySeries s;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    s.Jx_mA.push_back(a.at(i, 0));
    s.Jy_mA.push_back(a.at(i, 1));
  }
  return s;
}

// The keywords of dtgcal.apply beside result and samples. The per-sample ones (the specific
// force, the angles, the start) go to the series, which exists only for arrays of currents.
Keywords ApplyKeywords(app::ApplyRequest* r, app::ApplySeries* s) {
  auto numbers = [s](const char* name, std::vector<double> app::ApplySeries::*field) {
    return [s, name, field](const py::handle& v) { s->*field = NumbersOf(v, name); };
  };
  Keywords k;
  k.Text("gyro", &r->gyro)
      .Path("measurements", &r->measurements)
      .Path("plan", &r->plan)
      .Path("passport", &r->passport)
      .Text("w0", &r->w0)
      .Text("unit", &r->unit)
      .Path("out", &r->out)
      .Custom("specific_force_g", numbers("specific_force_g", &app::ApplySeries::n_c_g))
      .Custom("theta_deg", numbers("theta_deg", &app::ApplySeries::theta_deg))
      .Custom("phi_deg", numbers("phi_deg", &app::ApplySeries::phi_deg))
      .Custom("alpha_deg", numbers("alpha_deg", &app::ApplySeries::alpha_deg))
      .Custom("beta_deg", numbers("beta_deg", &app::ApplySeries::beta_deg))
      .Custom("gamma_deg", numbers("gamma_deg", &app::ApplySeries::gamma_deg))
      .Custom("start", [s](const py::handle& v) {
        if (py::isinstance<py::str>(v)) {
          s->start = {v.cast<std::string>()};
          return;
        }
        try {
          for (const py::handle& e : py::iter(v))
            s->start.push_back(py::str(e).cast<std::string>());
        } catch (const py::error_already_set&) {
          WrongShape("start", "a str or a sequence of str");
        }
      });
  return k;
}

py::object Apply(const py::object& result, const py::object& samples, const py::kwargs& kwargs) {
  app::ApplyRequest r;
  app::ApplySeries series;
  ApplyKeywords(&r, &series).Apply(kwargs);
  SetResult(result, &r, nullptr);
  const bool arrays = py::isinstance<py::array>(samples) || py::isinstance<py::list>(samples);
  if (arrays) {
    app::ApplySeries currents = CurrentsOf(samples);
    series.Jx_mA = std::move(currents.Jx_mA);
    series.Jy_mA = std::move(currents.Jy_mA);
    r.series = std::move(series);
  } else {
    r.samples = OptionalPath(samples, "samples");
    const bool per_sample = !series.n_c_g.empty() || !series.theta_deg.empty() ||
                            !series.phi_deg.empty() || !series.start.empty() ||
                            !series.alpha_deg.empty() || !series.beta_deg.empty() ||
                            !series.gamma_deg.empty();
    if (per_sample)
      ThrowBadField(
          "request.samples",
          "a raw-samples file carries its positions and starts: " + RequestField("measurements") +
              " or " + RequestField("plan") + " give their angles; " +
              RequestField("specific_force_g") + ", " + RequestField("theta_deg") + " and " +
              RequestField("start") + " go with currents as an array",
          {"samples", "", "", "", {}});
  }
  r.keep_rates = true;
  app::ApplyOutcome out;
  {
    py::gil_scoped_release release;  // reading and compensating run in C++ only
    out = app::Apply(r);
  }
  const bool sigma = out.covariance != ParameterCovarianceSource::kNone;
  const std::vector<std::string> names = app::RateColumnNames(r.unit, sigma);
  const app::RateColumns& c = out.rates;
  std::vector<const std::vector<double>*> numbers = {&c.t_s, &c.wx, &c.wy};
  if (sigma) numbers.insert(numbers.end(), {&c.sigma_wx, &c.sigma_wy, &c.corr_wx_wy});
  numbers.insert(numbers.end(), {&c.nx_g, &c.ny_g, &c.nz_g});
  py::dict columns;
  columns["start"] = py::array(py::cast(c.start));
  columns["position"] = py::array(py::cast(c.position));
  for (std::size_t k = 0; k < numbers.size(); ++k)  // names: start, position, then these
    columns[py::str(names[k + 2])] =
        py::array_t<double>(static_cast<py::ssize_t>(numbers[k]->size()), numbers[k]->data());
  return std::move(columns);
}

Keywords CoefficientsKeywords(app::CoefficientsRequest* r) {
  Keywords k;
  k.Text("gyro", &r->gyro)
      .Path("certificate", &r->certificate)
      .Path("allan", &r->allan)
      .Text("c_prefix", &r->c_prefix)
      .Path("out", &r->out);
  return k;
}

py::object Coefficients(const py::object& result, const std::string& format,
                        const py::kwargs& kwargs) {
  app::CoefficientsRequest r;
  CoefficientsKeywords(&r).Apply(kwargs);
  r.format = format;
  SetResult(result, nullptr, &r);
  app::CoefficientsOutcome out;
  {
    py::gil_scoped_release release;
    out = app::Coefficients(r);
  }
  if (format == "json") return ToPython(out.document);
  return py::str(out.text);
}

}  // namespace

void BindCompensation(py::module_& m) {
  app::ApplyRequest r;
  app::ApplySeries s;
  const std::string apply_doc =
      "dtgcal apply: compensated rates w = K J + w0 + Wn n + wh nz n of case x and y from raw "
      "torquer currents with a calibration result (a dtg-calibration/1 path or dict). samples: a "
      "raw-samples CSV path (then measurements= or plan= give the positions' angles, passport= "
      "their errors), or an array of shape (N, 2) of currents in mA (then specific_force_g=, "
      "shape (3,) or (N, 3) in g, or theta_deg= and phi_deg= with alpha_deg, beta_deg, gamma_deg, "
      "each a number or N values in deg; start= a str or N of them, unless w0='mean'). w0: "
      "'start' (the result's w0 of the sample's start) or 'mean' (the turn-on mean, for a new "
      "turn-on). unit: 'deg/h' or 'rad/s'. Returns the rates as a dict of numpy columns named "
      "as the rates file's (start, position, t_s, wx_deg_h, wy_deg_h, sigma_wx_deg_h, "
      "sigma_wy_deg_h, corr_wx_wy, nx_g, ny_g, nz_g; t_s is the sample's index for arrays), and "
      "writes the file to out when given. Keywords: " +
      ApplyKeywords(&r, &s).Names() + ".";
  m.def("apply", &Apply, py::arg("result"), py::arg("samples"), apply_doc.c_str());
  app::CoefficientsRequest c;
  const std::string coef_doc =
      "dtgcal coefficients: the compensation coefficients of a calibration result (path or "
      "dict): K, K^-1, Wn, wh, w0 per start with the turn-on mean and spread, their covariance, "
      "in deg/h and rad/s, and what they are valid for. format 'json' returns the "
      "dtg-coefficients/1 document as a dict; 'yaml', 'c-header' and 'kalibr' (needs allan=, a "
      "dtg-allan/1 path) return the file's text. Writes it to out when given. Keywords: " +
      CoefficientsKeywords(&c).Names() + ".";
  m.def("coefficients", &Coefficients, py::arg("result"), py::arg("format") = "json",
        coef_doc.c_str());
}

}  // namespace dtg::python
