#include "dtg/web/archive_reads.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "dtg/app/equipment.h"
#include "dtg/web/html.h"

namespace dtg::web {

std::unique_ptr<hw::Archive> OpenForReading(const std::string& archive) {
  return std::make_unique<hw::Archive>(archive, hw::OpenMode::kReadOnly);
}

SessionProgress ProgressOf(hw::Archive& archive, const hw::SessionRecord& session) {
  SessionProgress p;
  p.session = session;
  for (const hw::PositionMeasurements& read : archive.PositionsWithMeasurements(session.id)) {
    const hw::PositionRecord& pos = read.position;
    const std::vector<hw::MeasurementRecord>& ms = read.measurements;
    PositionProgress pp;
    pp.position = pos;
    pp.attempts = static_cast<int>(ms.size());
    const auto complete =
        std::find_if(ms.rbegin(), ms.rend(), [](const auto& m) { return m.state == "complete"; });
    if (complete != ms.rend()) {
      pp.state = "complete";
      pp.samples = complete->samples;
    } else if (!ms.empty()) {
      pp.state = ms.back().state == "measuring" ? "measuring" : "aborted";
      pp.samples = ms.back().state == "measuring" ? ms.back().samples : 0;
    }
    p.planned_samples += pos.planned_samples;
    p.measured_samples += pp.samples;
    p.complete_positions += pp.state == "complete";
    p.positions.push_back(std::move(pp));
  }
  p.planned_positions = static_cast<int>(p.positions.size());
  p.buffers = hw::SessionBufferStates(archive, session);
  return p;
}

nlohmann::ordered_json PositionsJson(const SessionProgress& p) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const PositionProgress& pp : p.positions)
    list.push_back({{"seq", pp.position.seq},
                    {"position", pp.position.label},
                    {"state", pp.state},
                    {"samples", pp.samples},
                    {"planned_samples", pp.position.planned_samples},
                    {"attempts", pp.attempts}});
  return list;
}

nlohmann::ordered_json ProgressJson(const SessionProgress& p) {
  nlohmann::ordered_json j;
  j["session"] = p.session.name;
  j["state"] = p.session.state;
  j["planned_positions"] = p.planned_positions;
  j["complete_positions"] = p.complete_positions;
  j["planned_samples"] = p.planned_samples;
  j["measured_samples"] = p.measured_samples;
  j["fraction"] = p.planned_samples > 0
                      ? std::min(1.0, static_cast<double>(p.measured_samples) / p.planned_samples)
                      : 0.0;
  return j;
}

std::vector<ResultRef> AllResults(hw::Archive& archive) {
  std::vector<ResultRef> out;
  for (const hw::SessionRecord& s : archive.Sessions())
    for (hw::ResultRecord& r : archive.Results(s.id)) out.push_back({std::move(r), s});
  std::sort(out.begin(), out.end(),
            [](const ResultRef& a, const ResultRef& b) { return a.result.id < b.result.id; });
  return out;
}

std::optional<ResultRef> FindResult(hw::Archive& archive, std::int64_t result_id) {
  for (ResultRef& r : AllResults(archive))
    if (r.result.id == result_id) return std::move(r);
  return std::nullopt;
}

std::vector<hw::ApprovalRecord> ApprovalsOf(hw::Archive& archive, std::int64_t result_id) {
  std::vector<hw::ApprovalRecord> out;
  for (hw::ApprovalRecord& a : archive.Approvals())
    if (a.result_id == result_id) out.push_back(std::move(a));
  return out;
}

std::optional<hw::ApprovalRecord> FindApproval(hw::Archive& archive, const std::string& number) {
  for (hw::ApprovalRecord& a : archive.Approvals())
    if (a.number == number) return std::move(a);
  return std::nullopt;
}

