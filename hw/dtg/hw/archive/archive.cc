#include "dtg/hw/archive/archive.h"

#include <algorithm>
#include <cstring>
#include <ctime>

#include "dtg/error.h"
#include "dtg/hw/archive/integrity_memo.h"
#include "dtg/hw/archive/pg_db.h"
#include "dtg/hw/archive/pg_schema.h"

namespace dtg::hw {

namespace {

constexpr int kSchemaVersion = 1;

// Foreign keys everywhere: a chunk without its measurement, or a measurement without its
// position, cannot exist.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS stands (id INTEGER PRIMARY KEY, serial TEXT NOT NULL UNIQUE,
  first_seen_utc TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS gyros (id INTEGER PRIMARY KEY, serial TEXT NOT NULL UNIQUE,
  first_seen_utc TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS sessions (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE,
  stand_id INTEGER REFERENCES stands(id), gyro_id INTEGER REFERENCES gyros(id),
  plan_yaml TEXT NOT NULL, plan_name TEXT NOT NULL, site_json TEXT NOT NULL,
  operator TEXT NOT NULL, software_version TEXT NOT NULL, backend TEXT NOT NULL,
  backend_options_json TEXT NOT NULL, state TEXT NOT NULL, created_utc TEXT NOT NULL,
  planned_duration_s REAL NOT NULL, actual_duration_s REAL NOT NULL DEFAULT 0);
CREATE TABLE IF NOT EXISTS positions (id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id), seq INTEGER NOT NULL,
  start_id TEXT NOT NULL, label TEXT NOT NULL, theta_deg REAL NOT NULL, phi_deg REAL NOT NULL,
  base_azimuth_deg REAL NOT NULL, dwell_s REAL NOT NULL, settle_s REAL NOT NULL,
  planned_samples INTEGER NOT NULL, UNIQUE (session_id, seq));
CREATE TABLE IF NOT EXISTS turn_ons (id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id), start_id TEXT NOT NULL,
  name TEXT NOT NULL, created_utc TEXT NOT NULL, UNIQUE (session_id, name));
CREATE TABLE IF NOT EXISTS measurements (id INTEGER PRIMARY KEY,
  position_id INTEGER NOT NULL REFERENCES positions(id),
  turn_on_id INTEGER NOT NULL REFERENCES turn_ons(id), state TEXT NOT NULL,
  started_utc TEXT NOT NULL, ended_utc TEXT);
CREATE TABLE IF NOT EXISTS sample_chunks (id INTEGER PRIMARY KEY,
  measurement_id INTEGER NOT NULL REFERENCES measurements(id), first_seq INTEGER NOT NULL,
  count INTEGER NOT NULL, data BLOB NOT NULL, UNIQUE (measurement_id, first_seq));
CREATE TABLE IF NOT EXISTS events (id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id), time_utc TEXT NOT NULL,
  kind TEXT NOT NULL, message TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS results (id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id), created_utc TEXT NOT NULL,
  method TEXT NOT NULL, json TEXT NOT NULL);
CREATE TRIGGER IF NOT EXISTS results_append_only_update BEFORE UPDATE ON results
  BEGIN SELECT RAISE(ABORT, 'calibration results are append-only'); END;
CREATE TRIGGER IF NOT EXISTS results_append_only_delete BEFORE DELETE ON results
  BEGIN SELECT RAISE(ABORT, 'calibration results are append-only'); END;
CREATE INDEX IF NOT EXISTS chunks_by_measurement ON sample_chunks (measurement_id);
CREATE INDEX IF NOT EXISTS measurements_by_position ON measurements (position_id);
)sql";

// Additive to schema version 1 (older binaries never read it), so it is created by any writer.
constexpr const char* kOwnerTable = R"sql(
CREATE TABLE IF NOT EXISTS session_owners (session_id INTEGER PRIMARY KEY REFERENCES sessions(id),
  pid INTEGER NOT NULL, boot_id TEXT NOT NULL, host TEXT NOT NULL, start_ticks INTEGER NOT NULL,
  claimed_utc TEXT NOT NULL);
)sql";

