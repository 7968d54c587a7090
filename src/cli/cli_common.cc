#include "cli_common.h"

namespace dtg::cli {

std::vector<RegisteredCommand>& CommandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

void RegisterSiteOptions(CLI::App* app, app::SiteSpec* site) {
  app->add_option("--lat", site->latitude_text,
                  "geodetic latitude of the site, deg, North positive; decimal (55.75) or DMS "
                  "(55d45'00\"N)");
  app->add_option("--height", site->height_m, "height of the site above the WGS84 ellipsoid, m")
      ->default_val(0.0);
  app->add_option("--site", site->site_file,
                  "site file (YAML: latitude_deg, height_m, optional g_mps2), instead of --lat");
}

}  // namespace dtg::cli
