#include "dtg/app/simulate.h"

#include "dtg/app/output_paths.h"
#include "dtg/app/session_site.h"
#include "dtg/error.h"
#include "dtg/measurements.h"
#include "dtg/output_set.h"
#include "dtg/request_checks.h"
#include "dtg/sim/truth_json.h"

namespace dtg::app {

namespace {

sim::StaticSimulationOptions SimulationOptions(const SimulateRequest& r) {
  sim::StaticSimulationOptions o;
  o.level = r.level == "means" ? sim::StaticSimulationOptions::Level::kMeans
                               : sim::StaticSimulationOptions::Level::kSamples;
  o.keep_samples = r.samples || !r.samples_out.empty();
  return o;
}

}  // namespace

void SimulateRequest::Validate() const {
  CheckOutputPaths(
      {{"plan", plan}, {"gyro", gyro}, {"passport", passport}, {"site", site.site_file}},
      {{"csv", csv}, {"truth_json", truth_json}, {"samples_out", samples_out}});
  if (plan.empty() && !plan_value)
    ThrowBadField("request.plan", "simulate needs a test plan (" + RequestField("plan") + ")",
                  {"plan", "", "", "", {}});
  if (gyro.empty() && !gyro_value)
    ThrowBadField("request.gyro",
                  "simulate needs a gyro description (" + RequestField("gyro") + ")",
                  {"gyro", "", "", "", {}});
  if (gyro_id && (gyro_id->empty() || gyro_id->find_first_of(",\"\r\n") != std::string::npos))
    ThrowBadField("request.gyro_id",
                  RequestField("gyro_id") + " '" + *gyro_id +
                      "': an id is one non-empty CSV field (no comma, quote or line break)",
                  {"gyro_id", *gyro_id, "", "", {}});
  CheckExclusive("request.site", "lat_deg", !site.latitude_text.empty(), "site",
                 !site.site_file.empty() || site_value.has_value());
  CheckOneOf("request.level", "level", level, {"samples", "means"});
  CheckNeeds("request.level", "samples_out", !samples_out.empty(), {{"level", "samples"}},
             level == "samples");
  SimulationOptions(*this).Validate();
}

SimulateOutcome Simulate(const SimulateRequest& r) {
  r.Validate();
  const Site site = r.site_value ? *r.site_value : r.site.Resolve();
  const TestPlan plan = r.plan_value ? *r.plan_value : ReadTestPlanYaml(r.plan);
  sim::GyroDescription gyro = r.gyro_value ? *r.gyro_value : sim::ReadGyroDescriptionYaml(r.gyro);
  if (r.gyro_id) gyro.id = *r.gyro_id;
  StandPassport passport;
  if (r.passport_value)
    passport = PassportAtPositions(*r.passport_value, StandStopsOf(plan), r.passport_source);
  else if (!r.passport.empty())
    passport = PassportAtPositions(ReadStandFile(r.passport), StandStopsOf(plan), r.passport);
  const sim::StaticSimulationOptions options = SimulationOptions(r);
  SimulateOutcome out;
  sim::NormalSource rng(r.seed);
  out.simulation = sim::SimulateStatic(plan, gyro, passport, site, rng, options);

  // The outputs are one set: all written to their temporary files, then renamed together, so that
  // a failure or a signal leaves none (dtg/output_set.h).
  const std::string comment = "simulated by " + r.made_by + ": plan " + plan.name + ", gyro " +
                              gyro.id + ", seed " + std::to_string(r.seed) + ", level " + r.level;
  out.measurements_csv = FormatMeasurementsCsv(out.simulation.measurements, comment);
  out.truth = sim::StaticTruthJson(out.simulation, r.seed, SiteJson(site));
  if (r.samples) out.samples_csv = sim::FormatSamplesCsv(out.simulation);
  OutputSet files;
  if (!r.csv.empty()) files.Add(r.csv, out.measurements_csv);
  if (!r.truth_json.empty()) files.Add(r.truth_json, out.truth.dump(2) + "\n");
  if (!r.samples_out.empty() && r.samples) files.Add(r.samples_out, out.samples_csv);
  if (!r.samples_out.empty() && !r.samples) {
    // Not kept in the outcome: formatted straight into its file, never held whole.
    OutputWriter& samples = files.Open(r.samples_out);
    sim::WriteSamplesCsv(out.simulation,
                         [&samples](std::string_view piece) { samples.Write(piece); });
  }
  files.Commit();
  return out;
}

}  // namespace dtg::app
