// The equipment register's workflows (hw/archive/archive_equipment.h): `dtgcal equipment add-*`
// store a new version of a gyro, stand or instrument; `dtgcal equipment list` shows the register
// with due dates: an instrument's is its calibration certificate's, a gyro's is its last
// certificate's date (approved, else issued) plus its interval. "Today" is the request's, else
// $DTGCAL_TODAY (YYYY-MM-DD: tests and a lab's what-if), else the UTC date.
#pragma once

#include <string>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "dtg/request_checks.h"

namespace dtg::app {

// A recalibration interval of a gyro, in months (up to ten years).
inline constexpr Range kIntervalRange_months{1.0, 120.0};

// Request fields (dtg/error.h): archive, kind, serial, model, owner, interval_months,
// description, certificate, issuer, due.
struct EquipmentChangeRequest {
  std::string archive;       // a SQLite file or a postgresql:// URI; created when missing
  std::string kind;          // gyro, stand, instrument
  std::string serial;        // the gyro's or stand's serial, the instrument's id
  std::string model, owner;  // gyro: both required
  int interval_months = 0;   // gyro: required, in kIntervalRange_months
  std::string description;   // stand, instrument: required
  std::string certificate, issuer, due;  // instrument: all required; due YYYY-MM-DD
  // Throws dtg::Error (bad input, request.<field>) naming the field that is missing or wrong,
  // or given for a kind that has no such field.
  void Validate() const;
};

// Stores the request as the item's next version (with its audit entry): returns the version.
// Throws dtg::Error as Validate and hw::Archive do (archive.permission on PostgreSQL for anyone
// but dtg_admin).
int ChangeEquipment(const EquipmentChangeRequest& request);

// Request fields: archive, today.
struct EquipmentListRequest {
  std::string archive;
  std::string today;  // YYYY-MM-DD; empty: $DTGCAL_TODAY, else the UTC date
  void Validate() const;
};

struct GyroDue {
  hw::EquipmentRecord gyro;
  std::string last_certificate, last_certificate_utc;  // empty: none yet
  std::string due;                                     // empty: no certificate yet
  bool past_due = false;
};

struct StandEntry {
  hw::EquipmentRecord stand;  // serial only when not in the register
  bool registered = false;
  std::vector<hw::PassportRecord> passports;  // its versions, with their source sessions
};

struct InstrumentDue {
  hw::EquipmentRecord instrument;
  bool past_due = false;  // due before today
};

struct EquipmentListing {
  std::string today;
  std::vector<GyroDue> gyros;
  std::vector<StandEntry> stands;  // the register's and every stand with a passport
  std::vector<InstrumentDue> instruments;
};

EquipmentListing ListEquipment(const EquipmentListRequest& request);

// `given` when not empty, else $DTGCAL_TODAY, else today's UTC date; request.today (or the
// variable's name) when it is not a date YYYY-MM-DD.
std::string Today(const std::string& given);
// "YYYY-MM-DD" is a date of the Gregorian calendar.
bool IsIsoDate(const std::string& text);
// YYYY-MM-DD plus `months`, the day clamped to the month's last (2026-01-31 + 1: 2026-02-28);
// empty when `date` is not a date.
std::string AddMonths(const std::string& date, int months);

// The gyro's due date from its register entry and the archive's certificates.
GyroDue GyroDueOf(hw::Archive& archive, const hw::EquipmentRecord& gyro, const std::string& today);

// The register's instruments whose calibration is due before `today` (the chain a session's
// currents are measured with), by id.
std::vector<hw::EquipmentRecord> PastDueInstruments(hw::Archive& archive, const std::string& today);

}  // namespace dtg::app
