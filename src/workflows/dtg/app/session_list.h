// The `sessions` workflow: what an archive holds, session by session (state, complete and planned
// positions, gyro, device time, the calibration results stored with it and, when asked, its
// events), read-only as every reader of the archive. The CLI fills a SessionListRequest and prints
// the listing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/session_buffer.h"

namespace dtg::app {

// Request fields (dtg/error.h): archive, events.
struct SessionListRequest {
  std::string archive;  // session archive (a SQLite file or a postgresql:// URI); must exist
  bool events = false;  // also every event of each session (faults, retries, operator actions)
  // Throws dtg::Error (bad input, request.archive) when no archive is named; ListSessions calls it.
  void Validate() const;
};

struct SessionListing {
  hw::SessionRecord session;
  int complete_positions = 0;  // positions with a complete measurement
  int planned_positions = 0;
  int results = 0;                         // calibration results stored with the session
  std::optional<hw::ResultRecord> latest;  // the last of them
  // The latest result says fit.consistent: false (stored although the gate refused it).
  bool latest_inconsistent = false;
  std::vector<hw::EventRecord> events;  // when asked
  // A session on a server that is not complete: the stands' buffers that may hold writes the
  // server lacks (those of this host looked at: what waits there).
  std::vector<hw::BufferState> buffers;
};

// Every session of the archive, in the archive's order. Throws dtg::Error as hw::Archive does for
// a file that is not an archive.
std::vector<SessionListing> ListSessions(const SessionListRequest& request);

}  // namespace dtg::app
