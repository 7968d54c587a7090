// The inputs of the commands as Python arguments: each a file path, as on the command line, or
// a dict with the file's keys (a dict of numpy columns for measurements), read by the same
// readers so that both are validated alike and raise the same dtgcal.Error ids.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "dtg/app/fit_request.h"
#include "dtg/app/site_spec.h"
#include "dtg/measurement_merge.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/site.h"
#include "keywords.h"

namespace dtg::python {

// lat_deg (a number, or DMS text) with height_m, or site (a site file or a dict with
// latitude_deg, height_m, g_mps2): exactly one of lat_deg and site.
Site SiteArg(const pybind11::handle& lat_deg, double height_m, const pybind11::handle& site);
// Measurements (a path or a dict of columns) read into a set: read_measurements and
// write_measurements, which convert a file and are no workflow.
MeasurementSet MeasurementsArg(const pybind11::handle& measurements);

// The same inputs into a workflow's request (dtg/app/*.h): a path stays a path (the workflow
// reads it, and checks outputs against it), a dict is read here into a value.
//   measurements: a path, a dict of columns, or a list of them (one joint fit)
void AddMeasurements(const pybind11::handle& measurements, std::vector<std::string>* files,
                     std::vector<NamedSet>* sets);
//   lat_deg (number or DMS text) with height_m, or site (a path or a dict)
void SetSite(const pybind11::handle& lat_deg, double height_m, const pybind11::handle& site,
             app::SiteSpec* spec, std::optional<Site>* value);
//   passport: a path, a dict, or None (the workflow's default)
void SetPassport(const pybind11::handle& passport, std::string* path,
                 std::optional<StandPassport>* value, std::string* source);
//   plan, gyro: a path or a dict (None: left as they are, the workflow's default)
//   (`what` names the keyword in errors)
void SetPlan(const pybind11::handle& plan, const char* what, std::string* path,
             std::optional<TestPlan>* value);
void SetGyro(const pybind11::handle& gyro, std::string* path,
             std::optional<sim::GyroDescription>* value);
// The keywords of the fit every fitting workflow shares (dtg/app/fit_request.h).
void AddFitKeywords(Keywords* keywords, app::FitRequest* fit);

}  // namespace dtg::python
