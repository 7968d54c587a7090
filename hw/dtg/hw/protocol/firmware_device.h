// The device of `dtgcal emulator --firmware FW.elf`: the reference firmware (hw/firmware) on a
// simulated ATmega2560 wired to the physics model (hw/hil: simavr). dtg_hw does not link simavr:
// an executable that links dtg_hil registers its maker here (src/cli/firmware_registration.cc),
// and a build without simavr has none.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "dtg/hw/protocol/protocol_device.h"
#include "dtg/sim/physics/gyro_on_stand.h"

namespace dtg::hw::protocol {

struct FirmwareDeviceSpec {
  std::string elf;                           // the firmware image (hw/firmware/avr)
  sim::physics::GyroOnStandConfig physics;   // the gyro on the stand the chip is wired to
  double time_scale = 0.0;                   // chip seconds per wall second; 0: max
  std::string stand_serial = "HIL-STAND-1";  // into the chip's EEPROM, with the gyro's id
};

using FirmwareDeviceMaker =
    std::function<std::unique_ptr<ProtocolDevice>(const FirmwareDeviceSpec&)>;

void SetFirmwareDeviceMaker(FirmwareDeviceMaker maker);
bool HaveFirmwareDevice();
// Throws dtg::Error (bad input, request.firmware) when this program has no simulated chip, and
// as the maker does.
std::unique_ptr<ProtocolDevice> MakeFirmwareDevice(const FirmwareDeviceSpec& spec);

}  // namespace dtg::hw::protocol
