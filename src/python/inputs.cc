#include "inputs.h"

#include <cstdio>

#include "convert.h"
#include "dtg/app/site_spec.h"
#include "dtg/error.h"
#include "dtg/request_checks.h"

namespace py = pybind11;

namespace dtg::python {

void SetSite(const py::handle& lat_deg, double height_m, const py::handle& site,
             app::SiteSpec* spec, std::optional<Site>* value) {
  spec->height_m = height_m;
  if (py::isinstance<py::str>(lat_deg)) {
    spec->latitude_text = lat_deg.cast<std::string>();
  } else if (!lat_deg.is_none()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", lat_deg.cast<double>());
    spec->latitude_text = buf;
  }
  if (site.is_none()) return;
  CheckExclusive("request.site", "lat_deg", !lat_deg.is_none(), "site", true);
  std::string text;
  if (const auto path = PathOrText(site, "site", &text))
    spec->site_file = *path;
  else
    *value = ParseSiteYaml(BlockYaml(text), "<site dict>");
}

Site SiteArg(const py::handle& lat_deg, double height_m, const py::handle& site) {
  app::SiteSpec spec;
  std::optional<Site> value;
  SetSite(lat_deg, height_m, site, &spec, &value);
  return value ? *value : spec.Resolve();  // neither given: request.site, as in every front end
}

void SetPassport(const py::handle& passport, std::string* path, std::optional<StandPassport>* value,
                 std::string* source) {
  if (passport.is_none()) return;
  std::string text;
  if (const auto p = PathOrText(passport, "passport", &text)) {
    *path = *p;
    return;
  }
  *source = "<passport dict>";
  *value = ParsePassportJson(text, "<passport dict>");
}

void SetPlan(const py::handle& plan, const char* what, std::string* path,
             std::optional<TestPlan>* value) {
  if (plan.is_none()) return;
  std::string text;
  if (const auto p = PathOrText(plan, what, &text))
    *path = *p;
  else
    *value = ParseTestPlanYaml(BlockYaml(text), "<plan dict>");
}

void SetGyro(const py::handle& gyro, std::string* path,
             std::optional<sim::GyroDescription>* value) {
  if (gyro.is_none()) return;
  std::string text;
  if (const auto p = PathOrText(gyro, "gyro", &text))
    *path = *p;
  else
    *value = sim::ParseGyroDescriptionYaml(BlockYaml(text), "<gyro dict>");
}

void AddMeasurements(const py::handle& measurements, std::vector<std::string>* files,
                     std::vector<NamedSet>* sets) {
  if (py::isinstance<py::list>(measurements) || py::isinstance<py::tuple>(measurements)) {
    for (const py::handle& m : measurements) AddMeasurements(m, files, sets);
    return;
  }
  if (py::isinstance<py::dict>(measurements)) {
    const std::string name = "dict" + std::to_string(sets->size() + 1);
    sets->push_back(
        {name, ParseMeasurementsCsv(ColumnsCsv(measurements.cast<py::dict>(), "measurements"),
                                    "<measurements dict>")});
    return;
  }
  std::string unused;
  files->push_back(*PathOrText(measurements, "measurements", &unused));
}

void AddFitKeywords(Keywords* k, app::FitRequest* fit) {
  k->Number("consistency_alpha", &fit->consistency_alpha)
      .Flag("accept_inconsistent", &fit->accept_inconsistent)
      .Flag("accept_prior_conflict", &fit->accept_prior_conflict)
      .OptionalNumber("drift_walk_deg_h_rth", &fit->drift_walk_deg_h_rth)
      .OptionalNumber("level_prior_arcsec", &fit->level_prior_arcsec)
      .OptionalNumber("azimuth_prior_arcsec", &fit->azimuth_prior_arcsec)
      .Integer("threads", &fit->threads);
}

MeasurementSet MeasurementsArg(const py::handle& measurements) {
  if (py::isinstance<py::dict>(measurements))
    return ParseMeasurementsCsv(ColumnsCsv(measurements.cast<py::dict>(), "measurements"),
                                "<measurements dict>");
  std::string unused;
  return ReadMeasurementsCsv(*PathOrText(measurements, "measurements", &unused));
}

}  // namespace dtg::python
