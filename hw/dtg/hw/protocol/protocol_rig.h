// The protocol backend (backend tcp:HOST:PORT | serial:DEV): the Rig interfaces over the stand
// protocol of docs/protocol.md.
//
// Robustness: every command has a reply timeout; a garbled reply (bad CRC) is retried; a lost link
// or a timeout closes it and reconnects, with back-off, for up to link_timeout_s, after which it
// gives up with dtg::Error (hardware, "link.lost": exit 4, the session stays resumable). Every
// command is idempotent (absolute moves, explicit on/off, samples fetched by sequence number), so
// repeating one after a reconnection is safe. After reconnecting, nothing is trusted: the
// identity, the position code and the drive/loop state are read back and compared with what the
// host last knew; a difference stops the run ("hw.state-changed").
#pragma once

#include <memory>
#include <string>

#include "dtg/hw/rig.h"
#include "dtg/request_checks.h"

namespace dtg::hw {

// A reply, operation or link timeout, s: (0, 1 day].
inline constexpr Range kTimeoutRange_s{0.0, 86400.0, true, false};
// A serial line's rate, baud: [1, 1e7].
inline constexpr Range kBaudRange{1.0, 1e7};
// Retries of one command after garbled replies: [0, 1000].
inline constexpr Range kGarbledRetriesRange{0.0, 1000.0};

struct ProtocolRigOptions {
  std::string tcp_host, tcp_port;  // tcp backend
  std::string serial_device;       // serial backend
  unsigned baud = 115200;
  double reply_timeout_s = 10.0;       // one ordinary reply
  double operation_timeout_s = 900.0;  // *OPC? after a move or a spin-up, wall s
  double link_timeout_s = 30.0;        // keep reconnecting this long
  int garbled_retries = 10;            // per command
  // Throws dtg::Error (bad input, request.<field>) for a field outside its range and for a
  // backend that is neither (or both) tcp and serial; MakeProtocolRig calls it.
  void Validate() const;
};

// Validates `options`, connects (bounded by link_timeout_s) and reads the identity.
std::unique_ptr<Rig> MakeProtocolRig(const ProtocolRigOptions& options);

}  // namespace dtg::hw
