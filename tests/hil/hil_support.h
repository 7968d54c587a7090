// The reference firmware on its simulated chip, wired to the physics model, as the HIL tests talk
// to it: in process, command by command (hw/hil/dtg/hw/hil/firmware_device.h).
#pragma once

#include <string>
#include <vector>

#include "dtg/hw/gyro_electronics.h"
#include "dtg/hw/hil/firmware_device.h"

namespace dtg::hw::hil::test {

// The Table 2 gyro with a clean stand (no lock scatter) and a small reading noise, at 55.75 deg.
FirmwareDeviceOptions CleanGyroOptions(std::uint64_t seed = 1);

struct Reply {
  std::string payload;
  bool block = false;
  bool crc_ok = false;
};

// One command's reply, unframed by the host's codec (false crc_ok: none or garbled).
Reply Ask(FirmwareDevice& device, const std::string& line);
// The payload of a line reply with a good CRC ("" otherwise).
std::string Query(FirmwareDevice& device, const std::string& line);
// The samples of a DATA:FETCH? block (none, and a test failure, for anything else).
std::vector<CurrentSample> Fetch(FirmwareDevice& device, std::uint64_t first, std::size_t min,
                                 std::size_t max);

// Moves the stand and closes the loop with the drive spun up at (xi, z), as a session does.
void MeasureAt(FirmwareDevice& device, int xi, int z);

}  // namespace dtg::hw::hil::test
