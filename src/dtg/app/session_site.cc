#include "dtg/app/session_site.h"

#include <optional>

#include "dtg/units.h"

namespace dtg::app {

nlohmann::ordered_json SiteJson(const Site& site) {
  nlohmann::ordered_json j;
  j["latitude_deg"] = site.latitude_rad * kRadToDeg;
  j["height_m"] = site.height_m;
  j["g_mps2"] = site.g_mps2;
  j["g_source"] = site.g_from_user ? "site file" : "WGS84 normal gravity";
  j["earth_rate_horizontal_deg_h"] = site.EarthRateHorizontal_deg_h();
  j["earth_rate_vertical_deg_h"] = site.EarthRateVertical_deg_h();
  return j;
}

Site SessionSite(const hw::SessionRecord& session) {
  const nlohmann::json j = nlohmann::json::parse(session.site_json);
  return MakeSite(j.at("latitude_deg").get<double>(), j.at("height_m").get<double>(),
                  j.value("g_source", "") == "site file"
                      ? std::optional<double>(j.at("g_mps2").get<double>())
                      : std::nullopt);
}

double SessionLockRepeatability_arcsec(const hw::SessionRecord& session) {
  const nlohmann::json j = nlohmann::json::parse(session.backend_options_json);
  return j.value("lock_repeatability_arcsec", kStandLockRepeatability_arcsec);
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
