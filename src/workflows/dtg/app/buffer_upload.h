// `dtgcal archive upload BUFFER`: the writes a run kept in its buffer while the archive's server
// could not be reached (hw/dtg/hw/archive/session_buffer.h), uploaded into the archive without
// measuring: the session claimed, the writes stored in one transaction with their marker, the
// file removed. `run --resume` does the same before it measures.
#pragma once

#include <string>

#include "dtg/hw/archive/session_buffer.h"

namespace dtg::app {

// Request fields: buffer, archive.
struct BufferUploadRequest {
  std::string buffer;   // the buffer file
  std::string archive;  // a postgresql:// URI; empty: the one the buffer names (no password)
  // Throws dtg::Error (bad input, request.buffer / request.archive): no buffer named, or an
  // archive that is not a server's.
  void Validate() const;
};

struct BufferUploadOutcome {
  std::string archive;  // as the messages name it (no password)
  std::string session;  // the session's name
  std::string state;    // the session's state after the upload
  hw::UploadReport report;
};

// Throws dtg::Error: no such file (bad input, request.buffer), not a buffer
// (archive.buffer-format), no such session (archive.no-session), the session run by a live
// process (archive.session-busy), measured by another run since (archive.buffer-stale), and
// the archive's own errors.
BufferUploadOutcome UploadSessionBuffer(const BufferUploadRequest& request);

}  // namespace dtg::app
