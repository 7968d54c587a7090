// dtgcal audit A [--session NAME]: the archive's audit trail (dtg/app/archive_admin.h), printed:
// who (the database user, the OS user and host) did what when.
#include <cstdio>
#include <memory>
#include <vector>

#include "dtg/app/archive_admin.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

int RunAudit(const app::AuditListRequest& r) {
  const std::vector<hw::AuditRecord> trail = app::ListAudit(r);  // read first: no partial output
  std::printf("%-20s %-14s %-24s %-18s %-20s %s\n", "time (UTC)", "db user", "os user@host",
              "action", "session", "detail");
  for (const hw::AuditRecord& a : trail) {
    const std::string who = a.os_user + "@" + a.host;
    std::printf("%-20s %-14s %-24s %-18s %-20s %s\n", a.time_utc.c_str(),
                a.db_user.empty() ? "-" : a.db_user.c_str(), who.c_str(), a.action.c_str(),
                a.session.empty() ? "-" : a.session.c_str(), a.detail.c_str());
  }
  return 0;
}

}  // namespace

void RegisterAudit(CLI::App& app, Action* action);
const CommandRegistration kRegistration("audit", &RegisterAudit);

void RegisterAudit(CLI::App& app, Action* action) {
  auto r = std::make_shared<app::AuditListRequest>();
  CLI::App* sub = app.add_subcommand(
      "audit",
      "The archive's audit trail: every session created or taken over, result stored, passport "
      "and lab file version, certificate number, approval and equipment register change, with who "
      "(database user, OS user and host) and when (the database's clock).");
  sub->add_option("archive", r->archive, "session archive (A.db or postgresql://...)")->required();
  sub->add_option("--session", r->session, "only this session's entries");
  sub->callback([r, action] { *action = [r] { return RunAudit(*r); }; });
}

}  // namespace dtg::cli
