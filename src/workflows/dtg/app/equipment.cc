#include "dtg/app/equipment.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>

#include "dtg/app/output_paths.h"
#include "dtg/error.h"

namespace dtg::app {

namespace {

// A field given for a kind that has no use for it: refused, so that a value is never dropped
// silently (an instrument's --interval-months would mean nothing).
void RefuseFor(const std::string& kind, const std::string& field, bool given) {
  if (given)
    ThrowBadField("request." + field,
                  RequestField(field) + " is not a field of a " + kind + " in the register",
                  {field, "", "", "", {}});
}

void CheckDate(const std::string& field, const std::string& value) {
  if (!IsIsoDate(value))
    ThrowBadField("request." + field,
                  RequestField(field) + "='" + value + "' is not a date YYYY-MM-DD",
                  {field, value, "YYYY-MM-DD", "", {}});
}

}  // namespace

bool IsIsoDate(const std::string& t) {
  if (t.size() != 10 || t[4] != '-' || t[7] != '-') return false;
  for (int k : {0, 1, 2, 3, 5, 6, 8, 9})
    if (t[k] < '0' || t[k] > '9') return false;
  const int year = std::stoi(t.substr(0, 4)), month = std::stoi(t.substr(5, 2)),
            day = std::stoi(t.substr(8, 2));
  if (month < 1 || month > 12 || day < 1) return false;
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int days[] = {31, leap ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return day <= days[month - 1];
}

std::string AddMonths(const std::string& date, int months) {
  if (!IsIsoDate(date)) return "";
  int y = std::stoi(date.substr(0, 4)), m = std::stoi(date.substr(5, 2));
  const int d = std::stoi(date.substr(8, 2));
  const int total = y * 12 + (m - 1) + months;
  y = total / 12;
  m = total % 12 + 1;
  static const int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  const int last = m == 2 && leap ? 29 : kDays[m - 1];
  char text[32];
  std::snprintf(text, sizeof text, "%04d-%02d-%02d", y % 10000, m, std::min(d, last));
  return text;
}

std::string Today(const std::string& given) {
  if (!given.empty()) {
    CheckDate("today", given);
    return given;
  }
  if (const char* env = std::getenv("DTGCAL_TODAY"); env && *env) {
    if (!IsIsoDate(env))
      ThrowBadInput("equipment.today",
                    std::string("DTGCAL_TODAY='") + env + "' is not a date YYYY-MM-DD");
    return env;
  }
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &tm);
  return text;
}

void EquipmentChangeRequest::Validate() const {
  RequireField("archive", !archive.empty());
  CheckOneOf("request.kind", "kind", kind, {"gyro", "stand", "instrument"});
  RequireField("serial", !serial.empty());
  if (kind == "gyro") {
    RequireField("model", !model.empty());
    RequireField("owner", !owner.empty());
    // (0, not given, is outside the range too: the message names the range.)
    CheckInRange("request.interval_months", "interval_months", interval_months,
                 kIntervalRange_months, "months");
  } else {
    RefuseFor(kind, "model", !model.empty());
    RefuseFor(kind, "owner", !owner.empty());
    RefuseFor(kind, "interval_months", interval_months != 0);
    RequireField("description", !description.empty());
  }
  if (kind == "instrument") {
    RequireField("certificate", !certificate.empty());
    RequireField("issuer", !issuer.empty());
    RequireField("due", !due.empty());
    CheckDate("due", due);
  } else {
    RefuseFor(kind, "certificate", !certificate.empty());
    RefuseFor(kind, "issuer", !issuer.empty());
    RefuseFor(kind, "due", !due.empty());
  }
  if (kind == "gyro") RefuseFor(kind, "description", !description.empty());
}

int ChangeEquipment(const EquipmentChangeRequest& r) {
  r.Validate();
  hw::Archive archive(r.archive, hw::OpenMode::kCreate);
  hw::EquipmentRecord e;
  e.kind = r.kind;
  e.serial = r.serial;
  e.model = r.model;
  e.owner = r.owner;
  e.interval_months = r.interval_months;
  e.description = r.description;
  e.certificate = r.certificate;
  e.issuer = r.issuer;
  e.due = r.due;
  return archive.AppendEquipment(e);
}

void EquipmentListRequest::Validate() const {
  RequireField("archive", !archive.empty());
  if (!today.empty()) CheckDate("today", today);
}

GyroDue GyroDueOf(hw::Archive& archive, const hw::EquipmentRecord& gyro, const std::string& today) {
  GyroDue out;
  out.gyro = gyro;
  // The gyro's results, through its sessions; its last certificate is the newest approval of
  // one of them, else (none approved yet) the newest number issued for one.
  std::map<std::int64_t, bool> results;
  for (const hw::SessionRecord& s : archive.Sessions())
    if (s.gyro_serial == gyro.serial)
      for (const hw::ResultRecord& r : archive.Results(s.id)) results[r.id] = true;
  for (const hw::ApprovalRecord& a : archive.Approvals())
    if (results.count(a.result_id) && a.signed_utc >= out.last_certificate_utc) {
      out.last_certificate_utc = a.signed_utc;
      out.last_certificate = a.number;
    }
  if (out.last_certificate.empty())
    for (const hw::CertificateNumberRecord& n : archive.CertificateNumbers())
      if (results.count(n.result_id) && n.created_utc >= out.last_certificate_utc) {
        out.last_certificate_utc = n.created_utc;
        out.last_certificate = n.number;
      }
  if (!out.last_certificate_utc.empty() && gyro.interval_months > 0) {
    out.due = AddMonths(out.last_certificate_utc.substr(0, 10), gyro.interval_months);
    out.past_due = !out.due.empty() && out.due < today;
  }
  return out;
}

std::vector<hw::EquipmentRecord> PastDueInstruments(hw::Archive& archive,
                                                    const std::string& today) {
  std::vector<hw::EquipmentRecord> out;
  for (hw::EquipmentRecord& i : archive.Equipment("instrument"))
    if (i.due < today) out.push_back(std::move(i));
  return out;
}

EquipmentListing ListEquipment(const EquipmentListRequest& r) {
  r.Validate();
  EquipmentListing out;
  out.today = Today(r.today);
  hw::Archive archive(r.archive, hw::OpenMode::kReadOnly);
  hw::ReadSnapshot snapshot(archive.db());
  for (const hw::EquipmentRecord& g : archive.Equipment("gyro"))
    out.gyros.push_back(GyroDueOf(archive, g, out.today));
  std::map<std::string, StandEntry> stands;
  for (const hw::EquipmentRecord& s : archive.Equipment("stand")) {
    StandEntry& e = stands[s.serial];
    e.stand = s;
    e.registered = true;
  }
  for (const hw::PassportRecord& p : archive.Passports("")) {
    StandEntry& e = stands[p.stand_serial];
    if (!e.registered) {
      e.stand.kind = "stand";
      e.stand.serial = p.stand_serial;
    }
    e.passports.push_back(p);
  }
  for (auto& [serial, e] : stands) out.stands.push_back(std::move(e));
  for (const hw::EquipmentRecord& i : archive.Equipment("instrument"))
    out.instruments.push_back({i, i.due < out.today});
  return out;
}

}  // namespace dtg::app
