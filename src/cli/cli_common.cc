#include "cli_common.h"

#include <nlohmann/json.hpp>

#include "dtg/error.h"
#include "dtg/units.h"

namespace dtg::cli {

std::vector<RegisteredCommand>& CommandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

void SiteOptions::Register(CLI::App* app) {
  app->add_option("--lat", latitude_text,
                  "geodetic latitude of the site, deg, North positive; decimal (55.75) or DMS "
                  "(55d45'00\"N)");
  app->add_option("--height", height_m, "height of the site above the WGS84 ellipsoid, m")
      ->default_val(0.0);
  app->add_option("--site", site_file,
                  "site file (YAML: latitude_deg, height_m, optional g_mps2), instead of --lat");
}

Site SiteOptions::Resolve() const {
  if (!site_file.empty() && !latitude_text.empty())
    ThrowBadInput("cli.site", "give either --lat or --site, not both");
  if (!site_file.empty()) return ReadSiteYaml(site_file);
  if (latitude_text.empty())
    ThrowBadInput("cli.site", "the site is required: --lat DEG (and --height M) or --site FILE");
  return MakeSite(ParseLatitudeDeg(latitude_text, "--lat"), height_m);
}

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

}  // namespace dtg::cli
