// A stand keeps measuring when the network does not (issue 30, item 2). A session on a
// PostgreSQL archive is written through a BufferedSessionWriter: while the server answers, every
// write goes to it directly; when a write fails because the server cannot be reached
// (archive.unreachable), that write and every later one (turn-ons, measurements, chunks,
// completions, events, durations) go to a local SQLite file, the session's buffer, as an ordered
// log with local (negative) ids for the measurements begun there, and the sequencer measures on:
// the gyro is not stopped, no stand time is lost. Every few seconds (between chunks, so a
// reconnection is bounded by a short connect timeout) the server is tried again; once it
// answers, the writer claims the session again (when another process has claimed it meanwhile,
// nothing is uploaded and the session ends with archive.buffer-taken), uploads the log in one
// transaction together with a marker event naming the buffer and the last write uploaded, and
// removes the file. A process killed between the server's commit and the file's removal leaves
// a file whose writes the marker says are stored: the next upload skips them (nothing twice).
//
// The buffer file (docs/formats.md, session buffer): tables meta (key, value) and ops (seq, op,
// time_utc, measurement, position, name, text, value, first_seq, count, data), created 0600 in
// a directory created 0700; the default place is DefaultBufferDir(). At run start the session
// records where its buffer would be (a `buffer` event: host and path), so that readers of the
// archive (sessions, the web view) say where samples not yet on the server are.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/session_writer.h"

namespace dtg::hw {

// Where a stand's buffer is: its host and the file there.
struct BufferPlace {
  std::string host, path;
};

// $XDG_STATE_HOME/dtgcal/buffers, else ~/.local/state/dtgcal/buffers (XDG's default).
std::string DefaultBufferDir();
// DIR/SESSION-HASH.dtgbuf: the session's name (other characters than letters, digits, '.', '-'
// and '_' as '_') and 8 hex digits of a hash of the archive's location and the session's id, so
// that sessions of one name in two archives never share a file.
std::string SessionBufferPath(const std::string& dir, const std::string& archive_location,
                              std::int64_t session_id, const std::string& session_name);

// The message of a session's `buffer` event, and back (nullopt: not one).
std::string BufferEventMessage(const BufferPlace& place);
std::optional<BufferPlace> ParseBufferEvent(const std::string& message);
// Every place the session's runs recorded, oldest first, each once.
std::vector<BufferPlace> RecordedBufferPlaces(Archive& archive, std::int64_t session_id);

// What a buffer file holds: its meta, and what waits in it (writes after `uploaded_through`,
// which a marker of the archive may say are stored already).
struct BufferContents {
  std::string buffer_id, archive, session_name, session_created_utc, host, created_utc;
  std::int64_t session_id = 0;
  std::int64_t last_write = 0;  // seq of the last write (0: none)
  std::int64_t writes = 0;      // waiting
  std::int64_t measurements = 0;
  std::int64_t samples = 0;
  std::int64_t events = 0;
};
// Read-only; nullopt when there is no file at `path`. Throws dtg::Error (bad input,
// archive.buffer-format) for a file that is not a session buffer.
std::optional<BufferContents> ReadBuffer(const std::string& path,
                                         std::int64_t uploaded_through = 0);
// The last write of buffer `buffer_id` that the archive holds (its latest marker; 0: none).
std::int64_t UploadedThrough(Archive& archive, std::int64_t session_id,
                             const std::string& buffer_id);

// What a reader of the archive can say about the buffers of a session that is not complete:
// each place its runs recorded, and for this host's what waits there (a file that holds no
// writes, or none the archive lacks, is left out). Nothing for a file archive.
struct BufferState {
  BufferPlace place;
  bool here = false;                      // this host: the file was looked at
  std::optional<BufferContents> waiting;  // here: what the archive does not hold yet
};
std::vector<BufferState> SessionBufferStates(Archive& archive, const SessionRecord& session);

struct UploadReport {
  std::int64_t writes = 0;  // stored by this upload
  std::int64_t turn_ons = 0, measurements = 0, chunks = 0, samples = 0, events = 0;
  std::int64_t already_stored = 0;  // writes an earlier upload stored (its marker), skipped
  std::map<std::int64_t, std::int64_t> ids;  // local measurement id -> the archive's
};

// Uploads the buffer file at `path` into `server` (connected; this process has claimed
// `session`), in one transaction with its marker, then removes the file. Refuses, storing
// nothing: a file that is not a buffer of `session` (bad input, archive.buffer-session), and a
// session another run measured after the buffer began (bad input, archive.buffer-stale: its
// writes would measure positions twice; the file is kept). An error of the server
// (archive.unreachable...) leaves the file as it was.
UploadReport UploadBuffer(Archive& server, const SessionRecord& session, const std::string& path);

// The reconnection attempts' bounds: every kBufferRetryInterval_s of wall time at most, each
// connection given kBufferConnectTimeout_s (a host that does not answer at all): well inside
// the device's buffer of samples (the simulator's: 600 s of data).
inline constexpr double kBufferRetryInterval_s = 2.0;
inline constexpr int kBufferConnectTimeout_s = 2;

class BufferedSessionWriter : public SessionWriter {
 public:
  // `server`: the session's archive, connected; `location`: its URI (to connect again);
  // `path`: the buffer file, made when first needed; `note`: told (for the operator) when
  // buffering begins and when the buffer was uploaded (may be empty).
  BufferedSessionWriter(std::unique_ptr<Archive> server, std::string location,
                        SessionRecord session, std::string path,
                        std::function<void(const std::string&)> note = nullptr);
  ~BufferedSessionWriter() override;

