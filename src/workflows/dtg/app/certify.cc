#include "dtg/app/certify.h"

#include <optional>
#include <vector>

#include "dtg/app/gyro_spec.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/plausibility.h"
#include "dtg/app/session_passport.h"
#include "dtg/app/session_site.h"
#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/export.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/measurements.h"
#include "dtg/output_set.h"

namespace dtg::app {

void CertifyRequest::Validate() const {
  std::vector<NamedPath> inputs = run.Inputs();
  inputs.push_back({"passport", passport_file});
  inputs.push_back({"spec_file", spec_file});
  RefuseStandardOutput("archive", run.archive, kArchiveIsNoStream);
  CheckOutputPaths(inputs, {{"archive", run.archive}, {"csv", csv_file}, {"json", json_file}});
  run.Validate();
  CheckExclusive("request.passport", "ideal_stand", ideal_stand, "passport",
                 !passport_file.empty());
  CheckOneOf("request.method", "method", method, {"analytic", "iterative", "joint"});
  fit.Validate();
}

CertifyResult Certify(CertifyRequest o, const CertifyHooks& hooks, OutputSet* outputs) {
  o.Validate();
  // The passport file is read before the stand time is spent: a file that does not parse would
  // otherwise be found after the whole session.
  std::optional<PassportChoice> given;
  if (!o.passport_file.empty()) given = PassportFileChoice(o.passport_file);
  std::optional<GyroSpec> spec;
  if (!o.spec_file.empty()) spec = ReadGyroSpec(o.spec_file);
  o.run.default_session_prefix = "certify";
  CertifyResult out;
  out.run = RunSession(o.run, hooks.run);
  out.session_name = out.run.session_name;
  if (hooks.run_finished) hooks.run_finished(out.run);
  if (out.run.outcome == RunOutcome::kInterrupted) return out;

  const std::string& name = out.session_name;
  hw::Archive archive(o.run.archive, false);
  const std::optional<hw::SessionRecord> session = archive.FindSession(name);
  const hw::ExportOptions export_options = SessionExportOptions(*session, 16, -1.0);
  const hw::ExportResult e = hw::ExportSession(archive, *session, export_options);
  // The csv and the json are one set, renamed once the result is stored: a refused solve (exit 3)
  // or a signal leaves neither (the measurements stay in the archive).
  OutputSet own_files;
  OutputSet& files = outputs ? *outputs : own_files;
  if (!o.csv_file.empty())
    files.Add(o.csv_file,
              FormatMeasurementsCsv(e.set, "dtg-measurements/1 from " + o.run.archive +
                                               ", session " + name + "\n" + e.sigma_note));
  const Site site = SessionSite(*session);
  // The passport: the file given (read above), else the stand's current version in the archive.
  const PassportChoice choice =
      given ? *given
            : ChoosePassport(archive, o.run.archive, session->stand_serial, "", o.ideal_stand);
  if (choice.used && choice.used->version && hooks.run.log)
    hooks.run.log("solve: " + choice.source);
  const StandPassport passport =
      PassportAtPositions(choice.passport, StandStopsOf(e.set), choice.source);
  CalibrationOptions calibration;
  calibration.method = *MethodFromName(o.method);
  o.fit.ApplyTo(&calibration);
  // The walk not given: the simulated gyro's own on the simulator; on a real backend (and the
  // emulator) nobody knows it, so it is estimated from the session's rows, and the result says
  // which (never a silent 0).
  if (!o.fit.drift_walk_deg_h_rth) {
    if (session->backend == "sim") {
      calibration.drift_walk_deg_h_rth = SimulatedDriftWalk(*session);
      calibration.drift_walk_source = DriftWalkSource::kGyroDescription;
    } else {
      calibration.drift_walk_source = DriftWalkSource::kEstimated;
    }
  }
  try {
    out.result = Calibrate(e.set, passport, site, calibration);
    out.result.site = ResultSiteOf(site);  // the plausibility's causes read its Earth rate
    if (spec) CheckPlausible(out.result, *spec, "spec_file");
  } catch (const Error& err) {
    const bool inconsistent = err.reason() == Reason::kInconsistent;
    if (!inconsistent && err.id() != "fit.implausible") throw;
    // Nothing is stored, but nothing measured is lost: say how to get at it. An inconsistent
    // result can be stored flagged; an implausible one only after the set-up's mistake is found.
    std::vector<Remedy> resume = {{"resume", name}, {"archive", o.run.archive}};
    if (inconsistent) resume.push_back({"accept_inconsistent", "true"});
    std::string how;
    for (const Remedy& r : resume) how += (how.empty() ? "" : " ") + RequestField(r.field, r.value);
    const std::string then =
        inconsistent ? "certify again with " + how + " to store the result flagged."
                     : "certify again with " + how +
                           " once the specification or the passport is put right; a polarity "
                           "or positions swapped on the stand need a new session.";
    ErrorFacts facts = err.facts();
    facts.remedies = resume;
    throw Error(ErrorKind::kUnanswerable, err.id(),
                err.message_template() + "\n  The session's measurements stay in " + o.run.archive +
                    " (session " + name + "): " + then,
                err.reason(), {}, facts);
  }
  out.result.provenance.session = name;
  out.result.provenance.passport = choice.used;
  out.result.provenance.archive = o.run.archive;
  if (session->backend == "sim") {
    const nlohmann::json stored = SessionBackendOptions(*session);
    if (stored.contains("seed"))
      out.result.provenance.sim_seed = stored["seed"].get<std::uint64_t>();
  }
  out.result_id =
      archive.AppendResult(session->id, MethodName(out.result.method), ToJson(out.result).dump());
  archive.LogEvent(session->id, "result",
                   "calibration result " + std::to_string(out.result_id) + " stored");
  if (!o.json_file.empty()) files.Add(o.json_file, ToJson(out.result).dump(2) + "\n");
  if (!outputs) files.Commit();
  return out;
}

}  // namespace dtg::app
