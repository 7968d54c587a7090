// What the sequencer writes while it measures a session (and the few reads it makes first), as
// one interface: the Archive serves it directly (a SQLite file, or a server that is reachable);
// BufferedSessionWriter (session_buffer.h) serves it for a session on a PostgreSQL server,
// writing into a local file while the server cannot be reached, so that the stand keeps
// measuring. The methods mean what Archive's of the same name mean (archive.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dtg/hw/gyro_electronics.h"
#include "dtg/stand_visit.h"

namespace dtg::hw {

// A planned visit as stored (start_id: the plan's start), with its row id and execution order.
struct PositionRecord : StandVisit {
  std::int64_t id = 0;
  int seq = 0;  // execution order, 0-based
  std::int64_t planned_samples = 0;
};

struct MeasurementRecord {
  std::int64_t id = 0;
  std::int64_t position_id = 0;
  std::string turn_on;  // name of the turn-on (export's `start`)
  std::string state;    // measuring, complete, aborted, superseded
  std::int64_t samples = 0;
};

class SessionWriter {
 public:
  virtual ~SessionWriter() = default;
  // Reads, made before measuring begins.
  virtual void ClaimSession(std::int64_t session_id) = 0;
  virtual std::vector<PositionRecord> Positions(std::int64_t session_id) = 0;
  virtual std::optional<MeasurementRecord> CompleteMeasurementOf(std::int64_t position_id) = 0;
  // Writes.
  virtual int AbortOpenMeasurements(std::int64_t session_id) = 0;
  virtual void SetSessionState(std::int64_t session_id, const std::string& state) = 0;
  virtual void AddActualDuration(std::int64_t session_id, double seconds) = 0;
  virtual std::string NewTurnOn(std::int64_t session_id, const std::string& start_id) = 0;
  virtual std::int64_t BeginMeasurement(std::int64_t position_id, const std::string& turn_on) = 0;
  virtual void AppendChunks(std::int64_t measurement_id, const std::vector<CurrentSample>& samples,
                            std::size_t chunk_size) = 0;
  virtual void CompleteMeasurement(std::int64_t measurement_id) = 0;
  virtual void LogEvent(std::int64_t session_id, const std::string& kind,
                        const std::string& message) = 0;
};

}  // namespace dtg::hw