std::vector<GyroSummary> GyroSummaries(hw::Archive& archive, std::optional<int> interval_months,
                                       const std::string& today) {
  std::map<std::string, GyroSummary> by_serial;
  std::map<std::int64_t, std::string> gyro_of_result;
  for (const hw::SessionRecord& s : archive.Sessions()) {
    if (s.gyro_serial.empty()) continue;
    GyroSummary& g = by_serial[s.gyro_serial];
    g.serial = s.gyro_serial;
    ++g.sessions;
    for (const hw::ResultRecord& r : archive.Results(s.id)) {
      ++g.results;
      g.last_result_utc = std::max(g.last_result_utc, r.created_utc);
      gyro_of_result[r.id] = s.gyro_serial;
    }
  }
  for (const hw::ApprovalRecord& a : archive.Approvals()) {
    const auto it = gyro_of_result.find(a.result_id);
    if (it == gyro_of_result.end()) continue;
    GyroSummary& g = by_serial[it->second];
    if (a.signed_utc >= g.last_certificate_utc) {
      g.last_certificate_utc = a.signed_utc;
      g.last_certificate = a.number;
    }
  }
  std::map<std::string, hw::EquipmentRecord> registered;
  for (hw::EquipmentRecord& e : archive.Equipment("gyro")) {
    by_serial[e.serial].serial = e.serial;
    registered[e.serial] = std::move(e);
  }
  std::vector<GyroSummary> out;
  for (auto& [serial, g] : by_serial) {
    g.interval_months = interval_months;
    if (const auto it = registered.find(serial); it != registered.end()) {
      g.registered = true;
      g.interval_months = it->second.interval_months;
      g.model = it->second.model;
      g.owner = it->second.owner;
    }
    if (g.interval_months && !g.last_certificate_utc.empty()) {
      g.due = app::AddMonths(g.last_certificate_utc.substr(0, 10), *g.interval_months);
      g.overdue = !g.due.empty() && g.due < today;
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::optional<report::LabFile> KeptLab(hw::Archive& archive) {
  const std::optional<hw::LabRecord> lab = archive.CurrentLab();
  if (!lab) return std::nullopt;
  return report::ParseLabFile(lab->yaml, "ARCHIVE: lab v" + std::to_string(lab->version));
}

std::vector<AuditEntry> AuditTrail(hw::Archive& archive) {
  std::vector<AuditEntry> out;
  std::map<std::int64_t, std::string> session_of_result;
  for (const hw::SessionRecord& s : archive.Sessions()) {
    const std::string link = "/sessions/" + UrlEncode(s.name);
    out.push_back(
        {s.created_utc, "session created", s.operator_name,
         s.name + " (gyro " + s.gyro_serial + ", stand " + s.stand_serial + ", " + s.backend + ")",
         link});
    for (const hw::EventRecord& e : archive.Events(s.id))
      out.push_back({e.time_utc, "event: " + e.kind, "", s.name + ": " + e.message, link});
    for (const hw::ResultRecord& r : archive.Results(s.id)) {
      session_of_result[r.id] = s.name;
      out.push_back({r.created_utc, "result stored", s.operator_name,
                     "result " + std::to_string(r.id) + " of " + s.name + " (" + r.method + ")",
                     "/results/" + std::to_string(r.id)});
    }
  }
  for (const hw::PassportRecord& p : archive.Passports(""))
    out.push_back(
        {p.created_utc, "passport version", "",
         "stand " + p.stand_serial + " v" + std::to_string(p.version) + " (" + p.model + ")",
         "/passports/" + UrlEncode(p.stand_serial) + "/" + std::to_string(p.version)});
  for (const hw::LabRecord& l : archive.Labs())
    out.push_back(
        {l.created_utc, "lab file version", "", l.name + " v" + std::to_string(l.version), ""});
  for (const hw::CertificateNumberRecord& c : archive.CertificateNumbers())
    out.push_back({c.created_utc, "certificate number issued", "",
                   c.number + " for result " + std::to_string(c.result_id),
                   "/results/" + std::to_string(c.result_id)});
  for (const hw::ApprovalRecord& a : archive.Approvals())
    out.push_back({a.signed_utc, a.version > 1 ? "amendment approved" : "certificate approved",
                   a.signatory,
                   a.number + " (result " + std::to_string(a.result_id) + ")" +
                       (a.amends.empty() ? "" : ", substitutes " + a.amends + ": " + a.reason),
                   "/certificates/" + UrlEncode(a.number)});
  std::stable_sort(out.begin(), out.end(), [](const AuditEntry& a, const AuditEntry& b) {
    return a.time_utc > b.time_utc;
  });
  return out;
}

}  // namespace dtg::web
