// The bodies of the web view's pages (inside html.h's Page frame), from what archive_reads.h
// reads: plain functions of their data, so that a page can be checked without a server.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/report/lab_file.h"
#include "dtg/web/archive_reads.h"
#include "dtg/web/roles.h"

namespace dtg::web {

std::string SignInBody(const std::string& next, const std::string& message);
// `instruments`: the equipment register's (shown instead of the lab file's chain when any).
std::string GyrosBody(const std::vector<GyroSummary>& gyros,
                      const std::optional<report::LabFile>& lab, const std::string& lab_error,
                      const std::string& today,
                      const std::vector<hw::EquipmentRecord>& instruments = {});
// The sessions with their progress (the server adds ProgressScript when one is running).
std::string SessionsBody(const std::vector<SessionProgress>& sessions);
std::string SessionBody(const SessionProgress& p, const std::vector<hw::EventRecord>& events,
                        const std::vector<hw::ResultRecord>& results);
std::string ResultsBody(const std::vector<ResultRef>& results,
                        const std::vector<hw::ApprovalRecord>& approvals);

struct ResultView {
  ResultRef ref;
  std::vector<hw::ApprovalRecord> approvals;
  std::int64_t latest_of_session = 0;  // the session's latest result (what approve certifies)
  Role role = Role::kViewer;
  std::string csrf;
  std::string message;  // an approval refused: why (shown above the form)
};
std::string ResultBody(const ResultView& v);
std::string HistoryBody(const std::string& gyro, const std::string& error);
std::string PassportsBody(const std::vector<hw::PassportRecord>& passports);
std::string PassportBody(const hw::PassportRecord& p);
std::string AuditBody(const std::vector<AuditEntry>& entries);
std::string MessageBody(const std::string& title, const std::string& message);

// The inline script of a page with running sessions: polls `url` every `period_ms` and updates
// the elements data-progress="NAME" (their bar, counts and state) from its JSON, and, when the
// JSON has them (a session's own progress), the rows of its positions table data-positions="NAME"
// (each row's state, samples and attempts); reloads the page once a session's state changes.
std::string ProgressScript(const std::string& url, int period_ms);

}  // namespace dtg::web
