#include "dtg/hw/archive/session_buffer.h"

#include <fcntl.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <regex>
#include <set>

#include "dtg/error.h"
#include "dtg/hw/archive/pg_db.h"
#include "dtg/hw/archive/process_identity.h"
#include "dtg/hw/archive/sqlite_db.h"
#include "dtg/hw/hw_error.h"

namespace dtg::hw {

namespace {

constexpr const char* kFormat = "dtg-session-buffer";
constexpr const char* kVersion = "1";
constexpr const char* kPlaceLead =
    "while the archive's server cannot be reached, this run writes to ";
constexpr const char* kMarkerKind = "buffer-upload";

// Rollback journal (not WAL): the file is one writer's, and a removed buffer must leave no -wal
// file that SQLite would replay into the next buffer of the same name.
constexpr const char* kBufferSchema = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE ops (seq INTEGER PRIMARY KEY, op TEXT NOT NULL, time_utc TEXT NOT NULL,
  measurement INTEGER, position INTEGER, name TEXT, text TEXT, value REAL, first_seq INTEGER,
  count INTEGER, data BLOB);
)sql";

// One write of the log. op: turn-on (name, text = its start), measurement (measurement = its
// local id, position, name = its turn-on), chunk (measurement, first_seq, count, data), complete
// (measurement), abort-open, state (name), duration (value, s), event (name = kind, text).
struct Op {
  std::int64_t seq = 0;
  std::string op, time_utc;
  std::int64_t measurement = 0, position = 0;
  std::string name, text;
  double value = 0.0;
  std::int64_t first_seq = 0, count = 0;
  std::vector<unsigned char> data;
};

std::string HexId() {
  std::random_device device;
  char text[17];
  std::snprintf(text, sizeof text, "%08x%08x", device(), device());
  return text;
}

std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

bool SameProcess(const ProcessIdentity& a, const ProcessIdentity& b) {
  return a.pid == b.pid && a.host == b.host && a.boot_id == b.boot_id &&
         a.start_ticks == b.start_ticks;
}

// mkdir -p with 0700 for what it makes: a buffer holds a lab's measurements.
void MakeDirectories(const std::string& dir) {
  std::string partial;
  std::size_t from = 0;
  while (from <= dir.size()) {
    const std::size_t slash = dir.find('/', from);
    const std::size_t end = slash == std::string::npos ? dir.size() : slash;
    partial = dir.substr(0, end);
    if (!partial.empty() && ::mkdir(partial.c_str(), 0700) != 0 && errno != EEXIST)
      ThrowHardware("archive.buffer-io",
                    "cannot make the directory " + partial + ": " + std::strerror(errno));
    if (slash == std::string::npos) break;
    from = slash + 1;
  }
}

std::string Meta(SqlDb& db, const std::string& key) {
  Statement q(db, "SELECT value FROM meta WHERE key = ?1");
  q.Bind(1, key);
  return q.Step() ? q.Text(0) : "";
}

void CheckFormat(SqlDb& db, const std::string& path) {
  bool ok = false;
  try {
    ok = db.HasTable("meta") && db.HasTable("ops") && Meta(db, "format") == kFormat;
  } catch (const dtg::Error&) {
    ok = false;
  }
  if (!ok) ThrowBadInput("archive.buffer-format", path + ": not a session buffer of dtgcal");
  if (Meta(db, "version") != kVersion)
    ThrowBadInput("archive.buffer-format", path + ": session buffer version " +
                                               Meta(db, "version") +
                                               " is not supported (expected " + kVersion + ")");
}

std::int64_t MetaInt(SqlDb& db, const std::string& key) {
  return std::strtoll(Meta(db, key).c_str(), nullptr, 10);
}

// The marker of an upload: "buffer ID ops A..B uploaded from HOST:PATH: ...; ids L=S,L=S".
struct Marker {
  std::int64_t last = 0;
  std::map<std::int64_t, std::int64_t> ids;
};

Marker LatestMarker(SqlDb& db, std::int64_t session_id, const std::string& buffer_id) {
  Marker m;
  Statement q(db,
              "SELECT message FROM events WHERE session_id = ?1 AND kind = ?2 AND message LIKE ?3 "
              "ORDER BY id DESC LIMIT 1");
  q.Bind(1, session_id).Bind(2, std::string(kMarkerKind)).Bind(3, "buffer " + buffer_id + " %");
  if (!q.Step()) return m;
  const std::string message = q.Text(0);
  std::smatch match;
  if (std::regex_search(message, match, std::regex(" ops [0-9]+\\.\\.([0-9]+) ")))
    m.last = std::strtoll(match[1].str().c_str(), nullptr, 10);
  const std::size_t ids = message.rfind("; ids ");
  if (ids != std::string::npos) {
    const std::string list = message.substr(ids + 6);
    static const std::regex pair("(-?[0-9]+)=([0-9]+)");
    for (auto it = std::sregex_iterator(list.begin(), list.end(), pair);
         it != std::sregex_iterator(); ++it)
      m.ids[std::strtoll((*it)[1].str().c_str(), nullptr, 10)] =
          std::strtoll((*it)[2].str().c_str(), nullptr, 10);
  }
  return m;
}

Op ReadOp(const Statement& q) {
  Op o;
  o.seq = q.Int(0);
  o.op = q.Text(1);
  o.time_utc = q.Text(2);
  o.measurement = q.Int(3);
  o.position = q.Int(4);
  o.name = q.Text(5);
  o.text = q.Text(6);
  o.value = q.Real(7);
  o.first_seq = q.Int(8);
  o.count = q.Int(9);
  if (o.op == "chunk") o.data = q.Blob(10);
  return o;
}

void RemoveBufferFile(const std::string& path) {
  // The journal first: a hot journal left beside a new file of the same name would be rolled
  // into it.
  ::unlink((path + "-journal").c_str());
  if (::unlink(path.c_str()) != 0 && errno != ENOENT)
    ThrowHardware("archive.buffer-io",
                  "cannot remove the uploaded buffer " + path + ": " + std::strerror(errno));
}

std::string Plural(std::int64_t n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// Another run may have measured the session while this buffer waited (a resume on another
// host): its measurements, begun after the last one this buffer's process saw, are not ours.
// Uploading would then measure positions twice; refused, the file kept. A measurement row
// without samples, never completed, is harmless (a commit the lost connection hid).
void RefuseIfMeasuredElsewhere(SqlDb& server, SqlDb& buffer, const SessionRecord& session,
                               const std::string& path,
                               const std::map<std::int64_t, std::int64_t>& uploaded_ids) {
  std::set<std::int64_t> ours;
  for (const auto& [local, id] : uploaded_ids) ours.insert(id);
  Statement q(server,
              "SELECT m.id, p.label, m.state FROM measurements m JOIN positions p ON p.id = "
              "m.position_id WHERE p.session_id = ?1 AND m.id > ?2 AND (m.state IN "
              "('complete', 'superseded') OR EXISTS (SELECT 1 FROM sample_chunks c WHERE "
              "c.measurement_id = m.id)) ORDER BY m.id");
  q.Bind(1, session.id).Bind(2, MetaInt(buffer, "server_last_measurement"));
  while (q.Step())
    if (!ours.count(q.Int(0)))
      ThrowBadInput("archive.buffer-stale",
                    path + ": session '" + session.name +
                        "' was measured by another run after this buffer began (measurement " +
                        std::to_string(q.Int(0)) + " of position " + q.Text(1) + ", " + q.Text(2) +
                        "): the buffer's writes are not uploaded, they would measure positions "
                        "twice; the file is kept");
}

// The marker of an upload of writes first..last, stored by `event` in the upload's transaction:
// it is stored exactly when the writes are.
void WriteMarker(Statement& event, SqlDb& buffer, const SessionRecord& session,
                 const std::string& path, const std::string& buffer_id, std::int64_t first,
                 std::int64_t last, const UploadReport& r) {
  std::string ids;
  for (const auto& [local, id] : r.ids)
    ids += (ids.empty() ? "" : ",") + std::to_string(local) + "=" + std::to_string(id);
  std::string message = "buffer " + buffer_id + " ops " + std::to_string(first) + ".." +
                        std::to_string(last) + " uploaded from " + Meta(buffer, "host") + ":" +
                        path + " (buffered since " + Meta(buffer, "created_utc") +
                        "): " + Plural(r.turn_ons, "turn-on") + ", " +
                        Plural(r.measurements, "measurement") + ", " + Plural(r.chunks, "chunk") +
                        " of " + Plural(r.samples, "sample") + ", " + Plural(r.events, "event");
  if (!ids.empty()) message += "; ids " + ids;
  event.Bind(1, session.id)
      .Bind(2, UtcNow())
      .Bind(3, std::string(kMarkerKind))
      .Bind(4, message)
      .Run();
}

// Stores the writes after the marker's in the caller's transaction; returns what was stored.
UploadReport ApplyOps(SqlDb& server, SqlDb& buffer, const SessionRecord& session,
                      const std::string& path) {
  CheckFormat(buffer, path);
  if (MetaInt(buffer, "session_id") != session.id || Meta(buffer, "session_name") != session.name ||
      Meta(buffer, "session_created_utc") != session.created_utc)
    ThrowBadInput("archive.buffer-session",
                  path + ": a buffer of session '" + Meta(buffer, "session_name") + "' (id " +
                      Meta(buffer, "session_id") + ", created " +
                      Meta(buffer, "session_created_utc") + " in " + Meta(buffer, "archive") +
                      "), not of session '" + session.name + "' of " + server.path());
  const std::string buffer_id = Meta(buffer, "buffer_id");
  UploadReport r;
  const Marker marker = LatestMarker(server, session.id, buffer_id);
  r.ids = marker.ids;
  {
    Statement done(buffer, "SELECT count(*) FROM ops WHERE seq <= ?1");
    done.Bind(1, marker.last);
    done.Step();
    r.already_stored = done.Int(0);
  }
  RefuseIfMeasuredElsewhere(server, buffer, session, path, r.ids);
  auto resolve = [&](std::int64_t id) {
    if (id > 0) return id;
    const auto it = r.ids.find(id);
    if (it == r.ids.end())
      ThrowBadInput("archive.buffer-format", path + ": a write names measurement " +
                                                 std::to_string(id) +
                                                 " that the buffer never began");
    return it->second;
  };
  std::int64_t first = 0, last = 0;
  Statement ops(buffer,
                "SELECT seq, op, time_utc, measurement, position, name, text, value, first_seq, "
                "count, data FROM ops WHERE seq > ?1 ORDER BY seq");
  ops.Bind(1, marker.last);
  Statement turn_on(server,
                    "INSERT INTO turn_ons (session_id, start_id, name, created_utc) VALUES (?1, "
                    "?2, ?3, ?4) ON CONFLICT (session_id, name) DO NOTHING");
  Statement chunk(server,
                  "INSERT INTO sample_chunks (measurement_id, first_seq, count, data) VALUES (?1, "
                  "?2, ?3, ?4) ON CONFLICT (measurement_id, first_seq) DO NOTHING");
  Statement event(server,
                  "INSERT INTO events (session_id, time_utc, kind, message) VALUES (?1, ?2, ?3, "
                  "?4)");
  while (ops.Step()) {
    const Op o = ReadOp(ops);
    if (first == 0) first = o.seq;
    last = o.seq;
    ++r.writes;
    // Each write as the Archive makes it, with the time it was made at the stand. Chunks and
    // turn-ons already there (a commit whose reply the lost connection swallowed) are skipped.
    if (o.op == "turn-on") {
      turn_on.Bind(1, session.id).Bind(2, o.text).Bind(3, o.name).Bind(4, o.time_utc).Run();
      ++r.turn_ons;
    } else if (o.op == "measurement") {
      // A begin whose commit reached the server while its reply was lost left a row of this
      // position and turn-on `measuring`, without samples: the sequencer begins a position once
      // per turn-on, so that row is this one, and is taken rather than made twice.
      Statement lost(server,
                     "SELECT m.id FROM measurements m JOIN turn_ons t ON t.id = m.turn_on_id "
                     "WHERE m.position_id = ?1 AND t.name = ?2 AND t.session_id = ?3 AND "
                     "m.state = 'measuring' AND NOT EXISTS (SELECT 1 FROM sample_chunks c WHERE "
                     "c.measurement_id = m.id) ORDER BY m.id DESC LIMIT 1");
      lost.Bind(1, o.position).Bind(2, o.name).Bind(3, session.id);
      if (lost.Step()) {
        r.ids[o.measurement] = lost.Int(0);
        ++r.measurements;
        continue;
      }
      Statement insert(server,
                       "INSERT INTO measurements (position_id, turn_on_id, state, started_utc) "
                       "SELECT ?1, t.id, 'measuring', ?3 FROM turn_ons t JOIN positions p ON "
                       "p.session_id = t.session_id WHERE p.id = ?1 AND t.name = ?2 AND "
                       "p.session_id = ?4 RETURNING id");
      insert.Bind(1, o.position).Bind(2, o.name).Bind(3, o.time_utc).Bind(4, session.id);
      if (!insert.Step())
        ThrowBadInput("archive.buffer-format", path + ": measurement " + std::to_string(o.seq) +
                                                   " names no position and turn-on '" + o.name +
                                                   "' of the session");
      r.ids[o.measurement] = insert.Int(0);
      ++r.measurements;
    } else if (o.op == "chunk") {
      chunk.Bind(1, resolve(o.measurement))
          .Bind(2, o.first_seq)
          .Bind(3, o.count)
          .BindBlob(4, o.data.data(), o.data.size())
          .Run();
      ++r.chunks;
      r.samples += o.count;
    } else if (o.op == "complete") {
      const std::int64_t id = resolve(o.measurement);
      Statement(server,
                "UPDATE measurements SET state = 'superseded' WHERE state = 'complete' AND "
                "position_id = (SELECT position_id FROM measurements WHERE id = ?1) AND id <> ?1")
          .Bind(1, id)
          .Run();
      Statement(server, "UPDATE measurements SET state = 'complete', ended_utc = ?2 WHERE id = ?1")
          .Bind(1, id)
          .Bind(2, o.time_utc)
          .Run();
    } else if (o.op == "abort-open") {
      Statement(server,
                "UPDATE measurements SET state = 'aborted', ended_utc = ?2 WHERE state = "
                "'measuring' AND position_id IN (SELECT id FROM positions WHERE session_id = ?1)")
          .Bind(1, session.id)
          .Bind(2, o.time_utc)
          .Run();
    } else if (o.op == "state") {
      Statement(server, "UPDATE sessions SET state = ?2 WHERE id = ?1")
          .Bind(1, session.id)
          .Bind(2, o.name)
          .Run();
    } else if (o.op == "duration") {
      Statement(server,
                "UPDATE sessions SET actual_duration_s = actual_duration_s + ?2 WHERE id = ?1")
          .Bind(1, session.id)
          .Bind(2, o.value)
          .Run();
    } else if (o.op == "event") {
      event.Bind(1, session.id).Bind(2, o.time_utc).Bind(3, o.name).Bind(4, o.text).Run();
      ++r.events;
    } else {
      ThrowBadInput("archive.buffer-format",
                    path + ": write " + std::to_string(o.seq) + " is '" + o.op + "'");
    }
  }
  if (r.writes == 0) return r;
  WriteMarker(event, buffer, session, path, buffer_id, first, last, r);
  return r;
}

// libpq's reasons run over several lines, with a hint: the first says what happened.
std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

// A measurement id of the buffer's own that no upload mapped: the caller's mistake.
[[noreturn]] void LocalIdWithoutBuffer(std::int64_t id) {
  ThrowBadInput("archive.buffer-format",
                "measurement " + std::to_string(id) + " was begun in no buffer of this writer");
}

std::string WithConnectTimeout(const std::string& uri, int seconds) {
  // A later keyword of a libpq URI overrides an earlier one.
  return uri + (uri.find('?') == std::string::npos ? "?" : "&") +
         "connect_timeout=" + std::to_string(seconds);
}

}  // namespace

// The open buffer file of a writer that buffers.
class BufferedSessionWriter::File {
 public:
  File(const std::string& path, const SessionRecord& session, const std::string& archive,
       std::int64_t last_server_measurement)
      : path_(path) {
    const std::size_t slash = path.rfind('/');
    if (slash != std::string::npos && slash > 0) MakeDirectories(path.substr(0, slash));
    // A journal without its file is a leftover (a removal cut short): it must not be rolled
    // into the new file.
    ::unlink((path + "-journal").c_str());
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0)
      ThrowHardware("archive.buffer-io",
                    "cannot make the buffer " + path + ": " + std::strerror(errno));
    ::close(fd);
    try {
      db_ = std::make_unique<SqliteDb>(path, OpenMode::kReadWrite);
      Transaction tx(*db_);
      db_->Exec(kBufferSchema);
      const ProcessIdentity self = CurrentProcess();
      const std::vector<std::pair<std::string, std::string>> meta = {
          {"format", kFormat},
          {"version", kVersion},
          {"buffer_id", HexId()},
          {"archive", RedactedUri(archive)},
          {"session_id", std::to_string(session.id)},
          {"session_name", session.name},
          {"session_created_utc", session.created_utc},
          {"host", self.host},
          {"pid", std::to_string(self.pid)},
          {"created_utc", UtcNow()},
          {"server_last_measurement", std::to_string(last_server_measurement)}};
      Statement insert(*db_, "INSERT INTO meta (key, value) VALUES (?1, ?2)");
      for (const auto& [key, value] : meta) insert.Bind(1, key).Bind(2, value).Run();
      tx.Commit();
    } catch (...) {
      db_.reset();
      ::unlink(path.c_str());
      throw;
    }
  }

