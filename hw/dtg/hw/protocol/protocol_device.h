// The device side of the stand protocol (docs/protocol.md) as the emulator's server sees it: one
// command line in, its framed reply out. DeviceFirmware (device_firmware.h) is the reference
// device on the sim backend; the reference firmware on a simulated chip (hw/hil) is another.
#pragma once

#include <cstddef>
#include <string>

namespace dtg::hw::protocol {

class ProtocolDevice {
 public:
  virtual ~ProtocolDevice() = default;
  // One command line (without '\n'); returns the framed reply (line or block, '\n' included),
  // "" when the device gave none.
  virtual std::string Handle(const std::string& line) = 0;
  // The reply to a command line longer than `limit_bytes` (line_assembler.h), at the moment the
  // limit is passed; the rest of that line never reaches the device.
  virtual std::string LineTooLong(std::size_t limit_bytes) = 0;
};

}  // namespace dtg::hw::protocol
