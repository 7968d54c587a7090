// The site as a user names it: a latitude (decimal or DMS) and a height, or a site file.
#pragma once

#include <string>

#include "dtg/site.h"

namespace dtg::app {

// A latitude with a height, or a site file. Request fields (dtg/error.h): lat_deg, height_m,
// site.
struct SiteSpec {
  std::string latitude_text;  // lat_deg: decimal deg (55.75) or DMS (55d45'00"N), North positive
  double height_m = 0.0;      // height_m: above the WGS84 ellipsoid
  std::string site_file;      // site: YAML: latitude_deg, height_m, optional g_mps2
  // Throws dtg::Error (bad input, "request.site") when both are given.
  void Validate() const;
  // Validates; throws dtg::Error (bad input, "request.site") when neither is given, and as the
  // latitude's parser and the site file's reader do.
  Site Resolve() const;
};

}  // namespace dtg::app