  // Appends the writes in one transaction (committed, synchronous=FULL, before returning).
  void Append(const std::vector<Op>& ops) {
    Transaction tx(*db_);
    Statement insert(*db_,
                     "INSERT INTO ops (op, time_utc, measurement, position, name, text, value, "
                     "first_seq, count, data) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
    for (const Op& o : ops) {
      insert.Bind(1, o.op)
          .Bind(2, o.time_utc)
          .Bind(3, o.measurement)
          .Bind(4, o.position)
          .Bind(5, o.name)
          .Bind(6, o.text)
          .Bind(7, o.value)
          .Bind(8, o.first_seq)
          .Bind(9, o.count);
      if (o.op == "chunk")
        insert.BindBlob(10, o.data.data(), o.data.size());
      else
        insert.BindNull(10);
      insert.Run();
    }
    tx.Commit();
  }

  SqliteDb& db() { return *db_; }

 private:
  std::string path_;
  std::unique_ptr<SqliteDb> db_;
};

std::string DefaultBufferDir() {
  const char* state = std::getenv("XDG_STATE_HOME");
  if (state && state[0] == '/') return std::string(state) + "/dtgcal/buffers";
  std::string home;
  if (const char* h = std::getenv("HOME"); h && *h) {
    home = h;
  } else if (const passwd* pw = ::getpwuid(::getuid()); pw && pw->pw_dir) {
    home = pw->pw_dir;
  }
  if (home.empty()) return "dtgcal-buffers";
  return home + "/.local/state/dtgcal/buffers";
}

std::string SessionBufferPath(const std::string& dir, const std::string& archive_location,
                              std::int64_t session_id, const std::string& session_name) {
  std::string name;
  for (char c : session_name)
    name +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  if (name.empty() || name[0] == '.') name = "_" + name;
  char hash[9];
  std::snprintf(
      hash, sizeof hash, "%08x",
      static_cast<unsigned>(
          Fnv1a(RedactedUri(archive_location) + "\n" + std::to_string(session_id)) & 0xffffffffu));
  std::string d = dir.empty() ? "." : dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  return d + "/" + name + "-" + hash + ".dtgbuf";
}

std::string BufferEventMessage(const BufferPlace& place) {
  return kPlaceLead + place.host + ":" + place.path;
}

std::optional<BufferPlace> ParseBufferEvent(const std::string& message) {
  const std::string lead = kPlaceLead;
  if (message.rfind(lead, 0) != 0) return std::nullopt;
  const std::string rest = message.substr(lead.size());
  const std::size_t colon = rest.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= rest.size()) return std::nullopt;
  return BufferPlace{rest.substr(0, colon), rest.substr(colon + 1)};
}

