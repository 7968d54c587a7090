// What the web view's pages read from the archive, built only on hw::Archive's public reads so
// that the pages keep working when the archive gets other backends (issue 30, item 1): a
// session's progress (planned against measured positions and samples), the results with their
// sessions, the gyros with their last certificate and due date, the lab's current-measurement
// chain, and the audit trail. Each reader opens the archive itself, read-only
// (OpenForReading: the one place that names how).
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/session_buffer.h"
#include "dtg/report/lab_file.h"

namespace dtg::web {

// The archive opened read-only. Throws dtg::Error as hw::Archive does (a missing file, a file
// that is not an archive).
std::unique_ptr<hw::Archive> OpenForReading(const std::string& archive);

struct PositionProgress {
  hw::PositionRecord position;
  // planned (no measurement yet), measuring, complete, aborted (the last attempt was cut off)
  std::string state = "planned";
  std::int64_t samples = 0;  // of its complete measurement, else of the attempt under way
  int attempts = 0;
};

struct SessionProgress {
  hw::SessionRecord session;
  int planned_positions = 0, complete_positions = 0;
  std::int64_t planned_samples = 0;
  // Samples of the complete measurements plus those of the measurements under way: what the
  // operator sees grow while the session runs (superseded and aborted attempts are not counted).
  std::int64_t measured_samples = 0;
  std::vector<PositionProgress> positions;
  // A session on a server that is not complete: the stands' buffers that may hold samples the
  // server lacks (hw/dtg/hw/archive/session_buffer.h).
  std::vector<hw::BufferState> buffers;
};

// One statement for the positions and their measurements (hw::Archive::
// PositionsWithMeasurements), so the sessions page reads one per session.
SessionProgress ProgressOf(hw::Archive& archive, const hw::SessionRecord& session);
// {"session", "state", "planned_positions", "complete_positions", "planned_samples",
//  "measured_samples", "fraction"}: the JSON the sessions page polls.
nlohmann::ordered_json ProgressJson(const SessionProgress& p);
// [{"seq", "position", "state", "samples", "planned_samples", "attempts"}] in execution order: what
// the session page's positions table shows, polled with its progress.
nlohmann::ordered_json PositionsJson(const SessionProgress& p);

struct ResultRef {
  hw::ResultRecord result;
  hw::SessionRecord session;
};
// Every stored result with its session, in the order stored.
std::vector<ResultRef> AllResults(hw::Archive& archive);
std::optional<ResultRef> FindResult(hw::Archive& archive, std::int64_t result_id);
// The approvals of one result, in the order approved.
std::vector<hw::ApprovalRecord> ApprovalsOf(hw::Archive& archive, std::int64_t result_id);
std::optional<hw::ApprovalRecord> FindApproval(hw::Archive& archive, const std::string& number);

struct GyroSummary {
  std::string serial;
  int sessions = 0, results = 0;
  std::string last_result_utc;
  std::string last_certificate, last_certificate_utc;  // the newest approved certificate
  std::optional<int> interval_months;                  // nullopt: no interval recorded
  bool registered = false;  // in the equipment register: its interval, model and owner
  std::string model, owner;
  std::string due;  // YYYY-MM-DD; empty: not known
  bool overdue = false;
};
// Every gyro serial the sessions or the equipment register name, in serial order. The interval is
// the register's for a gyro it holds, else `interval_months` (the lab-wide fallback): the due
// date is the last certificate's date plus that many months, overdue when before `today`.
std::vector<GyroSummary> GyroSummaries(hw::Archive& archive, std::optional<int> interval_months,
                                       const std::string& today);

// The lab file the archive keeps (its latest version), nullopt without one. Throws dtg::Error
// (`lab.*`) when the kept text no longer reads.
std::optional<report::LabFile> KeptLab(hw::Archive& archive);

struct AuditEntry {
  std::string time_utc;
  std::string what;    // session created, event KIND, result stored, passport version, ...
  std::string who;     // operator, signatory; empty when the archive does not record it
  std::string detail;  // what it was about
  std::string link;    // a page of the web view about it; empty: none
};
// Who did what when, newest first. For now merged from what the archive records with a time
// (sessions, events, results, passports, lab versions, certificate numbers, approvals); the
// archive's own audit table (issue 30, item 4) replaces this one function.
std::vector<AuditEntry> AuditTrail(hw::Archive& archive);

}  // namespace dtg::web
