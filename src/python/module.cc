// The extension module dtgcal._dtgcal; dtgcal/__init__.py re-exports it (docs/python.md).
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "dtg/app/version.h"

PYBIND11_MODULE(_dtgcal, m) {
  m.doc() = "dtgcal: calibration of dynamically tuned gyroscopes (docs/python.md)";
  m.attr("software_version") = dtg::app::kSoftwareVersion;
  dtg::python::BindErrors(m);
  dtg::python::BindModel(m);
  dtg::python::BindMeasurements(m);
  dtg::python::BindSolve(m);
  dtg::python::BindSimulate(m);
  dtg::python::BindPlan(m);
  dtg::python::BindStudy(m);
  dtg::python::BindArchive(m);
  dtg::python::BindPassport(m);
  dtg::python::BindEquipment(m);
  dtg::python::BindAllan(m);
  dtg::python::BindCompensation(m);
  dtg::python::BindDocuments(m);
  dtg::python::BindCertify(m);
  dtg::python::BindReport(m);
}