// The stand's passports, versioned and append-only like the results; additive to schema
// version 1 (older binaries never read it), so created by any writer.
constexpr const char* kPassportTable = R"sql(
CREATE TABLE IF NOT EXISTS stand_passports (id INTEGER PRIMARY KEY,
  stand_id INTEGER NOT NULL REFERENCES stands(id), version INTEGER NOT NULL,
  created_utc TEXT NOT NULL, model TEXT NOT NULL, sources_json TEXT NOT NULL,
  json TEXT NOT NULL, UNIQUE (stand_id, version));
CREATE TRIGGER IF NOT EXISTS stand_passports_append_only_update BEFORE UPDATE ON stand_passports
  BEGIN SELECT RAISE(ABORT, 'stand passports are append-only'); END;
CREATE TRIGGER IF NOT EXISTS stand_passports_append_only_delete BEFORE DELETE ON stand_passports
  BEGIN SELECT RAISE(ABORT, 'stand passports are append-only'); END;
)sql";

// A position from columns 0-9: id, seq, start_id, label, theta_deg, phi_deg, base_azimuth_deg,
// dwell_s, settle_s, planned_samples.
PositionRecord ReadPosition(const Statement& q) {
  PositionRecord p;
  p.id = q.Int(0);
  p.seq = static_cast<int>(q.Int(1));
  p.start_id = q.Text(2);
  p.label = q.Text(3);
  p.theta_deg = q.Real(4);
  p.phi_deg = q.Real(5);
  p.base_azimuth_deg = q.Real(6);
  p.dwell_s = q.Real(7);
  p.settle_s = q.Real(8);
  p.planned_samples = q.Int(9);
  return p;
}

SessionRecord ReadSession(const Statement& s) {
  SessionRecord r;
  r.id = s.Int(0);
  r.name = s.Text(1);
  r.plan_yaml = s.Text(2);
  r.plan_name = s.Text(3);
  r.site_json = s.Text(4);
  r.operator_name = s.Text(5);
  r.software_version = s.Text(6);
  r.backend = s.Text(7);
  r.backend_options_json = s.Text(8);
  r.stand_serial = s.Text(9);
  r.gyro_serial = s.Text(10);
  r.state = s.Text(11);
  r.created_utc = s.Text(12);
  r.planned_duration_s = s.Real(13);
  r.actual_duration_s = s.Real(14);
  return r;
}

constexpr const char* kSessionColumns =
    "SELECT s.id, s.name, s.plan_yaml, s.plan_name, s.site_json, s.operator, "
    "s.software_version, s.backend, s.backend_options_json, COALESCE(st.serial, ''), "
    "COALESCE(g.serial, ''), s.state, s.created_utc, s.planned_duration_s, s.actual_duration_s "
    "FROM sessions s LEFT JOIN stands st ON st.id = s.stand_id "
    "LEFT JOIN gyros g ON g.id = s.gyro_id ";

}  // namespace

// Samples are stored as float64 triples in little-endian order (the host order on every target
// the project builds for; checked at compile time).
static_assert(sizeof(double) == 8, "float64 samples");

std::vector<unsigned char> PackSamples(const std::vector<CurrentSample>& samples) {
  std::vector<unsigned char> blob(samples.size() * 24);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double v[3] = {samples[i].t_s, samples[i].Jx_mA, samples[i].Jy_mA};
    std::memcpy(blob.data() + 24 * i, v, 24);
  }
  return blob;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

