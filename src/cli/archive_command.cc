// dtgcal archive copy SRC DST: the archive copy workflow (dtg/report/archive_copy.h), printed:
// the rows copied per table, then each comparison that showed the copy equal to its source.
#include <cstdio>
#include <memory>

#include "dtg/report/archive_copy.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

int RunCopy(const report::ArchiveCopyRequest& r) {
  const report::ArchiveCopyOutcome out = report::CopyArchive(r);
  std::int64_t rows = 0;
  for (const hw::TableRows& t : out.copied) rows += t.rows;
  std::printf("copied %s -> %s: %lld rows\n", r.source.c_str(), r.destination.c_str(),
              static_cast<long long>(rows));
  for (const hw::TableRows& t : out.copied)
    std::printf("  %-20s %lld\n", t.table.c_str(), static_cast<long long>(t.rows));
  for (const std::string& line : out.verified) std::printf("verified: %s\n", line.c_str());
  return 0;
}

}  // namespace

void RegisterArchive(CLI::App& app, Action* action);
const CommandRegistration kRegistration("archive", &RegisterArchive);

void RegisterArchive(CLI::App& app, Action* action) {
  CLI::App* group = app.add_subcommand(
      "archive", "Manage a session archive as a whole (copy it between SQLite and PostgreSQL)");
  group->require_subcommand(1);
  auto r = std::make_shared<report::ArchiveCopyRequest>();
  CLI::App* copy = group->add_subcommand(
      "copy",
      "Copy an archive into a new or empty one (a SQLite file or a postgresql:// URI, either "
      "way), every table row for row with its ids, then verify the copy: every row, every "
      "session's export and every approved certificate's files equal on both sides.");
  copy->add_option("source", r->source, "the archive to copy (A.db or postgresql://...)")
      ->required();
  copy->add_option("destination", r->destination,
                   "the new archive (a file, created; or an empty PostgreSQL database)")
      ->required();
  copy->callback([r, action] { *action = [r] { return RunCopy(*r); }; });
}

}  // namespace dtg::cli
