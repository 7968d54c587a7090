// The session archive: one SQLite file (WAL, synchronous=FULL) that holds everything a run
// produces, so that nothing measured is lost and every run can be resumed or audited.
//
// Tables (schema version 1; docs/hardware.md shows the SQL):
//   stands, gyros            serial numbers seen
//   sessions                 one per `dtgcal run --session NAME`: plan (YAML text), site (JSON),
//                            operator, software version, backend, state, planned/actual duration
//   positions                the planned positions of a session in execution order (seq)
//   turn_ons                 each turn-on of the gyro ("start"): a plan start measured across an
//                            interruption has two turn-ons (s1, s1.2), each with its own w0
//   measurements             one attempt at a position during one turn-on; state measuring ->
//                            complete (or aborted when interrupted; superseded when replaced)
//   sample_chunks            raw samples of a measurement, committed as they arrive (one
//                            transaction for all the chunks available at once)
//                            (blob of little-endian float64 triples t_s, Jx_mA, Jy_mA)
//   events                   faults, retries, guard refusals, operator actions
//   results                  calibration results (dtg-calibration/1 JSON); append-only, enforced
//                            by triggers that abort any UPDATE or DELETE
//   stand_passports          versions of each stand's passport (dtg-stand-passport/1 JSON, model,
//                            source sessions); append-only (added to version 1 archives when
//                            they are next written)
//   session_owners           the process running a session (process_identity.h), so that a
//                            session whose process was killed reads `interrupted`, not `running`
//                            (added to version 1 archives when they are next written)
//   labs                     versions of the lab file (dtg-lab/1 YAML text) given to certify or
//                            report; append-only (archive_certificates.cc)
//   certificate_numbers      the certificate numbers issued (the lab's prefix + a sequence kept
//                            here), each for one stored result; append-only
//   approvals                the approved certificates: number, version (an amendment is the
//                            next), signatory, key, the signed manifest (the files' SHA-256),
//                            the signature and the files themselves; append-only
//   equipment                the equipment register: versions of the lab's gyros, stands and the
//                            current chain's instruments (archive_equipment.h); append-only
//
// Readers open the file read-only (OpenMode::kReadOnly): a file that is not ours is refused and
// left byte-identical, and an archive on a read-only filesystem can be read. The file is switched
// to WAL only by a writer, and only once it is known to be an archive.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dtg/hw/archive/archive_equipment.h"
#include "dtg/hw/archive/integrity_memo.h"
#include "dtg/hw/archive/process_identity.h"
#include "dtg/hw/archive/session_writer.h"
#include "dtg/hw/archive/sqlite_db.h"
#include "dtg/hw/gyro_electronics.h"
#include "dtg/stand_visit.h"