Archive::Archive(const std::string& path, OpenMode mode) : db_(OpenSqlDb(path, mode)) {
  // A file that is not SQLite fails at the first statement: report it as "not an archive".
  // Nothing is written before the archive is known to be ours (or new and empty).
  // Each query is finished before the next step: the journal mode cannot change while a
  // statement holds a read transaction open.
  auto count = [this](const char* sql) {
    Statement q(*db_, sql);
    q.Step();
    return q.Int(0);
  };
  const bool sqlite = db_->backend() == SqlBackend::kSqlite;
  try {
    // Two processes creating one archive at once: the first to take the write lock makes the
    // schema; the other waits for it (busy timeout), finds it made, and opens it as any archive.
    // The adoption check runs under that lock too: a file seen empty, then given tables by
    // another creator, is not someone else's.
    bool created_here = false;
    if (!db_->HasTable("meta")) {
      if (mode != OpenMode::kCreate)
        ThrowBadInput("archive.not-an-archive",
                      db_->path() + ": not an archive of dtgcal (no meta table)");
      Transaction tx(*db_);
      if (!db_->HasTable("meta")) {
        // Only a new, empty file (or database) is adopted: a SQLite file without tables but with
        // a version or an application id of its own is someone else's (it is left untouched),
        // as is a PostgreSQL database (schema) that holds tables of its own.
        if (db_->TableCount() > 0 ||
            (sqlite && (count("PRAGMA user_version") != 0 || count("PRAGMA application_id") != 0)))
          ThrowBadInput("archive.not-an-archive",
                        db_->path() + ": not an archive of dtgcal (no meta table)");
        if (sqlite) {
          db_->Exec(kSchema);
          db_->Exec(kOwnerTable);
          db_->Exec(kPassportTable);
          db_->Exec(kCertificateTables);
          db_->Exec(kAuditTable);
          db_->Exec(kEquipmentTable);
        } else {
          db_->Exec(kPgSchema);
          db_->Exec(kPgEquipmentTable);
        }
        Statement(*db_,
                  "INSERT INTO meta (key, value) VALUES ('format', 'dtg-archive'), "
                  "('schema_version', ?1)")
            .Bind(1, std::to_string(kSchemaVersion))
            .Run();
        created_here = true;
      }
      tx.Commit();
      // The journal mode changes outside a transaction; the schema above was written with the
      // rollback journal, which is as safe.
      if (sqlite) sqlite_db().EnableWal();
    }
    if (!created_here) {
      {
        Statement version(*db_, "SELECT value FROM meta WHERE key = 'schema_version'");
        if (!version.Step() || version.Text(0) != std::to_string(kSchemaVersion))
          ThrowBadInput("archive.version", db_->path() + ": archive schema version " +
                                               (version.Text(0).empty() ? "?" : version.Text(0)) +
                                               " is not supported (expected " +
                                               std::to_string(kSchemaVersion) + ")");
      }
      // The tables added to schema version 1 after its first release exist from the start in a
      // PostgreSQL archive; a SQLite file of an older binary gets them from its next writer.
      if (mode != OpenMode::kReadOnly && sqlite) {
        // A writer never appends to a damaged file: it would bury good data under new pages.
        if (!KnownUndamaged(path)) {
          Statement check(*db_, "PRAGMA quick_check(1)");
          if (check.Step() && check.Text(0) != "ok")
            ThrowBadInput("archive.damaged",
                          DamagedArchiveMessage(path + ": quick_check: " + check.Text(0)));
        }
        undamaged_.Arm(path);
        sqlite_db().EnableWal();
        db_->Exec(kOwnerTable);
        db_->Exec(kPassportTable);
        db_->Exec(kCertificateTables);
        db_->Exec(kAuditTable);
        db_->Exec(kEquipmentTable);
      }
    }
    has_owner_table_ = db_->HasTable("session_owners");
    has_passport_table_ = db_->HasTable("stand_passports");
    has_lab_tables_ = db_->HasTable("certificate_numbers");
    has_audit_table_ = db_->HasTable("audit");
    has_equipment_table_ = db_->HasTable("equipment");
  } catch (const dtg::Error& e) {
    if (e.id() != "archive.not-sqlite") throw;
    ThrowBadInput("archive.not-an-archive",
                  path + ": not an archive of dtgcal: " + e.message_template());
  }
}

SqliteDb& Archive::sqlite_db() {
  if (db_->backend() != SqlBackend::kSqlite)
    ThrowBadInput("archive.backend", db_->path() + ": not a SQLite archive");
  return static_cast<SqliteDb&>(*db_);
}

bool Archive::on_server() const { return db_->backend() == SqlBackend::kPostgres; }

std::int64_t Archive::EnsureSerial(const std::string& table, const std::string& serial) {
  Statement(*db_, "INSERT INTO " + table +
                      " (serial, first_seen_utc) VALUES (?1, ?2) ON CONFLICT (serial) DO NOTHING")
      .Bind(1, serial)
      .Bind(2, UtcNow())
      .Run();
  Statement q(*db_, "SELECT id FROM " + table + " WHERE serial = ?1");
  q.Bind(1, serial);
  q.Step();
  return q.Int(0);
}

