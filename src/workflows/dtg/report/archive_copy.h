// The archive copy workflow (dtgcal archive copy SRC DST): an archive moved between backends
// (a SQLite file and a PostgreSQL database, either way, or file to file) and then shown to be
// the same archive: every row of every table equal (hw/archive/archive_copy.h), every session's
// export the same text, every approved certificate's files the same SHA-256 on both sides.
#pragma once

#include <string>
#include <vector>

#include "dtg/hw/archive/archive_copy.h"

namespace dtg::report {

struct ArchiveCopyRequest {
  std::string source;       // an archive: SQLite file or postgresql:// URI
  std::string destination;  // a new or empty archive: file (created) or URI
  // Both given (request.<field>) and not one archive however spelled (archive.copy-same,
  // hw::RefuseSameArchive).
  void Validate() const;
};

struct ArchiveCopyOutcome {
  std::vector<hw::TableRows> copied;    // rows copied per table
  std::vector<hw::TableRows> compared;  // rows found equal per table
  // One line per comparison made after the copy: "export of session S: SHA-256 ... on both",
  // "approval N (version V): html ..., json ..., dcc ... [pdf ...] equal".
  std::vector<std::string> verified;
};

// Copies, then verifies; a difference throws archive.copy-differs (bad input) naming it.
ArchiveCopyOutcome CopyArchive(const ArchiveCopyRequest& request);

}  // namespace dtg::report
