#include "dtg/app/session_sets.h"
#include "dtg/app/session_pick.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "dtg/app/session_site.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/export.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {
bool SameSite(const Site& a, const Site& b) {
  return std::fabs(a.latitude_rad - b.latitude_rad) < 1e-12 &&
         std::fabs(a.height_m - b.height_m) < 1e-6;
}
}  // namespace

ArchivedSets LoadArchivedSessions(const std::string& archive_path,
                                  const std::vector<std::string>& sessions,
                                  std::optional<Site> site) {
  ArchivedSets out;
  out.site = site;
  hw::Archive archive(archive_path, hw::OpenMode::kReadOnly);
  // One snapshot for every read: a session written meanwhile is seen whole or not at all.
  hw::ReadSnapshot snapshot(archive.db());
  for (const std::string& given : sessions) {
    const std::string name = ResolveSessionName(archive, archive_path, given);
    out.names.push_back(name);
    const std::optional<hw::SessionRecord> s = archive.FindSession(name);
    if (!s) ThrowBadInput("archive.no-session", archive_path + ": no session '" + name + "'");
    const Site session_site = SessionSite(*s);
    if (!out.site) out.site = session_site;
    if (!SameSite(*out.site, session_site))
      ThrowBadInput(
          "request.site",
          fmt::format("session '{}' was measured at latitude {:.6g} deg, "
                      "height {:g} m, not at the fit's site: one fit, one "
                      "site",
                      name, session_site.latitude_rad * kRadToDeg, session_site.height_m));
    if (out.stand.empty()) out.stand = s->stand_serial;
    if (out.stand != s->stand_serial)
      ThrowBadInput("passport.stands", "session '" + name + "' was measured on stand '" +
                                           s->stand_serial + "', the others on '" + out.stand +
                                           "': one fit, one stand");
    out.simulated_drift_walk_deg_h_rth =
        std::max(out.simulated_drift_walk_deg_h_rth, SimulatedDriftWalk(*s));
    hw::ExportResult e = hw::ExportSession(archive, *s, SessionExportOptions(*s, 16, -1.0));
    e.set.source = archive_path + ":" + name;
    out.sets.push_back({name, e.set});
    out.sources.push_back(archive_path + ":" + name);
  }
  return out;
}

}  // namespace dtg::app