  void ClaimSession(std::int64_t session_id) override;
  std::vector<PositionRecord> Positions(std::int64_t session_id) override;
  std::optional<MeasurementRecord> CompleteMeasurementOf(std::int64_t position_id) override;
  int AbortOpenMeasurements(std::int64_t session_id) override;
  void SetSessionState(std::int64_t session_id, const std::string& state) override;
  void AddActualDuration(std::int64_t session_id, double seconds) override;
  std::string NewTurnOn(std::int64_t session_id, const std::string& start_id) override;
  std::int64_t BeginMeasurement(std::int64_t position_id, const std::string& turn_on) override;
  void AppendChunks(std::int64_t measurement_id, const std::vector<CurrentSample>& samples,
                    std::size_t chunk_size) override;
  void CompleteMeasurement(std::int64_t measurement_id) override;
  void LogEvent(std::int64_t session_id, const std::string& kind,
                const std::string& message) override;

  // The session has ended (or failed): one more attempt to upload. True when every write is on
  // the server; else ThrowBuffered says where they are.
  bool Finish();
  // archive.buffered (exit 4): the writes waiting in the buffer, where, and how they are
  // uploaded; archive.buffer-taken when another process claimed the session meanwhile.
  [[noreturn]] void ThrowBuffered() const;
  bool buffering() const { return buffer_ != nullptr; }
  const std::string& path() const { return path_; }

  class File;  // the buffer file (session_buffer.cc)

 private:
  // Runs `write` on the server unless buffering; false when the write is to be buffered (the
  // server became unreachable now, or was before).
  bool Direct(const std::function<void()>& write);
  void StartBuffering(const dtg::Error& cause);
  // A reconnection and upload when due (`force`: now).
  void MaybeReconnect(bool force);
  std::int64_t Resolved(std::int64_t measurement_id) const;

  std::unique_ptr<Archive> server_;  // null while the server cannot be reached
  std::string location_;
  SessionRecord session_;
  std::string path_;
  std::function<void(const std::string&)> note_;
  std::unique_ptr<File> buffer_;              // while buffering
  std::map<std::string, int> turn_ons_;       // per start: the turn-ons it has
  std::int64_t last_server_measurement_ = 0;  // the session's highest measurement id seen
  std::int64_t next_local_id_ = -1;           // the next measurement begun in the buffer
  std::map<std::int64_t, std::int64_t> ids_;  // uploaded local ids -> the archive's
  std::chrono::steady_clock::time_point next_attempt_;
  std::string cause_;       // why buffering began (the server's error)
  std::string since_utc_;   // when
  std::string last_error_;  // of the last reconnection attempt
  std::string taken_;       // another process claimed the session: why nothing was uploaded
};

}  // namespace dtg::hw