std::vector<BufferPlace> RecordedBufferPlaces(Archive& archive, std::int64_t session_id) {
  std::vector<BufferPlace> out;
  Statement q(archive.db(),
              "SELECT message FROM events WHERE session_id = ?1 AND kind = 'buffer' ORDER BY id");
  q.Bind(1, session_id);
  while (q.Step())
    if (const std::optional<BufferPlace> p = ParseBufferEvent(q.Text(0)))
      if (std::none_of(out.begin(), out.end(), [&](const BufferPlace& o) {
            return o.host == p->host && o.path == p->path;
          }))
        out.push_back(*p);
  return out;
}

std::optional<BufferContents> ReadBuffer(const std::string& path, std::int64_t uploaded_through) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  SqliteDb db(path, OpenMode::kReadOnly);
  CheckFormat(db, path);
  BufferContents c;
  c.buffer_id = Meta(db, "buffer_id");
  c.archive = Meta(db, "archive");
  c.session_name = Meta(db, "session_name");
  c.session_created_utc = Meta(db, "session_created_utc");
  c.session_id = MetaInt(db, "session_id");
  c.host = Meta(db, "host");
  c.created_utc = Meta(db, "created_utc");
  Statement q(db,
              "SELECT coalesce(max(seq), 0), count(*), coalesce(sum(op = 'measurement'), 0), "
              "coalesce(sum(CASE WHEN op = 'chunk' THEN count ELSE 0 END), 0), "
              "coalesce(sum(op = 'event'), 0) FROM ops WHERE seq > ?1");
  q.Bind(1, uploaded_through);
  q.Step();
  c.last_write = std::max(q.Int(0), uploaded_through);
  c.writes = q.Int(1);
  c.measurements = q.Int(2);
  c.samples = q.Int(3);
  c.events = q.Int(4);
  return c;
}

