#include "dtg/app/certify.h"

#include <optional>
#include <vector>

#include "dtg/app/session_site.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/export.h"

namespace dtg::app {

CertifyResult Certify(CertifyOptions o, const CertifyHooks& hooks) {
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
  if (!o.csv_file.empty())
    WriteMeasurementsCsv(
        o.csv_file, e.set,
        "dtg-measurements/1 from " + o.run.archive + ", session " + name + "\n" + e.sigma_note);
  const Site site = SessionSite(*session);
  const StandPassport passport =
      o.passport_file.empty() ? StandPassport{} : ReadPassportJson(o.passport_file);
  out.result =
      Calibrate(e.set, passport, site, CalibrationOptions{});  // the seed's analytic method
  out.result.site = SiteJson(site);
  out.result.method_details["session"] = name;
  out.result.method_details["archive"] = o.run.archive;
  out.result_id = archive.AppendResult(session->id, out.result.method, ToJson(out.result).dump());
  archive.LogEvent(session->id, "result",
                   "calibration result " + std::to_string(out.result_id) + " stored");
  if (!o.json_file.empty()) WriteCalibrationJson(o.json_file, out.result);
  return out;
}

}  // namespace dtg::app
