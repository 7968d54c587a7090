// Moving an archive between backends (dtgcal archive copy SRC DST): every table copied row for
// row with its ids, in one write transaction of the destination, from one read snapshot of the
// source; then every row compared column by column on both sides (text and bytes exactly,
// doubles bit for bit). The destination must be new or empty: a copy never merges, so the ids
// (which the results, certificate numbers and approvals refer to) stay the source's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dtg::hw {

struct TableRows {
  std::string table;
  std::int64_t rows = 0;
};

// The archive's tables in the order their foreign keys need (meta is each archive's own).
const std::vector<std::string>& ArchiveTables();

// Throws dtg::Error (bad input, archive.copy-same) when `source` and `destination` are one
// archive however spelled, before either is opened: two files with the same st_dev and st_ino
// (a symlink, a hard link, `./a.db`, `sub/../a.db`; dtg/output_target.h), two PostgreSQL URIs
// naming the same database (PgDatabaseIdentity: host, port and database after libpq's parse and
// defaults; the user and the other parameters do not matter).
void RefuseSameArchive(const std::string& source, const std::string& destination);

// Copies `source` into `destination` (created when missing; SQLite file or PostgreSQL URI).
// Refuses (bad input) the source itself as destination (RefuseSameArchive), a destination
// holding any row (archive.copy-not-empty) and a source that is not an archive, without changing
// either. Returns the rows copied per table.
std::vector<TableRows> CopyArchive(const std::string& source, const std::string& destination);

// Every row of every table of `a` equals the row of the same key in `b`: the rows compared per
// table. The first difference throws (archive.copy-differs) naming the table, the row's key and
// the column.
std::vector<TableRows> CompareArchiveRows(const std::string& a, const std::string& b);

}  // namespace dtg::hw
