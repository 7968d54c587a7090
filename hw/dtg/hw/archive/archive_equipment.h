// The equipment register (issue 30, item 5): the lab's gyros (model, owner, calibration
// interval), stands (description) and the current-measurement chain's instruments (their own
// calibration certificate, issuer and due date), kept in the archive's `equipment` table on both
// backends. A change is a new version of the item (append-only, like the results: triggers refuse
// UPDATE and DELETE), with who and when, and an audit entry `equipment.<kind>` in the same
// transaction. On PostgreSQL only dtg_admin may insert (pg_roles.h); everyone reads it.
#pragma once

#include <string>

namespace dtg::hw {

// One version of one item of the register.
struct EquipmentRecord {
  std::string kind;          // gyro, stand, instrument
  std::string serial;        // the gyro's or stand's serial, the instrument's id
  int version = 0;           // 1, 2, ... per (kind, serial); filled by Archive::AppendEquipment
  std::string model, owner;  // gyro
  int interval_months = 0;   // gyro: its recalibration interval
  std::string description;   // stand, instrument
  std::string certificate, issuer, due;  // instrument: its calibration (due: YYYY-MM-DD)
  std::string changed_utc;               // when this version was stored
  std::string changed_by;  // SQLite: the OS user; PostgreSQL: the server's session_user
};

// The table on SQLite (created by any writer, additive to schema version 1) and on PostgreSQL
// (created with the schema; changed_by filled by the server).
extern const char* const kEquipmentTable;
extern const char* const kPgEquipmentTable;

}  // namespace dtg::hw
