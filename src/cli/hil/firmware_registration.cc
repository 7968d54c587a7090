// `dtgcal emulator --firmware FW.elf`: this executable has the simulated chip (hw/hil, simavr),
// so the emulator workflow may make its device (dtg/hw/protocol/firmware_device.h). Compiled in
// only where dtg_hil is built (src/cli/CMakeLists.txt).
#include "dtg/hw/hil/firmware_device.h"

namespace dtg::cli {
namespace {
const bool kFirmwareDevice = [] {
  hw::protocol::SetFirmwareDeviceMaker(&hw::hil::MakeFirmwareDevice);
  return true;
}();
}  // namespace
}  // namespace dtg::cli
