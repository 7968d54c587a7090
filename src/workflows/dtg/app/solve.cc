#include "dtg/app/solve.h"

#include <utility>

#include "dtg/app/gyro_spec.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/plausibility.h"
#include "dtg/app/session_passport.h"
#include "dtg/app/session_sets.h"
#include "dtg/app/session_site.h"
#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/measurements.h"

namespace dtg::app {

namespace {

bool SiteGiven(const SolveRequest& r) {
  return r.site_value || !r.site.latitude_text.empty() || !r.site.site_file.empty();
}

Site RequestSite(const SolveRequest& r) { return r.site_value ? *r.site_value : r.site.Resolve(); }

JointLoss LossOf(const std::string& name) {
  return name == "huber"    ? JointLoss::kHuber
         : name == "cauchy" ? JointLoss::kCauchy
                            : JointLoss::kNone;
}

}  // namespace

void SolveRequest::Validate() const {
  std::vector<NamedPath> inputs = {
      {"passport", passport}, {"site", site.site_file}, {"archive", archive}, {"spec", spec}};
  for (const std::string& m : measurements) inputs.push_back({"measurements", m});
  CheckOutputPaths(inputs, {{"json", json}});
  if (measurements.empty() && measurement_sets.empty() && sessions.empty())
    ThrowBadField("request.inputs",
                  "solve needs " + RequestField("measurements") + " or " + RequestField("archive") +
                      " with " + RequestField("sessions"),
                  {"measurements", "", "", "", {}});
  CheckNeeds("request.archive", "sessions", !sessions.empty(), {{"archive", ""}}, !archive.empty());
  CheckNeeds("request.sessions", "archive", !archive.empty(), {{"sessions", ""}},
             !sessions.empty());
  CheckExclusive("request.passport", "ideal_stand", ideal_stand, "passport",
                 !passport.empty() || passport_value.has_value());
  CheckExclusive("request.site", "lat_deg", !site.latitude_text.empty(), "site",
                 !site.site_file.empty() || site_value.has_value());
  CheckOneOf("request.method", "method", method, {"analytic", "iterative", "joint"});
  CheckOneOf("request.loss", "loss", loss, {"none", "huber", "cauchy"});
  const bool joint = method == "joint";
  CheckNeeds("request.joint-only", "estimate_passport", estimate_passport, {{"method", "joint"}},
             joint);
  CheckNeeds("request.joint-only", "fit_wh", fit_wh, {{"method", "joint"}}, joint);
  CheckNeeds("request.joint-only", "loss", loss != "none", {{"method", "joint"}}, joint);
  CheckNeeds("request.joint-only", "allow_unobservable", allow_unobservable, {{"method", "joint"}},
             joint);
  const std::size_t sources = measurements.size() + measurement_sets.size() + sessions.size();
  if (sources > 1 && !joint)
    ThrowBadField("request.joint-only",
                  "several measurement files or sessions are one joint fit: " +
                      RequestField("method", "joint"),
                  {"method", method, "joint", "", {{"method", "joint"}}});
  CheckNeeds("request.prior",
             fit.level_prior_arcsec ? "level_prior_arcsec" : "azimuth_prior_arcsec",
             fit.HasPriors(), {{"estimate_passport", "true"}}, estimate_passport);
  IterativeOptions iterative;
  iterative.tolerance = tolerance;
  iterative.max_iterations = max_iterations;
  iterative.Validate();
  CheckInRange("request.loss_scale", "loss_scale", loss_scale, kLossScaleRange, "sigma");
  fit.Validate();
}

SolveOutcome Solve(const SolveRequest& r) {
  r.Validate();
  // The specification first: a bad one is the request's mistake, found before the fit's work.
  std::optional<GyroSpec> spec;
  if (!r.spec.empty()) spec = ReadGyroSpec(r.spec);
  SolveOutcome out;
  ArchivedSets archived;
  if (!r.sessions.empty())
    archived = LoadArchivedSessions(
        r.archive, r.sessions, SiteGiven(r) ? std::optional<Site>(RequestSite(r)) : std::nullopt);
  const Site site = archived.site ? *archived.site : RequestSite(r);
  std::vector<NamedSet> sets;
  for (const std::string& m : r.measurements)
    sets.push_back({SourceStem(m), ReadMeasurementsCsv(m)});
  for (const NamedSet& s : r.measurement_sets) sets.push_back(s);
  for (NamedSet& s : archived.sets) sets.push_back(std::move(s));
  const MeasurementSet set = MergeMeasurementSets(std::move(sets));

  // Archived sessions: the passport given, else the stand's current one in the archive.
  PassportChoice choice;
  if (!r.sessions.empty()) {
    hw::Archive archive(r.archive, hw::OpenMode::kReadOnly);
    choice = ChoosePassport(archive, r.archive, archived.stand, r.passport, r.ideal_stand);
    if (choice.used && choice.used->version) out.notes.push_back(choice.source);
  } else if (!r.passport.empty()) {
    choice = PassportFileChoice(r.passport);  // the result names it (and any prior conflict)
  }
  if (r.passport_value) {
    choice.passport = *r.passport_value;
    choice.source = r.passport_source;
  }
  StandPassport passport =
      PassportForFit(choice.passport, StandStopsOf(set), r.estimate_passport, choice.source);
  if (r.fit.HasPriors()) passport = r.fit.WithPriors(passport, set);

  CalibrationOptions options;
  options.method = *MethodFromName(r.method);
  options.iterative.tolerance = r.tolerance;
  options.iterative.max_iterations = r.max_iterations;
  options.joint.estimate_passport = r.estimate_passport;
  options.joint.fit_wh = r.fit_wh;
  options.joint.loss = LossOf(r.loss);
  options.joint.loss_scale = r.loss_scale;
  options.joint.allow_unobservable = r.allow_unobservable;
  r.fit.ApplyTo(&options);
  // The walk not given: the sim sessions' gyro's, as certify takes it; archive sessions of a
  // real stand (or the emulator) have no gyro description, so the walk is estimated from their
  // rows and the result says so (never a silent 0); files: 0, as given.
  if (!r.fit.drift_walk_deg_h_rth) {
    options.drift_walk_deg_h_rth = archived.simulated_drift_walk_deg_h_rth;
    if (!r.sessions.empty())
      options.drift_walk_source = archived.simulated_drift_walk_deg_h_rth > 0
                                      ? DriftWalkSource::kGyroDescription
                                      : DriftWalkSource::kEstimated;
  }
  out.result = Calibrate(set, passport, site, options);
  out.result.site = ResultSiteOf(site);
  if (!r.sessions.empty()) {
    out.result.provenance.archive = r.archive;
    out.result.provenance.sessions = archived.names;
  }
  out.result.provenance.passport = choice.used;
  if (spec) CheckPlausible(out.result, *spec, "spec");
  if (!r.json.empty()) WriteCalibrationJson(r.json, out.result);
  return out;
}

}  // namespace dtg::app