std::int64_t UploadedThrough(Archive& archive, std::int64_t session_id,
                             const std::string& buffer_id) {
  return LatestMarker(archive.db(), session_id, buffer_id).last;
}

std::vector<BufferState> SessionBufferStates(Archive& archive, const SessionRecord& session) {
  std::vector<BufferState> out;
  if (!archive.on_server() || session.state == "complete") return out;
  const std::string host = CurrentProcess().host;
  for (const BufferPlace& place : RecordedBufferPlaces(archive, session.id)) {
    BufferState state{place, place.host == host, std::nullopt};
    if (state.here) {
      std::optional<BufferContents> c;
      try {
        c = ReadBuffer(place.path);
        if (c && c->session_id == session.id && c->session_name == session.name)
          c = ReadBuffer(place.path, UploadedThrough(archive, session.id, c->buffer_id));
        else
          c.reset();
      } catch (const dtg::Error&) {
        c.reset();  // removed meanwhile (uploaded), or not ours: nothing of the session waits
      }
      if (!c || c->writes == 0) continue;
      state.waiting = c;
    }
    out.push_back(state);
  }
  return out;
}

UploadReport UploadBuffer(Archive& server, const SessionRecord& session, const std::string& path) {
  UploadReport r;
  {
    SqliteDb buffer(path, OpenMode::kReadWrite);
    // Without the archive's write lock, which every other stand's writer waits for at most
    // lock_timeout: a long buffer must not hold them up. The upload reads nothing another writer
    // could change under it: the session is this process's (claimed), its rows are written by
    // nobody else, and two uploads of one buffer are kept apart by the claim.
    Transaction tx(server.db(), WriteLock::kRowsOnly);
    r = ApplyOps(server.db(), buffer, session, path);
    tx.Commit();
  }
  // Stored (now, or by an earlier upload that could not remove the file): the local copy goes.
  RemoveBufferFile(path);
  return r;
}

