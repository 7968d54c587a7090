// The device side of the stand protocol (docs/protocol.md) on top of the sim backend: what a
// microcontroller's firmware would do, command by command. Used by `dtgcal emulator`.
//
// Operations that take time (a move, a spin-up) are accepted at once with OK and run when the
// next `*OPC?` arrives, which replies 1 once they finished (or an error reply); any other command
// first completes a pending operation, so the device behaves as if the client always waited.
// The firmware applies the safety interlock itself: STAND:MOVE XI is refused (-221) while the
// drive is on or the loop closed.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dtg/hw/protocol/protocol_device.h"
#include "dtg/hw/sim_backend/sim_rig.h"

namespace dtg::hw::protocol {

class DeviceFirmware : public ProtocolDevice {
 public:
  // `base_command` false: behave as a real stand, whose base is turned by hand: STAND:BASE is
  // then an undefined header (-113) like any unknown command.
  explicit DeviceFirmware(SimRig& rig, bool base_command = true)
      : rig_(rig), base_command_(base_command) {}
  // One command line (without '\n'); returns the framed reply (line or block, '\n' included).
  std::string Handle(const std::string& line) override;
  // Puts the device in its safe state (loop open, drive off), as on power-up or *RST.
  void Reset();
  // The reply to a command line longer than the input buffer (line_assembler.h): -223, queued
  // like any error; nothing of the line is echoed.
  std::string LineTooLong(std::size_t limit_bytes) override;

 private:
  std::string Error(int code, const std::string& message);
  std::string RunPending();
  // Handle's command families: the reply, or nullopt when `header` is not one of theirs.
  std::optional<std::string> SystemCommand(const std::string& header);
  std::optional<std::string> StandCommand(const std::string& header,
                                          const std::vector<std::string>& args);
  std::optional<std::string> GyroCommand(const std::string& header,
                                         const std::vector<std::string>& args);
  std::optional<std::string> DataCommand(const std::string& header,
                                         const std::vector<std::string>& args);
  // DATA:FETCH? once its arguments are checked; the -230 reply for samples first..oldest-1 lost.
  std::string Fetch(std::uint64_t first, std::size_t min_count, std::size_t max_count);
  std::string Stale(std::uint64_t first, std::uint64_t oldest);

  SimRig& rig_;
  bool base_command_;
  std::function<void()> pending_;
  std::deque<std::string> errors_;  // SYST:ERR? queue, oldest first
};

}  // namespace dtg::hw::protocol
