// One Bind* per concept, each in its bind_*.cc; module.cc calls them in order. A concept being
// added to the libraries (passport estimation, plan optimisation, Allan deviation) gets its own
// bind_<concept>.cc the same way: arguments as paths or dicts (inputs.h), the work with the GIL
// released, the result as the command's JSON document (convert.h).
#pragma once

#include <pybind11/pybind11.h>

#include <string>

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
void BindEquipment(pybind11::module_& m);  // add_gyro, add_stand, add_instrument, equipment
void BindAllan(pybind11::module_& m);
void BindCompensation(pybind11::module_& m);  // apply, coefficients
void BindDocuments(pybind11::module_& m);     // as_document
void BindCertify(pybind11::module_& m);
void BindReport(pybind11::module_& m);  // report, history

// The equipment register's listing (bind_equipment.cc), also Archive.equipment: the archive's
// path and the keywords (today), and its docstring.
pybind11::dict EquipmentDict(const std::string& archive, const pybind11::kwargs& kwargs);
std::string EquipmentListDoc();

}  // namespace dtg::python