BufferedSessionWriter::BufferedSessionWriter(std::unique_ptr<Archive> server, std::string location,
                                             SessionRecord session, std::string path,
                                             std::function<void(const std::string&)> note)
    : server_(std::move(server)),
      location_(std::move(location)),
      session_(std::move(session)),
      path_(std::move(path)),
      note_(std::move(note)) {}

BufferedSessionWriter::~BufferedSessionWriter() = default;

void BufferedSessionWriter::ClaimSession(std::int64_t session_id) {
  if (!server_) ThrowHardware("archive.unreachable", location_ + ": not connected");
  server_->ClaimSession(session_id);
  // What the buffer needs to go on where the server left off: the turn-ons of each start (the
  // next one's name) and the session's last measurement (what is not another run's).
  turn_ons_.clear();
  Statement t(server_->db(),
              "SELECT start_id, count(*) FROM turn_ons WHERE session_id = ?1 GROUP BY start_id");
  t.Bind(1, session_id);
  while (t.Step()) turn_ons_[t.Text(0)] = static_cast<int>(t.Int(1));
  Statement m(server_->db(),
              "SELECT coalesce(max(m.id), 0) FROM measurements m JOIN positions p ON p.id = "
              "m.position_id WHERE p.session_id = ?1");
  m.Bind(1, session_id);
  m.Step();
  last_server_measurement_ = m.Int(0);
}

