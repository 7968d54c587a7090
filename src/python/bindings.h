// One Bind* per concept, each in its bind_*.cc; module.cc calls them in order. A concept being
// added to the libraries (passport estimation, plan optimisation, Allan deviation) gets its own
// bind_<concept>.cc the same way: arguments as paths or dicts (inputs.h), the work with the GIL
// released, the result as the command's JSON document (convert.h).
#pragma once

#include <pybind11/pybind11.h>

namespace dtg::python {

void BindErrors(pybind11::module_& m);  // first: the others' errors map to dtgcal.Error
void BindModel(pybind11::module_& m);
void BindMeasurements(pybind11::module_& m);
void BindSolve(pybind11::module_& m);
void BindSimulate(pybind11::module_& m);
void BindPlan(pybind11::module_& m);
void BindStudy(pybind11::module_& m);
void BindArchive(pybind11::module_& m);
void BindPassport(pybind11::module_& m);
void BindAllan(pybind11::module_& m);
void BindCompensation(pybind11::module_& m);  // apply, coefficients
void BindDocuments(pybind11::module_& m);     // as_document
void BindCertify(pybind11::module_& m);
void BindReport(pybind11::module_& m);  // report, history

}  // namespace dtg::python
