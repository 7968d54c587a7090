#include "dtg/hw/archive/pg_db.h"

#include <libpq-fe.h>
#include <pg_config_manual.h>  // DEFAULT_PGSOCKET_DIR: where libpq looks without a host

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <regex>

#include "dtg/error.h"
#include "dtg/hw/archive/sqlite_db.h"
#include "dtg/hw/hw_error.h"

namespace dtg::hw {

namespace {

// Type oids of the parameters the archive binds (pg_type.h): typed so that the server never has
// to guess (`SELECT ?1, ...` in an INSERT ... SELECT would otherwise be text).
constexpr unsigned kInt8Oid = 20;
constexpr unsigned kTextOid = 25;
constexpr unsigned kFloat8Oid = 701;
constexpr unsigned kByteaOid = 17;

// The SQLite backend's busy timeout: how long a writer waits for another's lock.
constexpr const char* kLockTimeout = "10s";

// ?N -> $N outside quoted text and identifiers.
std::string DollarParameters(const std::string& sql) {
  std::string out;
  out.reserve(sql.size());
  char quote = 0;
  for (char c : sql) {
    if (quote) {
      if (c == quote) quote = 0;
      out += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      out += c;
    } else {
      out += c == '?' ? '$' : c;
    }
  }
  return out;
}

std::string Trimmed(const char* text) {
  std::string s = text ? text : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

[[noreturn]] void ThrowPg(const std::string& sqlstate, const std::string& message) {
  const std::string cls = sqlstate.substr(0, 2);
  if (cls == "08")
    ThrowHardware("archive.unreachable",
                  message +
                      " (the connection to the archive's server was lost; resume the "
                      "session when the server can be reached)");
  if (sqlstate == "53100")
    ThrowHardware("archive.disk-full", message + " (free space, then resume the session)");
  if (cls == "58" || sqlstate == "XX000") ThrowHardware("archive.io", message);
  if (sqlstate == "XX001" || sqlstate == "XX002") ThrowBadInput("archive.damaged", message);
  if (sqlstate == "55P03" || sqlstate == "40P01" || sqlstate == "40001" || sqlstate == "57014")
    ThrowHardware("archive.busy", message + " (another writer held the archive for more than " +
                                      kLockTimeout +
                                      "; try again, or resume the session, when it is done)");
  if (sqlstate == "42501" || cls == "28")
    ThrowBadInput("archive.permission",
                  message +
                      " (the database role of this connection may not do this: ask the "
                      "lab's archive administrator for a role that may; README)");
  if (cls == "57" && sqlstate != "57014")  // admin shutdown, crash shutdown, cannot connect now
    ThrowHardware("archive.unreachable", message + " (the archive's server is going down)");
  ThrowBadInput("archive.postgresql", message);
}

// "database 'lab' on host /tmp/x port 5432": what a failed connection names.
std::string ServerText(pg_conn* conn) {
  const char* db = PQdb(conn);
  const char* host = PQhost(conn);
  const char* port = PQport(conn);
  return std::string("database '") + (db ? db : "?") + "' on host " +
         (host && *host ? host : "(default socket)") +
         (port && *port ? " port " + std::string(port) : "");
}

}  // namespace

bool IsServerLocation(const std::string& location) {
  return location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0;
}

std::string RedactedUri(const std::string& uri) {
  std::string out = uri;
  // userinfo: scheme://user:password@host
  const std::size_t scheme = out.find("://");
  if (scheme != std::string::npos) {
    const std::size_t start = scheme + 3;
    const std::size_t end = std::min(out.find_first_of("/?", start), out.size());
    const std::size_t at = out.rfind('@', end);
    if (at != std::string::npos && at >= start && at < end) {
      const std::size_t colon = out.find(':', start);
      if (colon < at) out.erase(colon, at - colon);
    }
  }
  // password=... among the query parameters
  return std::regex_replace(out, std::regex("([?&])password=[^&]*&?"), "$1");
}

std::string PgDatabaseIdentity(const std::string& uri) {
  char* error = nullptr;
  PQconninfoOption* given = PQconninfoParse(uri.c_str(), &error);
  if (!given) {
    const std::string why = Trimmed(error);
    PQfreemem(error);
    ThrowBadInput("archive.open", RedactedUri(uri) + ": not a PostgreSQL connection URI: " + why);
  }
  PQconninfoOption* defaults = PQconndefaults();
  auto value = [&](const char* key) {
    for (PQconninfoOption* o = given; o && o->keyword; ++o)
      if (std::strcmp(o->keyword, key) == 0 && o->val && *o->val) return std::string(o->val);
    for (PQconninfoOption* o = defaults; o && o->keyword; ++o)
      if (std::strcmp(o->keyword, key) == 0 && o->val && *o->val) return std::string(o->val);
    return std::string();
  };
  std::string host = value("host"), port = value("port"), db = value("dbname");
  if (db.empty()) db = value("user");  // libpq's default database is the user's name
  PQconninfoFree(given);
  PQconninfoFree(defaults);
  if (port.empty()) port = "5432";
  if (host.empty()) host = DEFAULT_PGSOCKET_DIR;
  if (!host.empty() && host[0] == '/') {
    while (host.size() > 1 && host.back() == '/') host.pop_back();
  } else {
    for (char& c : host) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return host + " " + port + " " + db;
}

PgDb::PgDb(const std::string& uri, OpenMode mode) : location_(RedactedUri(uri)), mode_(mode) {
  // Defaults first, the URI after: its own parameters override them (PQconnectdbParams applies
  // later keywords over earlier ones, and expands the URI where it stands). A server that does
  // not answer is given up after 10 s; an established connection whose server or network
  // vanished fails a statement within 15 s (tcp_user_timeout, keepalives) instead of blocking
  // for the kernel's retransmission timeout (minutes) while the stand measures.
  const char* keywords[] = {
      "connect_timeout",  "tcp_user_timeout", "keepalives_idle", "keepalives_interval",
      "keepalives_count", "application_name", "dbname",          nullptr};
  const char* values[] = {"10", "15000", "10", "5", "3", "dtgcal", uri.c_str(), nullptr};
  conn_ = PQconnectdbParams(keywords, values, 1);
  if (!conn_) ThrowHardware("archive.unreachable", location_ + ": out of memory connecting");
  if (PQstatus(conn_) != CONNECTION_OK) {
    const std::string message = Trimmed(PQerrorMessage(conn_));
    const std::string server = ServerText(conn_);
    PQfinish(conn_);
    conn_ = nullptr;
    const bool refused_login = message.find("authentication failed") != std::string::npos ||
                               message.find("does not exist") != std::string::npos ||
                               message.find("no pg_hba.conf entry") != std::string::npos;
    if (refused_login)
      ThrowBadInput("archive.open", location_ +
                                        ": the archive's server refused the connection to " +
                                        server + ": " + message);
    ThrowHardware("archive.unreachable",
                  location_ + ": cannot reach the archive's server (" + server + "): " + message +
                      " (is the server running and reachable from here? check the URI's host, "
                      "port and database)");
  }
  try {
    // Quiet: NOTICEs (CREATE ... IF NOT EXISTS) are not the user's business.
    std::string setup =
        "SET client_min_messages = warning; SET extra_float_digits = 3; SET lock_timeout = '";
    setup += kLockTimeout;
    setup += "'; SET standard_conforming_strings = on;";
    if (mode == OpenMode::kReadOnly) setup += " SET default_transaction_read_only = on;";
    Exec(setup);
  } catch (...) {
    PQfinish(conn_);
    conn_ = nullptr;
    throw;
  }
}

PgDb::~PgDb() {
  if (conn_) PQfinish(conn_);
}

pg_result* PgDb::Checked(pg_result* result, const std::string& what) {
  const ExecStatusType status = result ? PQresultStatus(result) : PGRES_FATAL_ERROR;
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return result;
  std::string sqlstate;
  std::string message;
  if (result) {
    const char* state = PQresultErrorField(result, PG_DIAG_SQLSTATE);
    sqlstate = state ? state : "";
    const char* primary = PQresultErrorField(result, PG_DIAG_MESSAGE_PRIMARY);
    message = primary ? primary : Trimmed(PQresultErrorMessage(result));
    PQclear(result);
  }
  if (message.empty()) message = Trimmed(PQerrorMessage(conn_));
  // No result, or no SQLSTATE with the connection gone: the server went away.
  if (sqlstate.empty() && PQstatus(conn_) == CONNECTION_BAD) sqlstate = "08006";
  ThrowPg(sqlstate, location_ + ": " + what + ": " + message);
}

std::unique_ptr<SqlStatement> PgDb::Prepare(const std::string& sql) {
  return std::make_unique<PgStatement>(*this, sql);
}

void PgDb::Exec(const std::string& sql) {
  pg_result* r = Checked(PQexec(conn_, sql.c_str()), "a statement of the archive failed");
  const char* n = PQcmdTuples(r);
  changes_ = n && *n ? std::atoi(n) : 0;
  PQclear(r);
}

void PgDb::BeginWrite() {
  // READ COMMITTED after the lock: each statement then sees every commit made before it was
  // taken, as SQLite's writer does after BEGIN IMMEDIATE.
  Exec("BEGIN");
  try {
    Exec("SELECT pg_advisory_xact_lock(" + std::to_string(kPgWriteLockKey) + ", 0)");
  } catch (...) {
    Rollback();
    throw;
  }
}

void PgDb::BeginRead() { Exec("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"); }

void PgDb::Commit() { Exec("COMMIT"); }

void PgDb::Rollback() noexcept {
  if (conn_ && InTransaction()) PQclear(PQexec(conn_, "ROLLBACK"));
}

bool PgDb::InTransaction() const {
  return conn_ && PQtransactionStatus(conn_) != PQTRANS_IDLE &&
         PQtransactionStatus(conn_) != PQTRANS_UNKNOWN;
}

bool PgDb::HasTable(const std::string& name) {
  PgStatement q(*this,
                "SELECT count(*) FROM pg_catalog.pg_tables WHERE schemaname = current_schema() "
                "AND tablename = ?1");
  q.Bind(1, name);
  q.Step();
  return q.Int(0) > 0;
}

std::int64_t PgDb::TableCount() {
  PgStatement q(*this,
                "SELECT count(*) FROM pg_catalog.pg_class c JOIN pg_catalog.pg_namespace n ON "
                "n.oid = c.relnamespace WHERE n.nspname = current_schema() AND c.relkind IN "
                "('r', 'v', 'm', 'p', 'f')");
  q.Step();
  return q.Int(0);
}

PgStatement::PgStatement(PgDb& db, const std::string& sql) : db_(db), sql_(DollarParameters(sql)) {}

PgStatement::~PgStatement() {
  if (result_) PQclear(result_);
}

PgStatement::Param& PgStatement::At(int index) {
  if (index < 1) ThrowBadInput("archive.postgresql", "parameter index below 1");
  if (result_) Reset();  // binding after a step starts the statement again, as in SQLite
  if (params_.size() < static_cast<std::size_t>(index)) params_.resize(index);
  return params_[index - 1];
}

PgStatement& PgStatement::Bind(int index, std::int64_t value) {
  Param& p = At(index);
  p = {false, kInt8Oid, 0, std::to_string(value)};
  return *this;
}

PgStatement& PgStatement::Bind(int index, double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  Param& p = At(index);
  p = {false, kFloat8Oid, 0, text};
  return *this;
}

PgStatement& PgStatement::Bind(int index, const std::string& value) {
  Param& p = At(index);
  p = {false, kTextOid, 0, value};
  return *this;
}

PgStatement& PgStatement::BindBlob(int index, const void* data, std::size_t bytes) {
  Param& p = At(index);
  p = {false, kByteaOid, 1, std::string(static_cast<const char*>(data), bytes)};
  return *this;
}

PgStatement& PgStatement::BindNull(int index) {
  Param& p = At(index);
  p = Param{};
  return *this;
}

bool PgStatement::Step() {
  if (!result_) {
    const int n = static_cast<int>(params_.size());
    std::vector<unsigned> types(n);
    std::vector<const char*> values(n);
    std::vector<int> lengths(n), formats(n);
    for (int i = 0; i < n; ++i) {
      types[i] = params_[i].type;
      values[i] = params_[i].null ? nullptr : params_[i].value.data();
      lengths[i] = static_cast<int>(params_[i].value.size());
      formats[i] = params_[i].format;
    }
    result_ = db_.Checked(PQexecParams(db_.handle(), sql_.c_str(), n, types.data(), values.data(),
                                       lengths.data(), formats.data(), 0),
                          "a query of the archive failed");
    const char* changed = PQcmdTuples(result_);
    db_.set_changes(changed && *changed ? std::atoi(changed) : 0);
    row_ = -1;
  }
  ++row_;
  return row_ < PQntuples(result_);
}

void PgStatement::Run() {
  while (Step()) {
  }
  Reset();
}

void PgStatement::Reset() {
  if (result_) PQclear(result_);
  result_ = nullptr;
  row_ = -1;
  params_.clear();
}

const char* PgStatement::Cell(int column) const {
  if (!result_ || row_ < 0 || row_ >= PQntuples(result_) || column < 0 ||
      column >= PQnfields(result_))
    return nullptr;
  if (PQgetisnull(result_, row_, column)) return nullptr;
  return PQgetvalue(result_, row_, column);
}

std::int64_t PgStatement::Int(int column) const {
  const char* v = Cell(column);
  if (!v) return 0;
  if (std::strcmp(v, "t") == 0) return 1;  // a boolean column
  if (std::strcmp(v, "f") == 0) return 0;
  return std::strtoll(v, nullptr, 10);
}

double PgStatement::Real(int column) const {
  const char* v = Cell(column);
  return v ? std::strtod(v, nullptr) : 0.0;
}

std::string PgStatement::Text(int column) const {
  const char* v = Cell(column);
  if (!v) return "";
  if (PQftype(result_, column) == kByteaOid) {
    const std::vector<unsigned char> b = Blob(column);
    return std::string(b.begin(), b.end());
  }
  return std::string(v, static_cast<std::size_t>(PQgetlength(result_, row_, column)));
}

std::vector<unsigned char> PgStatement::Blob(int column) const {
  const char* v = Cell(column);
  if (!v) return {};
  if (PQftype(result_, column) != kByteaOid)
    return std::vector<unsigned char>(v, v + PQgetlength(result_, row_, column));
  std::size_t n = 0;
  unsigned char* bytes = PQunescapeBytea(reinterpret_cast<const unsigned char*>(v), &n);
  if (!bytes) ThrowHardware("archive.io", db_.path() + ": out of memory reading a blob");
  std::vector<unsigned char> out(bytes, bytes + n);
  PQfreemem(bytes);
  return out;
}

bool PgStatement::IsNull(int column) const {
  return !result_ || row_ < 0 || PQgetisnull(result_, row_, column);
}

std::unique_ptr<SqlDb> OpenSqlDb(const std::string& location, OpenMode mode) {
  if (IsServerLocation(location)) return std::make_unique<PgDb>(location, mode);
  return std::make_unique<SqliteDb>(location, mode);
}

}  // namespace dtg::hw