std::vector<PositionRecord> BufferedSessionWriter::Positions(std::int64_t session_id) {
  if (!server_) ThrowHardware("archive.unreachable", location_ + ": not connected");
  return server_->Positions(session_id);
}

std::optional<MeasurementRecord> BufferedSessionWriter::CompleteMeasurementOf(
    std::int64_t position_id) {
  if (!server_) ThrowHardware("archive.unreachable", location_ + ": not connected");
  return server_->CompleteMeasurementOf(position_id);
}

bool BufferedSessionWriter::Direct(const std::function<void()>& write) {
  MaybeReconnect(false);
  if (buffer_) return false;
  try {
    write();
    return true;
  } catch (const dtg::Error& e) {
    if (e.id() != "archive.unreachable") throw;
    StartBuffering(e);
    return false;
  }
}

void BufferedSessionWriter::StartBuffering(const dtg::Error& cause) {
  server_.reset();  // its connection is gone
  try {
    buffer_ = std::make_unique<File>(path_, session_, location_, last_server_measurement_);
  } catch (const dtg::Error& e) {
    // Nowhere to keep the samples: the run stops as it would without a buffer.
    throw dtg::Error(dtg::ErrorKind::kHardware, "archive.unreachable",
                     cause.message_template() +
                         "; and the local buffer could not be made: " + e.message_template());
  }
  cause_ = FirstLine(cause.message_template());
  since_utc_ = UtcNow();
  next_attempt_ = std::chrono::steady_clock::now() +
                  std::chrono::milliseconds(static_cast<int>(1000 * kBufferRetryInterval_s));
  Op o;
  o.op = "event";
  o.time_utc = since_utc_;
  o.name = "archive";
  o.text = "the archive's server could not be reached (" + cause_ +
           "): the stand measured on, writing into the buffer " + CurrentProcess().host + ":" +
           path_;
  buffer_->Append({o});
  if (note_)
    note_(
        "the archive's server cannot be reached: the stand measures on, writing into the "
        "buffer " +
        path_ + " until the server answers again (tried every " +
        std::to_string(static_cast<int>(kBufferRetryInterval_s)) + " s)");
}

