// dtgcal.as_document: a result as the Python functions return it (numpy matrices and columns,
// math.inf) back to its JSON document as plain Python, the one `dtgcal ... --json` writes and
// json.load reads (docs/python.md, Conventions); the functions taking a document (a dict) read
// it the same way.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "convert.h"

namespace py = pybind11;

namespace dtg::python {

void BindDocuments(py::module_& m) {
  m.def(
      "as_document",
      [](const py::handle& object) { return PlainPython(DocumentOf(object, "as_document")); },
      py::arg("result"),
      "The JSON document of a result as plain Python (lists for numpy arrays, records for point "
      "columns, 'inf' for an infinite dof): what `dtgcal ... --json` writes, for json.dump.");
}

}  // namespace dtg::python