std::int64_t Archive::CreateSession(const SessionRecord& s,
                                    const std::vector<PositionRecord>& positions, NameClash clash,
                                    std::string* name_used) {
  Transaction tx(*db_);  // BEGIN IMMEDIATE: no other writer between the check and the insert
  std::string name = s.name;
  for (int n = 2; FindSession(name); ++n) {
    if (clash == NameClash::kRefuse)
      ThrowBadField("archive.session-exists",
                    db_->path() + ": session '" + s.name + "' already exists; resume it (" +
                        RequestField("resume", s.name) + ") or choose another " +
                        RequestField("session"),
                    {"session", s.name, "", "", {{"resume", s.name}, {"session", ""}}});
    name = s.name + "-" + std::to_string(n);
  }
  const std::int64_t stand_id = EnsureSerial("stands", s.stand_serial);
  const std::int64_t gyro_id = EnsureSerial("gyros", s.gyro_serial);
  Statement insert_session(
      *db_,
      "INSERT INTO sessions (name, stand_id, gyro_id, plan_yaml, plan_name, "
      "site_json, operator, software_version, backend, backend_options_json, state, "
      "created_utc, planned_duration_s) VALUES "
      "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13) RETURNING id");
  insert_session.Bind(1, name)
      .Bind(2, stand_id)
      .Bind(3, gyro_id)
      .Bind(4, s.plan_yaml)
      .Bind(5, s.plan_name)
      .Bind(6, s.site_json)
      .Bind(7, s.operator_name)
      .Bind(8, s.software_version)
      .Bind(9, s.backend)
      .Bind(10, s.backend_options_json)
      .Bind(11, s.state)
      .Bind(12, UtcNow())
      .Bind(13, s.planned_duration_s);
  insert_session.Step();
  const std::int64_t session_id = insert_session.Int(0);
  insert_session.Reset();
  WriteOwner(session_id, CurrentProcess());
  TakeOwnerLock(session_id);  // a new id: nobody else holds it
  Statement insert(*db_,
                   "INSERT INTO positions (session_id, seq, start_id, label, theta_deg, "
                   "phi_deg, base_azimuth_deg, dwell_s, settle_s, planned_samples) VALUES "
                   "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
  for (const PositionRecord& p : positions) {
    insert.Bind(1, session_id)
        .Bind(2, static_cast<std::int64_t>(p.seq))
        .Bind(3, p.start_id)
        .Bind(4, p.label)
        .Bind(5, p.theta_deg)
        .Bind(6, p.phi_deg)
        .Bind(7, p.base_azimuth_deg)
        .Bind(8, p.dwell_s)
        .Bind(9, p.settle_s)
        .Bind(10, p.planned_samples)
        .Run();
  }
  Audit("session.create", session_id, 0,
        name + ": plan " + s.plan_name + ", backend " + s.backend + ", operator " +
            s.operator_name + ", stand " + s.stand_serial + ", gyro " + s.gyro_serial);
  tx.Commit();
  if (name_used) *name_used = name;
  return session_id;
}

std::optional<SessionRecord> Archive::FindSession(const std::string& name) {
  SessionRecord found;
  {
    Statement q(*db_, std::string(kSessionColumns) + "WHERE s.name = ?1");
    q.Bind(1, name);
    if (!q.Step()) return std::nullopt;
    found = ReadSession(q);
  }
  return Resolved(found);
}

std::vector<SessionRecord> Archive::Sessions() {
  std::vector<SessionRecord> out;
  {
    Statement q(*db_, std::string(kSessionColumns) + "ORDER BY s.id");
    while (q.Step()) out.push_back(ReadSession(q));
  }
  for (SessionRecord& s : out) s = Resolved(s);
  return out;
}

SessionRecord Archive::Resolved(SessionRecord session) {
  // Only a session some process was running can be orphaned; the stored row is not changed
  // (a reader may be read-only), the next run or resume writes the real state.
  if (session.state != "running" && session.state != "new") return session;
  const std::optional<ProcessIdentity> owner = Owner(session.id);
  if (owner && !OwnerAlive(session.id, *owner)) {
    session.state = "interrupted";
    session.orphaned = true;
  }
  return session;
}

bool Archive::OwnerAlive(std::int64_t session_id, const ProcessIdentity& owner) {
  // This machine's kernel knows best about its own processes.
  const Liveness here = Check(owner);
  if (here != Liveness::kUnknown) return here == Liveness::kAlive;
  // Another host's process in a file: nothing here can tell, so the stored state stands.
  if (!on_server()) return true;
  // Another host's process, on a server: alive while its connection holds the session's owner
  // lock. A process killed (kill -9, a crash, a power cut) loses its connection, and the server
  // releases the lock when it notices (at once for a closed socket; after the TCP keepalive for
  // a host that vanished).
  Statement q(*db_,
              "SELECT count(*) FROM pg_catalog.pg_locks WHERE locktype = 'advisory' AND granted "
              "AND database = (SELECT oid FROM pg_catalog.pg_database WHERE datname = "
              "current_database()) AND classid::bigint = ?1 AND objid::bigint = ?2 AND "
              "objsubid = 2");
  q.Bind(1, static_cast<std::int64_t>(kPgOwnerLockKey)).Bind(2, session_id);
  q.Step();
  return q.Int(0) > 0;
}

std::optional<ProcessIdentity> Archive::Owner(std::int64_t session_id) {
  if (!has_owner_table_) return std::nullopt;
  Statement q(*db_,
              "SELECT pid, boot_id, host, start_ticks FROM session_owners "
              "WHERE session_id = ?1");
  q.Bind(1, session_id);
  if (!q.Step()) return std::nullopt;
  return ProcessIdentity{q.Int(0), q.Text(1), q.Text(2), q.Int(3)};
}

bool Archive::TakeOwnerLock(std::int64_t session_id) {
  if (!on_server()) return true;
  // A session-level lock: held until this connection ends, whatever transactions do.
  Statement q(*db_, "SELECT pg_try_advisory_lock(?1::int, ?2::int)");
  q.Bind(1, static_cast<std::int64_t>(kPgOwnerLockKey)).Bind(2, session_id);
  q.Step();
  return q.Int(0) == 1;
}

void Archive::ReleaseOwnerLock(std::int64_t session_id) {
  Statement q(*db_, "SELECT pg_advisory_unlock(?1::int, ?2::int)");
  q.Bind(1, static_cast<std::int64_t>(kPgOwnerLockKey)).Bind(2, session_id);
  q.Run();
}

void Archive::WriteOwner(std::int64_t session_id, const ProcessIdentity& owner) {
  Statement(*db_,
            "INSERT INTO session_owners (session_id, pid, boot_id, host, start_ticks, "
            "claimed_utc) VALUES (?1, ?2, ?3, ?4, ?5, ?6) ON CONFLICT (session_id) DO UPDATE SET "
            "pid = excluded.pid, boot_id = excluded.boot_id, host = excluded.host, "
            "start_ticks = excluded.start_ticks, claimed_utc = excluded.claimed_utc")
      .Bind(1, session_id)
      .Bind(2, owner.pid)
      .Bind(3, owner.boot_id)
      .Bind(4, owner.host)
      .Bind(5, owner.start_ticks)
      .Bind(6, UtcNow())
      .Run();
}

void Archive::ClaimSession(std::int64_t session_id) {
  Transaction tx(*db_);  // no other process between the check and the claim
  const ProcessIdentity self = CurrentProcess();
  const std::optional<ProcessIdentity> owner = Owner(session_id);
  const bool is_self = owner && owner->pid == self.pid && owner->host == self.host &&
                       owner->boot_id == self.boot_id && owner->start_ticks == self.start_ticks;
  // On a server the owner lock decides for a process of another host: taken here, the owner's
  // connection is gone; refused, it still runs (another connection of this process is this
  // process).
  const bool locked = TakeOwnerLock(session_id);
  bool alive = false;
  if (owner && !is_self) {
    const Liveness here = Check(*owner);
    alive = here == Liveness::kAlive || (here == Liveness::kUnknown && on_server() && !locked);
  }
  if (alive) {
    if (locked && on_server()) ReleaseOwnerLock(session_id);
    ThrowBadInput("archive.session-busy",
                  db_->path() + ": the session is being run by process " +
                      std::to_string(owner->pid) + " on " + owner->host +
                      "; wait for it or stop it (Ctrl-C, kill PID) before resuming");
  }
  WriteOwner(session_id, self);
  Audit("session.claim", session_id, 0,
        "process " + std::to_string(self.pid) + " on " + self.host +
            (owner && !is_self
                 ? " (after process " + std::to_string(owner->pid) + " on " + owner->host + ")"
                 : ""));
  tx.Commit();
}

void Archive::SetSessionState(std::int64_t session_id, const std::string& state) {
  Statement(*db_, "UPDATE sessions SET state = ?2 WHERE id = ?1")
      .Bind(1, session_id)
      .Bind(2, state)
      .Run();
}

void Archive::AddActualDuration(std::int64_t session_id, double seconds) {
  Statement(*db_,
            "UPDATE sessions SET actual_duration_s = actual_duration_s + ?2 "
            "WHERE id = ?1")
      .Bind(1, session_id)
      .Bind(2, seconds)
      .Run();
}

std::vector<PositionRecord> Archive::Positions(std::int64_t session_id) {
  Statement q(*db_,
              "SELECT id, seq, start_id, label, theta_deg, phi_deg, base_azimuth_deg, "
              "dwell_s, settle_s, planned_samples FROM positions WHERE session_id = ?1 "
              "ORDER BY seq");
  q.Bind(1, session_id);
  std::vector<PositionRecord> out;
  while (q.Step()) {
    out.push_back(ReadPosition(q));
  }
  return out;
}

std::string Archive::NewTurnOn(std::int64_t session_id, const std::string& start_id) {
  // The write lock first (BEGIN IMMEDIATE waits for it): a read left open while writing would be
  // refused at once when another process writes (SQLite cannot promote it without a deadlock),
  // and no other process may take the same turn-on number between the count and the insert.
  Transaction tx(*db_);
  std::int64_t n = 0;
  {
    Statement count(*db_,
                    "SELECT count(*) FROM turn_ons WHERE session_id = ?1 AND "
                    "start_id = ?2");
    count.Bind(1, session_id).Bind(2, start_id);
    count.Step();
    n = count.Int(0);
  }
  const std::string name = n == 0 ? start_id : start_id + "." + std::to_string(n + 1);
  Statement(*db_,
            "INSERT INTO turn_ons (session_id, start_id, name, created_utc) "
            "VALUES (?1, ?2, ?3, ?4)")
      .Bind(1, session_id)
      .Bind(2, start_id)
      .Bind(3, name)
      .Bind(4, UtcNow())
      .Run();
  tx.Commit();
  return name;
}

std::int64_t Archive::BeginMeasurement(std::int64_t position_id, const std::string& turn_on) {
  Statement insert(*db_,
                   "INSERT INTO measurements (position_id, turn_on_id, state, started_utc) "
                   "SELECT ?1, t.id, 'measuring', ?3 FROM turn_ons t JOIN positions p "
                   "ON p.session_id = t.session_id WHERE p.id = ?1 AND t.name = ?2 RETURNING id");
  insert.Bind(1, position_id).Bind(2, turn_on).Bind(3, UtcNow());
  if (!insert.Step())
    ThrowBadInput("archive.turn-on", db_->path() + ": no turn-on '" + turn_on + "' in the session");
  const std::int64_t id = insert.Int(0);
  insert.Reset();
  return id;
}

void Archive::AppendChunk(std::int64_t measurement_id, const std::vector<CurrentSample>& samples) {
  AppendChunks(measurement_id, samples, samples.size());
}

void Archive::AppendChunks(std::int64_t measurement_id, const std::vector<CurrentSample>& samples,
                           std::size_t chunk_size) {
  if (samples.empty()) return;
  if (chunk_size == 0) ThrowBadInput("archive.chunk-size", "a chunk must hold at least one sample");
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (samples[i].seq != samples[0].seq + i)
      ThrowBadInput("archive.chunk-gap", "a chunk of samples is not contiguous in seq");
  // One transaction for every chunk: one fsync however many chunks, and all-or-nothing.
  Transaction tx(*db_);
  Statement insert(*db_,
                   "INSERT INTO sample_chunks (measurement_id, first_seq, count, data) "
                   "VALUES (?1, ?2, ?3, ?4)");
  for (std::size_t first = 0; first < samples.size(); first += chunk_size) {
    const std::vector<CurrentSample> chunk(
        samples.begin() + static_cast<std::ptrdiff_t>(first),
        samples.begin() +
            static_cast<std::ptrdiff_t>(std::min(samples.size(), first + chunk_size)));
    const std::vector<unsigned char> blob = PackSamples(chunk);
    insert.Bind(1, measurement_id)
        .Bind(2, static_cast<std::int64_t>(chunk[0].seq))
        .Bind(3, static_cast<std::int64_t>(chunk.size()))
        .BindBlob(4, blob.data(), blob.size())
        .Run();
  }
  tx.Commit();
}

void Archive::CompleteMeasurement(std::int64_t measurement_id) {
  Transaction tx(*db_);
  Statement(*db_,
            "UPDATE measurements SET state = 'superseded' WHERE state = 'complete' "
            "AND position_id = (SELECT position_id FROM measurements WHERE id = ?1)")
      .Bind(1, measurement_id)
      .Run();
  Statement(*db_, "UPDATE measurements SET state = 'complete', ended_utc = ?2 WHERE id = ?1")
      .Bind(1, measurement_id)
      .Bind(2, UtcNow())
      .Run();
  tx.Commit();
}

int Archive::AbortOpenMeasurements(std::int64_t session_id) {
  Statement(*db_,
            "UPDATE measurements SET state = 'aborted', ended_utc = ?2 "
            "WHERE state = 'measuring' AND position_id IN "
            "(SELECT id FROM positions WHERE session_id = ?1)")
      .Bind(1, session_id)
      .Bind(2, UtcNow())
      .Run();
  return db_->Changes();
}

void Archive::Supersede(std::int64_t measurement_id) {
  Statement(*db_, "UPDATE measurements SET state = 'superseded' WHERE id = ?1")
      .Bind(1, measurement_id)
      .Run();
}

std::vector<MeasurementRecord> Archive::Measurements(std::int64_t position_id) {
  Statement q(*db_,
              "SELECT m.id, m.position_id, t.name, m.state, "
              "(SELECT COALESCE(SUM(count), 0) FROM sample_chunks c "
              "WHERE c.measurement_id = m.id) FROM measurements m "
              "JOIN turn_ons t ON t.id = m.turn_on_id WHERE m.position_id = ?1 "
              "ORDER BY m.id");
  q.Bind(1, position_id);
  std::vector<MeasurementRecord> out;
  while (q.Step()) {
    MeasurementRecord m;
    m.id = q.Int(0);
    m.position_id = q.Int(1);
    m.turn_on = q.Text(2);
    m.state = q.Text(3);
    m.samples = q.Int(4);
    out.push_back(m);
  }
  return out;
}

std::vector<PositionMeasurements> Archive::PositionsWithMeasurements(std::int64_t session_id) {
  Statement q(*db_,
              "SELECT p.id, p.seq, p.start_id, p.label, p.theta_deg, p.phi_deg, "
              "p.base_azimuth_deg, p.dwell_s, p.settle_s, p.planned_samples, m.id, t.name, "
              "m.state, (SELECT COALESCE(SUM(count), 0) FROM sample_chunks c "
              "WHERE c.measurement_id = m.id) FROM positions p "
              "LEFT JOIN measurements m ON m.position_id = p.id "
              "LEFT JOIN turn_ons t ON t.id = m.turn_on_id WHERE p.session_id = ?1 "
              "ORDER BY p.seq, m.id");
  q.Bind(1, session_id);
  std::vector<PositionMeasurements> out;
  while (q.Step()) {
    const std::int64_t position_id = q.Int(0);
    if (out.empty() || out.back().position.id != position_id) {
      out.push_back({ReadPosition(q), {}});
    }
    if (q.IsNull(10)) continue;  // a position not measured yet
    MeasurementRecord m;
    m.id = q.Int(10);
    m.position_id = position_id;
    m.turn_on = q.Text(11);
    m.state = q.Text(12);
    m.samples = q.Int(13);
    out.back().measurements.push_back(m);
  }
  return out;
}

std::optional<MeasurementRecord> Archive::CompleteMeasurementOf(std::int64_t position_id) {
  for (const MeasurementRecord& m : Measurements(position_id))
    if (m.state == "complete") return m;
  return std::nullopt;
}

std::vector<CurrentSample> Archive::Samples(std::int64_t measurement_id) {
  Statement q(*db_,
              "SELECT first_seq, count, data FROM sample_chunks "
              "WHERE measurement_id = ?1 ORDER BY first_seq");
  q.Bind(1, measurement_id);
  std::vector<CurrentSample> out;
  while (q.Step()) {
    const std::uint64_t first = static_cast<std::uint64_t>(q.Int(0));
    const std::int64_t count = q.Int(1);
    const std::vector<unsigned char> blob = q.Blob(2);
    if (static_cast<std::int64_t>(blob.size()) != 24 * count)
      ThrowBadInput("archive.damaged", db_->path() + ": a sample chunk has the wrong size");
    for (std::int64_t i = 0; i < count; ++i) {
      double v[3];
      std::memcpy(v, blob.data() + 24 * i, 24);
      out.push_back({first + static_cast<std::uint64_t>(i), v[0], v[1], v[2]});
    }
  }
  return out;
}

void Archive::LogEvent(std::int64_t session_id, const std::string& kind,
                       const std::string& message) {
  Statement(*db_,
            "INSERT INTO events (session_id, time_utc, kind, message) "
            "VALUES (?1, ?2, ?3, ?4)")
      .Bind(1, session_id)
      .Bind(2, UtcNow())
      .Bind(3, kind)
      .Bind(4, message)
      .Run();
}

std::vector<EventRecord> Archive::Events(std::int64_t session_id) {
  Statement q(*db_,
              "SELECT time_utc, kind, message FROM events WHERE session_id = ?1 "
              "ORDER BY id");
  q.Bind(1, session_id);
  std::vector<EventRecord> out;
  while (q.Step()) out.push_back({q.Text(0), q.Text(1), q.Text(2)});
  return out;
}

std::int64_t Archive::AppendResult(std::int64_t session_id, const std::string& method,
                                   const std::string& json) {
  Transaction tx(*db_);  // the result and its audit entry together
  Statement insert(*db_,
                   "INSERT INTO results (session_id, created_utc, method, json) "
                   "VALUES (?1, ?2, ?3, ?4) RETURNING id");
  insert.Bind(1, session_id).Bind(2, UtcNow()).Bind(3, method).Bind(4, json);
  insert.Step();
  const std::int64_t id = insert.Int(0);
  insert.Reset();
  Audit("result.store", session_id, id, "result " + std::to_string(id) + " (" + method + ")");
  tx.Commit();
  return id;
}

std::vector<ResultRecord> Archive::Results(std::int64_t session_id) {
  Statement q(*db_,
              "SELECT id, created_utc, method, json FROM results WHERE session_id = ?1 "
              "ORDER BY id");
  q.Bind(1, session_id);
  std::vector<ResultRecord> out;
  while (q.Step()) out.push_back({q.Int(0), q.Text(1), q.Text(2), q.Text(3)});
  return out;
}

int Archive::AppendPassport(const std::string& stand_serial, const std::string& model,
                            const std::string& sources_json, const std::string& json) {
  Transaction tx(*db_);  // BEGIN IMMEDIATE: two writers never take one version number
  const std::int64_t stand_id = EnsureSerial("stands", stand_serial);
  Statement last(*db_, "SELECT coalesce(max(version), 0) FROM stand_passports WHERE stand_id = ?1");
  last.Bind(1, stand_id);
  last.Step();
  const int version = static_cast<int>(last.Int(0)) + 1;
  last.Reset();
  Statement(*db_,
            "INSERT INTO stand_passports (stand_id, version, created_utc, model, "
            "sources_json, json) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
      .Bind(1, stand_id)
      .Bind(2, static_cast<std::int64_t>(version))
      .Bind(3, UtcNow())
      .Bind(4, model)
      .Bind(5, sources_json)
      .Bind(6, json)
      .Run();
  Audit("passport.version", 0, 0,
        "stand " + stand_serial + " version " + std::to_string(version) + " (" + model + ")");
  tx.Commit();
  return version;
}

std::vector<PassportRecord> Archive::Passports(const std::string& stand_serial) {
  std::vector<PassportRecord> out;
  if (!has_passport_table_) return out;
  Statement q(*db_,
              "SELECT st.serial, p.version, p.created_utc, p.model, p.sources_json, p.json "
              "FROM stand_passports p JOIN stands st ON st.id = p.stand_id "
              "WHERE ?1 = '' OR st.serial = ?1 ORDER BY st.serial, p.version");
  q.Bind(1, stand_serial);
  while (q.Step())
    out.push_back(
        {q.Text(0), static_cast<int>(q.Int(1)), q.Text(2), q.Text(3), q.Text(4), q.Text(5)});
  return out;
}

std::optional<PassportRecord> Archive::CurrentPassport(const std::string& stand_serial) {
  std::vector<PassportRecord> all = Passports(stand_serial);
  if (all.empty() || stand_serial.empty()) return std::nullopt;
  return all.back();
}

}  // namespace dtg::hw