void BufferedSessionWriter::MaybeReconnect(bool force) {
  if (!buffer_ || !taken_.empty()) return;
  if (!force && std::chrono::steady_clock::now() < next_attempt_) return;
  try {
    auto server = std::make_unique<Archive>(WithConnectTimeout(location_, kBufferConnectTimeout_s),
                                            OpenMode::kReadWrite);
    // The server released this process's claim with its connection: another process may have
    // taken the session meanwhile (a resume on another host). Then nothing is uploaded.
    const std::optional<ProcessIdentity> owner = server->Owner(session_.id);
    if (!owner || !SameProcess(*owner, CurrentProcess())) {
      taken_ = "the session was claimed by " +
               (owner ? "process " + std::to_string(owner->pid) + " on " + owner->host
                      : std::string("nobody")) +
               " while this process could not reach the server";
      if (note_) note_(taken_ + ": nothing is uploaded; the stand measures on into the buffer");
      return;
    }
    server->ClaimSession(session_.id);
    UploadReport r;
    {
      Transaction tx(server->db(), WriteLock::kRowsOnly);  // as in UploadBuffer
      r = ApplyOps(server->db(), buffer_->db(), session_, path_);
      tx.Commit();
    }
    buffer_.reset();
    for (const auto& [local, id] : r.ids) ids_[local] = id;
    for (const auto& [local, id] : r.ids)
      last_server_measurement_ = std::max(last_server_measurement_, id);
    server_ = std::move(server);
    RemoveBufferFile(path_);
    last_error_.clear();
    if (note_)
      note_("the archive's server answers again: " + Plural(r.writes, "write") +
            " uploaded from the buffer (" + Plural(r.measurements, "measurement") + ", " +
            Plural(r.samples, "sample") + "); writing to the server again");
  } catch (const dtg::Error& e) {
    last_error_ = FirstLine(e.message_template()) + " [" + e.id() + "]";
    if (e.id() == "archive.session-busy" || e.id() == "archive.buffer-stale") {
      taken_ = e.message_template();
      if (note_) note_(taken_ + ": nothing is uploaded; the stand measures on into the buffer");
    }
    next_attempt_ = std::chrono::steady_clock::now() +
                    std::chrono::milliseconds(static_cast<int>(1000 * kBufferRetryInterval_s));
  }
}

std::int64_t BufferedSessionWriter::Resolved(std::int64_t measurement_id) const {
  const auto it = ids_.find(measurement_id);
  return it == ids_.end() ? measurement_id : it->second;
}

int BufferedSessionWriter::AbortOpenMeasurements(std::int64_t session_id) {
  int n = 0;
  if (Direct([&] { n = server_->AbortOpenMeasurements(session_id); })) return n;
  Op o;
  o.op = "abort-open";
  o.time_utc = UtcNow();
  buffer_->Append({o});
  return 0;  // counted when uploaded
}

void BufferedSessionWriter::SetSessionState(std::int64_t session_id, const std::string& state) {
  if (Direct([&] { server_->SetSessionState(session_id, state); })) return;
  Op o;
  o.op = "state";
  o.time_utc = UtcNow();
  o.name = state;
  buffer_->Append({o});
}

void BufferedSessionWriter::AddActualDuration(std::int64_t session_id, double seconds) {
  if (Direct([&] { server_->AddActualDuration(session_id, seconds); })) return;
  Op o;
  o.op = "duration";
  o.time_utc = UtcNow();
  o.value = seconds;
  buffer_->Append({o});
}

std::string BufferedSessionWriter::NewTurnOn(std::int64_t session_id, const std::string& start_id) {
  std::string name;
  if (Direct([&] { name = server_->NewTurnOn(session_id, start_id); })) {
    ++turn_ons_[start_id];
    return name;
  }
  // Named as the Archive names them (start_id, start_id.2, ...): this process owns the session,
  // so no other turn-on of it is made meanwhile.
  const int n = turn_ons_[start_id]++;
  name = n == 0 ? start_id : start_id + "." + std::to_string(n + 1);
  Op o;
  o.op = "turn-on";
  o.time_utc = UtcNow();
  o.name = name;
  o.text = start_id;
  buffer_->Append({o});
  return name;
}

