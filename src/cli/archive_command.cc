// dtgcal archive copy SRC DST: the archive copy workflow (dtg/report/archive_copy.h), printed:
// the rows copied per table, then each comparison that showed the copy equal to its source.
// dtgcal archive init A [--no-roles]: the archive created, on PostgreSQL the lab's roles granted
// (dtg/app/archive_admin.h).
#include <cstdio>
#include <memory>

#include "dtg/app/archive_admin.h"
#include "dtg/app/buffer_upload.h"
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

int RunInit(const app::ArchiveInitRequest& r) {
  const app::ArchiveInitOutcome out = app::InitArchive(r);
  std::printf("%s: %s\n", r.archive.c_str(),
              out.created ? "archive created" : "already an archive (left as it was)");
  if (out.roles_granted)
    std::printf(
        "roles granted: dtg_viewer (read), dtg_operator (sessions, results, passports), "
        "dtg_signatory (approvals), dtg_admin (equipment, users)\n");
  else if (!hw::IsServerLocation(r.archive))
    std::printf(
        "a SQLite file has no database roles: who may write it is the file's "
        "permissions\n");
  return 0;
}

int RunUpload(const app::BufferUploadRequest& r) {
  const app::BufferUploadOutcome out = app::UploadSessionBuffer(r);
  const hw::UploadReport& u = out.report;
  std::printf(
      "%s -> %s, session '%s': %lld write(s) uploaded (%lld measurement(s), %lld sample(s), "
      "%lld event(s))",
      r.buffer.c_str(), out.archive.c_str(), out.session.c_str(), static_cast<long long>(u.writes),
      static_cast<long long>(u.measurements), static_cast<long long>(u.samples),
      static_cast<long long>(u.events));
  if (u.already_stored)
    std::printf("; %lld stored by an earlier upload, not again",
                static_cast<long long>(u.already_stored));
  std::printf("; the buffer removed; the session is %s\n", out.state.c_str());
  return 0;
}

}  // namespace

void RegisterArchive(CLI::App& app, Action* action);
const CommandRegistration kRegistration("archive", &RegisterArchive);

void RegisterArchive(CLI::App& app, Action* action) {
  CLI::App* group = app.add_subcommand(
      "archive",
      "Manage a session archive as a whole: create it with the lab's roles, copy it between "
      "SQLite and PostgreSQL, upload a stand's buffer");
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

  auto upload = std::make_shared<app::BufferUploadRequest>();
  CLI::App* upload_cmd = group->add_subcommand(
      "upload",
      "Upload a session buffer (the writes a run kept locally while the archive's server could "
      "not be reached; docs/hardware.md) into its archive without measuring: stored once, with "
      "a marker, in one transaction; then the file is removed. run --resume does this itself "
      "on the stand's host.");
  upload_cmd->add_option("buffer", upload->buffer, "the buffer file (.dtgbuf)")->required();
  upload_cmd->add_option("--archive", upload->archive,
                         "the archive (postgresql://...); default: the one the buffer names");
  upload_cmd->callback([upload, action] { *action = [upload] { return RunUpload(*upload); }; });

  auto init = std::make_shared<app::ArchiveInitRequest>();
  CLI::App* init_cmd = group->add_subcommand(
      "init",
      "Create an archive (a SQLite file, or the tables in an empty PostgreSQL database) and, on "
      "PostgreSQL, the lab's roles with their grants: dtg_viewer, dtg_operator, dtg_signatory, "
      "dtg_admin (docs/hardware.md). Run it as the database's owner.");
  init_cmd->add_option("archive", init->archive, "the archive (A.db or postgresql://...)")
      ->required();
  init_cmd->add_flag("!--no-roles", init->roles, "PostgreSQL: create the tables only");
  init_cmd->callback([init, action] { *action = [init] { return RunInit(*init); }; });
}

}  // namespace dtg::cli
