// The inputs of the commands as Python arguments: each a file path, as on the command line, or
// a dict with the file's keys (a dict of numpy columns for measurements), read by the same
// readers so that both are validated alike and raise the same dtgcal.Error ids.
#pragma once

#include <pybind11/pybind11.h>

#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/site.h"

namespace dtg::python {

// lat_deg (a number, or DMS text) with height_m, or site (a site file or a dict with
// latitude_deg, height_m, g_mps2): exactly one of lat_deg and site.
Site SiteArg(const pybind11::handle& lat_deg, double height_m, const pybind11::handle& site);
// A passport file (JSON, or a kinematic stand truth .yaml) or a dict of the JSON's keys; None: the
// ideal stand. `source` gets the name messages use (the path, or "<passport dict>").
StandPassport PassportArg(const pybind11::handle& passport, std::string* source = nullptr);
TestPlan PlanArg(const pybind11::handle& plan);
sim::GyroDescription GyroArg(const pybind11::handle& gyro);
MeasurementSet MeasurementsArg(const pybind11::handle& measurements);

}  // namespace dtg::python
