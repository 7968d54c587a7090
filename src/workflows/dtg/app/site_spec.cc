#include "dtg/app/site_spec.h"

#include "dtg/error.h"
#include "dtg/request_checks.h"

namespace dtg::app {

void SiteSpec::Validate() const {
  CheckExclusive("request.site", "lat_deg", !latitude_text.empty(), "site", !site_file.empty());
}

Site SiteSpec::Resolve() const {
  Validate();
  if (!site_file.empty()) return ReadSiteYaml(site_file);
  if (latitude_text.empty())
    ThrowBadField("request.site",
                  "the site is required: " + RequestField("lat_deg") + " (and " +
                      RequestField("height_m") + ") or " + RequestField("site"),
                  {"lat_deg", "", "", "", {}});
  return MakeSite(ParseLatitudeDeg(latitude_text, RequestField("lat_deg")), height_m);
}

}  // namespace dtg::app
