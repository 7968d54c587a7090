#include "dtg/hw/protocol/firmware_device.h"

#include "dtg/error.h"

namespace dtg::hw::protocol {

namespace {
FirmwareDeviceMaker& Maker() {
  static FirmwareDeviceMaker maker;
  return maker;
}
}  // namespace

void SetFirmwareDeviceMaker(FirmwareDeviceMaker maker) { Maker() = std::move(maker); }

bool HaveFirmwareDevice() { return static_cast<bool>(Maker()); }

std::unique_ptr<ProtocolDevice> MakeFirmwareDevice(const FirmwareDeviceSpec& spec) {
  if (!HaveFirmwareDevice())
    ThrowBadField("request.firmware",
                  "this program was built without simavr (libsimavr-dev): no simulated chip to "
                  "run " +
                      RequestField("firmware") + " '" + spec.elf + "' on",
                  {"firmware", spec.elf, "", "", {}});
  return Maker()(spec);
}

}  // namespace dtg::hw::protocol
