#include "inputs.h"

#include <cstdio>

#include "convert.h"
#include "dtg/app/site_spec.h"
#include "dtg/error.h"

namespace py = pybind11;

namespace dtg::python {

Site SiteArg(const py::handle& lat_deg, double height_m, const py::handle& site) {
  if (!site.is_none()) {
    if (!lat_deg.is_none()) ThrowBadInput("cli.site", "give lat_deg or site, not both");
    std::string text;
    if (const auto path = PathOrText(site, "site", &text)) return ReadSiteYaml(*path);
    return ParseSiteYaml(BlockYaml(text), "<site dict>");
  }
  app::SiteSpec spec;
  spec.height_m = height_m;
  if (py::isinstance<py::str>(lat_deg)) {
    spec.latitude_text = lat_deg.cast<std::string>();
  } else if (!lat_deg.is_none()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", lat_deg.cast<double>());
    spec.latitude_text = buf;
  }
  return spec.Resolve();  // neither given: cli.site, as on the command line
}

StandPassport PassportArg(const py::handle& passport, std::string* source) {
  if (source) *source = "passport";
  if (passport.is_none()) return {};
  std::string text;
  if (const auto path = PathOrText(passport, "passport", &text)) {
    if (source) *source = *path;
    return ReadStandFile(*path);  // as on the command line: a .yaml is a kinematic stand truth
  }
  if (source) *source = "<passport dict>";
  return ParsePassportJson(text, "<passport dict>");
}

TestPlan PlanArg(const py::handle& plan) {
  std::string text;
  if (const auto path = PathOrText(plan, "plan", &text)) return ReadTestPlanYaml(*path);
  return ParseTestPlanYaml(BlockYaml(text), "<plan dict>");
}

sim::GyroDescription GyroArg(const py::handle& gyro) {
  std::string text;
  if (const auto path = PathOrText(gyro, "gyro", &text)) return sim::ReadGyroDescriptionYaml(*path);
  return sim::ParseGyroDescriptionYaml(BlockYaml(text), "<gyro dict>");
}

MeasurementSet MeasurementsArg(const py::handle& measurements) {
  if (py::isinstance<py::dict>(measurements))
    return ParseMeasurementsCsv(ColumnsCsv(measurements.cast<py::dict>(), "measurements"),
                                "<measurements dict>");
  std::string unused;
  return ReadMeasurementsCsv(*PathOrText(measurements, "measurements", &unused));
}

}  // namespace dtg::python