namespace dtg::hw {

struct SessionRecord {
  std::int64_t id = 0;
  std::string name;
  std::string plan_yaml;  // the plan file's text, so the session can be resumed without it
  std::string plan_name;
  std::string site_json;  // SiteJson of the site
  std::string operator_name;
  std::string software_version;
  std::string backend;               // sim, serial:DEV, tcp:HOST:PORT
  std::string backend_options_json;  // what a resume needs to rebuild the backend (gyro file...)
  std::string stand_serial;
  std::string gyro_serial;
  // new, running, interrupted, failed, complete. A session stored as new or running whose
  // process no longer exists (killed, crashed) reads interrupted, with `orphaned` set.
  std::string state;
  bool orphaned = false;
  std::string created_utc;
  double planned_duration_s = 0.0;
  double actual_duration_s = 0.0;  // device time spent, summed over every run of the session
};

// A planned position with every measurement of it (its attempts, by id).
struct PositionMeasurements {
  PositionRecord position;
  std::vector<MeasurementRecord> measurements;
};

struct EventRecord {
  std::string time_utc, kind, message;
};

struct ResultRecord {
  std::int64_t id = 0;
  std::string created_utc, method, json;
};

// One version of a stand's passport (dtg-stand-passport/1 JSON), as `passport estimate --store`
// appended it.
struct PassportRecord {
  std::string stand_serial;
  int version = 0;  // 1, 2, ... per stand
  std::string created_utc, model;
  std::string sources_json;  // JSON array of the sessions and files it was estimated from
  std::string json;
};

// One version of the lab file (dtg-lab/1 YAML, as given), kept once `--lab` was given.
struct LabRecord {
  int version = 0;  // 1, 2, ...
  std::string created_utc, name, yaml;
};

// A certificate number the archive issued for one stored result: PREFIX + the prefix's sequence,
// zero-padded to the lab's digits.
struct CertificateNumberRecord {
  std::string number, prefix;
  std::int64_t sequence = 0, result_id = 0;
  int lab_version = 0;
  std::string created_utc;
};

// One approved certificate (dtgcal approve): its files, the manifest of their SHA-256 that was
// signed, and the signature (dtg/report/signature.h).
struct ApprovalRecord {
  std::int64_t id = 0;
  std::string number;       // this certificate's number (an amendment's has its own)
  std::string base_number;  // the number of the certificate it is a version of
  int version = 1;          // 1: the first approval; 2, 3...: amendments
  std::int64_t result_id = 0;
  std::string signatory, public_key, signed_utc;
  std::string amends, reason;        // the number it replaces and why (empty for version 1)
  std::string manifest, signature;   // the signed text and "ed25519:<base64>"
  std::string html, json, dcc, pdf;  // the files as signed (pdf empty when not printed)
};

// One entry of the audit trail (archive_audit.cc): who did what when. Actions: session.create,
// session.claim (a run or resume took the session), result.store, passport.version,
// lab.version, certificate.number, approval, amendment, equipment.gyro, equipment.stand,
// equipment.instrument.
struct AuditRecord {
  std::int64_t id = 0;
  std::string time_utc;  // the database's clock
  std::string db_user;   // PostgreSQL: the server's session_user; SQLite: empty (no users)
  std::string os_user, host;
  std::string action;
  std::string session;      // the session's name, when the action is about one
  std::int64_t ref_id = 0;  // the result (result.store, certificate.number, approval, amendment)
  std::string detail;
};

std::string UtcNow();  // ISO 8601, seconds

// The data of a sample_chunks row: little-endian float64 triples (t_s, Jx_mA, Jy_mA).
std::vector<unsigned char> PackSamples(const std::vector<CurrentSample>& samples);

enum class NameClash { kRefuse, kAddSuffix };

class Archive : public SessionWriter {
 public:
  // Opens for reading and writing, creating the file and the schema when missing (`create`);
  // refuses a file that is not a dtgcal archive (dtg::Error, bad input) without changing it.
  Archive(const std::string& path, bool create)
      : Archive(path, create ? OpenMode::kCreate : OpenMode::kReadWrite) {}
  // kReadOnly: what sessions, history and export use; writing methods then fail (bad input).
  // `path` is a SQLite file, or a PostgreSQL connection URI (postgresql://... or postgres://...,
  // IsServerLocation): every command opens its archive here, so every command takes both.
  Archive(const std::string& path, OpenMode mode);

  // Creates a session with its planned positions in one transaction. An existing name is refused
  // (kRefuse) or replaced by the first free NAME-2, NAME-3... (kAddSuffix, for default names),
  // chosen inside the write transaction so that two processes creating at once still differ;
  // `name_used` receives the name stored.
  std::int64_t CreateSession(const SessionRecord& session,
                             const std::vector<PositionRecord>& positions,
                             NameClash clash = NameClash::kRefuse,
                             std::string* name_used = nullptr);
  std::optional<SessionRecord> FindSession(const std::string& name);
  std::vector<SessionRecord> Sessions();
  void SetSessionState(std::int64_t session_id, const std::string& state) override;
  // Records this process as the one running the session. Refuses (bad input,
  // archive.session-busy) when another process that still runs on this machine owns it: two
  // processes must never measure one session.
  void ClaimSession(std::int64_t session_id) override;
  std::optional<ProcessIdentity> Owner(std::int64_t session_id);
  void AddActualDuration(std::int64_t session_id, double seconds) override;

  std::vector<PositionRecord> Positions(std::int64_t session_id) override;

  // Turn-ons of a plan start in this session: the next one is named start_id, then start_id.2...
  std::string NewTurnOn(std::int64_t session_id, const std::string& start_id) override;

  std::int64_t BeginMeasurement(std::int64_t position_id, const std::string& turn_on) override;
  // Appends one chunk in its own transaction (committed before returning).
  void AppendChunk(std::int64_t measurement_id, const std::vector<CurrentSample>& samples);
  // Appends contiguous samples as consecutive chunks of `chunk_size` (one sample_chunks row each;
  // the last may be shorter) in ONE transaction, committed before returning: a host that fell
  // behind catches up with one fsync for many chunks, and a crash stores all of them or none.
  void AppendChunks(std::int64_t measurement_id, const std::vector<CurrentSample>& samples,
                    std::size_t chunk_size) override;
  // Marks complete and supersedes any earlier complete measurement of the same position.
  void CompleteMeasurement(std::int64_t measurement_id) override;
  // Every measurement still `measuring` in the session becomes `aborted` (after a crash/kill).
  int AbortOpenMeasurements(std::int64_t session_id) override;
  void Supersede(std::int64_t measurement_id);
  std::vector<MeasurementRecord> Measurements(std::int64_t position_id);
  std::optional<MeasurementRecord> CompleteMeasurementOf(std::int64_t position_id) override;
  // The session's positions in execution order, each with its measurements as Measurements
  // gives them, read in ONE statement: a page of every session's progress reads one per session,
  // not one per position.
  std::vector<PositionMeasurements> PositionsWithMeasurements(std::int64_t session_id);
  std::vector<CurrentSample> Samples(std::int64_t measurement_id);