std::int64_t BufferedSessionWriter::BeginMeasurement(std::int64_t position_id,
                                                     const std::string& turn_on) {
  std::int64_t id = 0;
  if (Direct([&] { id = server_->BeginMeasurement(position_id, turn_on); })) {
    last_server_measurement_ = std::max(last_server_measurement_, id);
    return id;
  }
  Op o;
  o.op = "measurement";
  o.time_utc = UtcNow();
  o.measurement = next_local_id_--;
  o.position = position_id;
  o.name = turn_on;
  buffer_->Append({o});
  return o.measurement;
}

void BufferedSessionWriter::AppendChunks(std::int64_t measurement_id,
                                         const std::vector<CurrentSample>& samples,
                                         std::size_t chunk_size) {
  // The chunks are the frequent writes: the reconnection is tried between them, also for a
  // measurement begun in the buffer (then `id` is the server's once the buffer is uploaded).
  MaybeReconnect(false);
  const std::int64_t id = Resolved(measurement_id);
  if (id > 0 && Direct([&] { server_->AppendChunks(id, samples, chunk_size); })) return;
  if (!buffer_) LocalIdWithoutBuffer(id);
  if (samples.empty()) return;
  if (chunk_size == 0) ThrowBadInput("archive.chunk-size", "a chunk must hold at least one sample");
  std::vector<Op> ops;
  const std::string now = UtcNow();
  for (std::size_t first = 0; first < samples.size(); first += chunk_size) {
    const std::vector<CurrentSample> chunk(
        samples.begin() + static_cast<std::ptrdiff_t>(first),
        samples.begin() +
            static_cast<std::ptrdiff_t>(std::min(samples.size(), first + chunk_size)));
    Op o;
    o.op = "chunk";
    o.time_utc = now;
    o.measurement = id;
    o.first_seq = static_cast<std::int64_t>(chunk[0].seq);
    o.count = static_cast<std::int64_t>(chunk.size());
    o.data = PackSamples(chunk);
    ops.push_back(std::move(o));
  }
  buffer_->Append(ops);
}

void BufferedSessionWriter::CompleteMeasurement(std::int64_t measurement_id) {
  MaybeReconnect(false);
  const std::int64_t id = Resolved(measurement_id);
  if (id > 0 && Direct([&] { server_->CompleteMeasurement(id); })) return;
  if (!buffer_) LocalIdWithoutBuffer(id);
  Op o;
  o.op = "complete";
  o.time_utc = UtcNow();
  o.measurement = id;
  buffer_->Append({o});
}

void BufferedSessionWriter::LogEvent(std::int64_t session_id, const std::string& kind,
                                     const std::string& message) {
  if (Direct([&] { server_->LogEvent(session_id, kind, message); })) return;
  Op o;
  o.op = "event";
  o.time_utc = UtcNow();
  o.name = kind;
  o.text = message;
  buffer_->Append({o});
}

bool BufferedSessionWriter::Finish() {
  MaybeReconnect(true);
  return !buffer_;
}

void BufferedSessionWriter::ThrowBuffered() const {
  std::int64_t writes = 0, measurements = 0, samples = 0;
  if (buffer_) {
    Statement q(buffer_->db(),
                "SELECT count(*), coalesce(sum(op = 'measurement'), 0), coalesce(sum(CASE WHEN "
                "op = 'chunk' THEN count ELSE 0 END), 0) FROM ops");
    q.Step();
    writes = q.Int(0);
    measurements = q.Int(1);
    samples = q.Int(2);
  }
  const std::string held = "session '" + session_.name + "': " + Plural(writes, "write") + " (" +
                           Plural(measurements, "measurement") + " begun, " +
                           Plural(samples, "sample") + ") are kept in the buffer " +
                           CurrentProcess().host + ":" + path_;
  if (!taken_.empty())
    throw dtg::Error(dtg::ErrorKind::kHardware, "archive.buffer-taken",
                     held + ", not uploaded: " + taken_ +
                         "; the file stays: an upload (a resume on this host) stores it only "
                         "while no other run has measured the session since");
  throw dtg::Error(dtg::ErrorKind::kHardware, "archive.buffered",
                   held + ": the archive's server could not be reached since " + since_utc_ +
                       " (last try: " + (last_error_.empty() ? cause_ : last_error_) +
                       "); once it answers, resuming the session on this host (" +
                       RequestField("resume", session_.name) +
                       ") uploads them first, then measures what is missing",
                   Reason::kUnspecified, {}, {"", "", "", "", {{"resume", session_.name}}});
}

}  // namespace dtg::hw
