// The `passport list` workflow: the stand passports an archive keeps (passport estimate --store),
// every version with its date, model, the fit it came from and its source sessions, read-only.
// The CLI fills a PassportListRequest and prints the listing.
#pragma once

#include <string>
#include <vector>

#include "dtg/hw/archive/archive.h"

namespace dtg::app {

// Request fields (dtg/error.h): archive, stand.
struct PassportListRequest {
  std::string archive;  // session archive (a SQLite file or a postgresql:// URI); must exist
  std::string stand;    // only this stand's versions; empty: every stand's
  // Throws dtg::Error (bad input, request.archive) when no archive is named; ListPassports calls
  // it.
  void Validate() const;
};

struct PassportListing {
  hw::PassportRecord record;
  // The estimation's fit as stored with the passport (its `estimation`); NaN where a stored
  // passport lacks a number (one written by hand, an older version).
  double rows = 0.0, chi2 = 0.0, dof = 0.0, p_value = 0.0;
  std::vector<std::string> sources;  // the sessions and files it was estimated from
};

// Every version, in the archive's order (by stand, then version). Throws dtg::Error as
// hw::Archive does for a file that is not an archive.
std::vector<PassportListing> ListPassports(const PassportListRequest& request);

}  // namespace dtg::app