  void LogEvent(std::int64_t session_id, const std::string& kind,
                const std::string& message) override;
  std::vector<EventRecord> Events(std::int64_t session_id);

  std::int64_t AppendResult(std::int64_t session_id, const std::string& method,
                            const std::string& json);
  std::vector<ResultRecord> Results(std::int64_t session_id);

  // The stand's passports: a new version each time (append-only, like the results).
  int AppendPassport(const std::string& stand_serial, const std::string& model,
                     const std::string& sources_json, const std::string& json);
  // Every version of one stand (every stand when serial is empty), oldest first.
  std::vector<PassportRecord> Passports(const std::string& stand_serial);
  // The stand's latest version, if it has one.
  std::optional<PassportRecord> CurrentPassport(const std::string& stand_serial);

  // The lab file: a new version when `yaml` differs from the latest one (else the latest's
  // version is returned and nothing is written). Append-only, like the results.
  int KeepLab(const std::string& name, const std::string& yaml);
  std::vector<LabRecord> Labs();  // oldest first
  std::optional<LabRecord> CurrentLab();
  // The number of the certificate of `result_id` under `prefix`: the one issued before for that
  // result and prefix (a draft printed again keeps its number), else the prefix's next sequence
  // number, taken inside one write transaction so that two reports never share a number.
  CertificateNumberRecord IssueCertificateNumber(const std::string& prefix, int digits,
                                                 std::int64_t result_id, int lab_version);
  std::vector<CertificateNumberRecord> CertificateNumbers();  // in the order issued
  // Appends an approved certificate in one transaction; a number or (base number, version) that
  // is there already is refused by the table's UNIQUE constraints.
  void AppendApproval(const ApprovalRecord& record);
  std::vector<ApprovalRecord> Approvals();  // in the order approved

  // The audit trail, oldest first (empty for an archive no writer of this version opened).
  std::vector<AuditRecord> AuditTrail();

  // The equipment register (archive_equipment.h): `r` stored as the next version of its item
  // (kind, serial), with its audit entry equipment.KIND, in one transaction; returns the version.
  int AppendEquipment(EquipmentRecord r);
  // Every version (kind, serial empty: all), by kind, serial and version.
  std::vector<EquipmentRecord> EquipmentHistory(const std::string& kind, const std::string& serial);
  // The latest version of each item of `kind` (empty: every kind), by kind and serial.
  std::vector<EquipmentRecord> Equipment(const std::string& kind);

  // The connection, whichever backend holds the archive (sql_db.h).
  SqlDb& db() { return *db_; }
  // The SQLite connection of a file archive (tests, SQLite's own checks); bad input on a server.
  SqliteDb& sqlite_db();
  bool on_server() const;  // PostgreSQL

 private:
  std::int64_t EnsureSerial(const std::string& table, const std::string& serial);
  void WriteOwner(std::int64_t session_id, const ProcessIdentity& owner);
  // On PostgreSQL: this connection's session-level advisory lock of the session, held while it
  // lives (true when taken; always true on SQLite, which has no such lock).
  bool TakeOwnerLock(std::int64_t session_id);
  void ReleaseOwnerLock(std::int64_t session_id);
  bool OwnerAlive(std::int64_t session_id, const ProcessIdentity& owner);
  // Appends to the audit trail (inside the caller's transaction); ids <= 0 are stored as NULL.
  void Audit(const std::string& action, std::int64_t session_id, std::int64_t ref_id,
             const std::string& detail);
  SessionRecord Resolved(SessionRecord session);  // state of an orphaned session: interrupted
  UndamagedMark undamaged_;  // before db_: destroyed after the connection closed
  std::unique_ptr<SqlDb> db_;
  bool has_owner_table_ = false;  // false in a version 1 archive read before any write
  bool has_passport_table_ = false;
  bool has_lab_tables_ = false;  // labs and certificate_numbers
  bool has_audit_table_ = false;
  bool has_equipment_table_ = false;
};

// The SQL of the labs and certificate_numbers tables (archive_certificates.cc), created by any
// writer as the passports' table is.
extern const char* const kCertificateTables;
// The SQL of the audit table on SQLite (archive_audit.cc).
extern const char* const kAuditTable;

}  // namespace dtg::hw
