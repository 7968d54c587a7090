// Archived sessions as measurement sets, for the commands that fit several at once (passport
// estimate, solve --archive): each exported as `export` would (16 batches for sigma_J, the lock
// repeatability recorded with it), named by its session so that its starts become SESSION/START,
// with the one site and the one stand they must share.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/measurement_merge.h"
#include "dtg/site.h"

namespace dtg::app {

struct ArchivedSets {
  std::vector<NamedSet> sets;
  std::vector<std::string> names;               // the sessions' names (`latest` resolved)
  std::vector<std::string> sources;             // "A.db:SESSION"
  std::optional<Site> site;                     // the sessions' (the one given when given)
  std::string stand;                            // the sessions' stand serial
  double simulated_drift_walk_deg_h_rth = 0.0;  // the largest of the sim sessions' (else 0)
};

// A session named `latest` is the archive's newest (dtg/app/session_pick.h).
// Throws dtg::Error (bad input): a session the archive lacks (archive.no-session), sessions
// measured at different sites than `site` or each other (request.site), on different stands
// (passport.stands); and what the archive and the export throw.
ArchivedSets LoadArchivedSessions(const std::string& archive_path,
                                  const std::vector<std::string>& sessions,
                                  std::optional<Site> site);

}  // namespace dtg::app
