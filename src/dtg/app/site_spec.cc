#include "dtg/app/site_spec.h"

#include "dtg/error.h"

namespace dtg::app {

Site SiteSpec::Resolve() const {
  if (!site_file.empty() && !latitude_text.empty())
    ThrowBadInput("cli.site", "give either --lat or --site, not both");
  if (!site_file.empty()) return ReadSiteYaml(site_file);
  if (latitude_text.empty())
    ThrowBadInput("cli.site", "the site is required: --lat DEG (and --height M) or --site FILE");
  return MakeSite(ParseLatitudeDeg(latitude_text, "--lat"), height_m);
}

}  // namespace dtg::app
