// dtgcal.Error: every dtg::Error raised below the bindings, with the contract's kind (the exit
// status dtgcal would give: 2 bad input, 3 the data cannot answer, 4 hardware) and id, and the
// reason callers steer by (studies count them) instead of matching ids.
#include <pybind11/pybind11.h>

#include <cstdlib>
#include <string>

#include "bindings.h"
#include "dtg/error.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

// A request field in Python's words: the keyword, with a value as Python writes it.
std::string Keyword(const FieldRef& ref) {
  if (ref.field.empty()) return "the argument";  // dtg::InputField: the one naming that file
  if (ref.value.empty()) return ref.field;
  if (ref.value == "true") return ref.field + "=True";
  if (ref.value == "false") return ref.field + "=False";
  char* end = nullptr;
  std::strtod(ref.value.c_str(), &end);
  if (end && *end == '\0') return ref.field + "=" + ref.value;  // a number
  return ref.field + "='" + ref.value + "'";
}

const char* ReasonName(Reason reason) {
  switch (reason) {
    case Reason::kSingular:
      return "singular";
    case Reason::kDiverged:
      return "diverged";
    case Reason::kUnobservable:
      return "unobservable";
    case Reason::kInconsistent:
      return "inconsistent";
    default:
      return nullptr;
  }
}

}  // namespace

void BindErrors(py::module_& m) {
  // Created once and kept for the life of the process, as the translator below refers to it.
  static PyObject* const error_type = PyErr_NewExceptionWithDoc(
      "dtgcal.Error",
      "A dtgcal failure. kind: the exit status dtgcal would give (2 bad input, 3 the data "
      "cannot answer, 4 hardware or link); id: the stable error id (docs/cli.md); reason: "
      "singular, diverged, unobservable, inconsistent or None.",
      PyExc_Exception, nullptr);
  m.attr("Error") = py::handle(error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object exc = py::reinterpret_borrow<py::object>(error_type)(e.Render(Keyword));
      exc.attr("kind") = e.exit_code();
      exc.attr("id") = e.id();
      // The facts, for callers that steer by them: the keyword at fault, its value, what is
      // allowed and the unit (None when the error is not about one argument), and the remedies.
      const ErrorFacts& f = e.facts();
      auto text = [](const std::string& s) {
        return s.empty() ? py::object(py::none()) : py::object(py::str(s));
      };
      exc.attr("field") = text(f.field);
      exc.attr("value") = text(f.value);
      exc.attr("allowed") = text(f.allowed);
      exc.attr("unit") = text(f.unit);
      py::list remedies;
      for (const Remedy& r : f.remedies) remedies.append(Keyword(r));
      exc.attr("remedies") = remedies;
      const char* reason = ReasonName(e.reason());
      exc.attr("reason") = reason ? py::object(py::str(reason)) : py::object(py::none());
      if (e.reason() == Reason::kDiverged) {
        exc.attr("iterations") = e.iteration_state().iterations;
        exc.attr("spectral_radius") = e.iteration_state().spectral_radius;
      }
      PyErr_SetObject(error_type, exc.ptr());
    }
  });
}

}  // namespace dtg::python
