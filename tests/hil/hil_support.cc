#include "hil_support.h"

#include <gtest/gtest.h>

#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/site.h"

namespace dtg::hw::hil::test {

FirmwareDeviceOptions CleanGyroOptions(std::uint64_t seed) {
  FirmwareDeviceOptions o;
  o.chip.elf = DTG_FIRMWARE_ELF;
  o.chip.physics.gyro = Table2SimGyro();
  o.chip.physics.gyro.noise.noise_current_sigma_mA = 0.002;
  o.chip.physics.gyro.noise.lock_repeatability_arcsec = 0.0;
  o.chip.physics.site = MakeSite(55.75, 0.0);
  o.chip.physics.seed = seed;
  return o;
}

Reply Ask(FirmwareDevice& device, const std::string& line) {
  const std::string frame = device.Handle(line);
  Reply r;
  if (protocol::ReplyFrameLength(frame) == static_cast<long>(frame.size()) && !frame.empty())
    r.crc_ok = protocol::UnframeReply(frame, &r.payload, &r.block);
  return r;
}

std::string Query(FirmwareDevice& device, const std::string& line) {
  const Reply r = Ask(device, line);
  return r.crc_ok && !r.block ? r.payload : "";
}

std::vector<CurrentSample> Fetch(FirmwareDevice& device, std::uint64_t first, std::size_t min,
                                 std::size_t max) {
  const Reply r = Ask(device, "DATA:FETCH? " + std::to_string(first) + "," + std::to_string(min) +
                                  "," + std::to_string(max));
  std::vector<CurrentSample> s;
  if (!r.crc_ok || !r.block || !protocol::DecodeSamples(r.payload, &s))
    ADD_FAILURE() << "DATA:FETCH? " << first << ": " << r.payload.substr(0, 120);
  return s;
}

void MeasureAt(FirmwareDevice& device, int xi, int z) {
  for (const std::string& c :
       {std::string("GYRO:LOOP OPEN"), std::string("GYRO:DRIVE OFF"),
        "STAND:MOVE XI," + std::to_string(xi), std::string("*OPC?"),
        "STAND:MOVE Z," + std::to_string(z), std::string("*OPC?"), std::string("GYRO:DRIVE ON"),
        std::string("*OPC?"), std::string("GYRO:LOOP CLOSED")}) {
    const std::string reply = Query(device, c);
    EXPECT_TRUE(reply == "OK" || reply == "1") << c << ": " << reply;
  }
}

}  // namespace dtg::hw::hil::test
