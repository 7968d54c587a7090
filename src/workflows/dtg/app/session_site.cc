#include "dtg/app/session_site.h"

#include "dtg/hw/sim_backend/sim_backend.h"

#include <optional>

#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/json_util.h"
#include "dtg/units.h"

namespace dtg::app {

nlohmann::ordered_json SiteJson(const Site& site) { return ResultSiteJson(ResultSiteOf(site)); }

namespace {

// The archive's text columns are written by this program; anything unreadable is a corrupt
// archive (bad input), never an nlohmann exception.
nlohmann::json ParseStored(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    ThrowBadInput("archive.corrupt", where + ": " + e.what());
  }
}

}  // namespace

std::optional<hw::SessionRecord> LatestSessionOfStand(hw::Archive& archive,
                                                      const std::string& stand_serial) {
  std::optional<hw::SessionRecord> latest;
  for (hw::SessionRecord& s : archive.Sessions())
    if (s.stand_serial == stand_serial && s.backend != "sim" && (!latest || s.id > latest->id))
      latest = std::move(s);
  return latest;
}

double SimulatedDriftWalk(const hw::SessionRecord& session) {
  if (session.backend != "sim") return 0.0;
  const nlohmann::json stored = SessionBackendOptions(session);
  return hw::LoadSimGyro(stored.value("gyro_file", std::string()))
      .noise.drift_random_walk_deg_h_per_rth;
}

Site SessionSite(const hw::SessionRecord& session) {
  const std::string where = "session '" + session.name + "': site_json";
  const nlohmann::json j = ParseStored(session.site_json, where);
  if (!j.is_object()) ThrowBadInput("archive.corrupt", where + ": expected an object");
  if (j.contains("g_source") && !j["g_source"].is_string())
    ThrowBadInput("archive.corrupt", where + "/g_source: expected a string");
  return MakeSite(JsonNumber(j, "latitude_deg", where, "archive.corrupt"),
                  JsonNumber(j, "height_m", where, "archive.corrupt"),
                  j.value("g_source", "") == "site file"
                      ? std::optional<double>(JsonNumber(j, "g_mps2", where, "archive.corrupt"))
                      : std::nullopt);
}

nlohmann::json SessionBackendOptions(const hw::SessionRecord& session) {
  const std::string where = "session '" + session.name + "': backend_options_json";
  nlohmann::json j = ParseStored(session.backend_options_json, where);
  if (!j.is_object()) ThrowBadInput("archive.corrupt", where + ": expected an object");
  for (const char* key :
       {"gyro_file", "passport_file", "faults", "sim_model", "reported_gyro_serial"})
    if (j.contains(key) && !j[key].is_string())
      ThrowBadInput("archive.corrupt", where + "/" + key + ": expected a string");
  if (j.contains("seed") && !j["seed"].is_number_unsigned())
    ThrowBadInput("archive.corrupt", where + "/seed: expected a whole number >= 0");
  if (j.contains("lock_repeatability_arcsec") &&
      !(JsonNumber(j, "lock_repeatability_arcsec", where, "archive.corrupt") >= 0))
    ThrowBadInput("archive.corrupt", where + "/lock_repeatability_arcsec: negative");
  return j;
}

double SessionLockRepeatability_arcsec(const hw::SessionRecord& session) {
  return SessionBackendOptions(session).value("lock_repeatability_arcsec",
                                              kStandLockRepeatability_arcsec);
}

hw::ExportOptions SessionExportOptions(const hw::SessionRecord& session, int batches,
                                       double lock_override_arcsec) {
  hw::ExportOptions e;
  e.batches = batches;
  e.lock_repeatability_arcsec =
      lock_override_arcsec >= 0 ? lock_override_arcsec : SessionLockRepeatability_arcsec(session);
  return e;
}

}  // namespace dtg::app
