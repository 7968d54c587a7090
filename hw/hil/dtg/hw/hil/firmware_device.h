// The reference firmware on its simulated chip as a protocol device (protocol_device.h), for the
// emulator's server: a command line goes into the chip's UART at the line's rate, and the chip
// runs until its reply has come out whole (at most reply_limit_s of chip time; then no reply).
//
// Time: with time scale max (0) the chip, and the stand and gyro with it, run only while a command
// is being answered, so the host never falls behind the firmware's small sample ring; with a
// finite scale X the chip's time follows the wall clock, X chip seconds per wall second: it is
// caught up before each command and runs no faster than that while answering.
//
// Before the first command the chip boots for 10 ms (its start-up code and board_init).
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "dtg/hw/hil/chip_on_stand.h"
#include "dtg/hw/protocol/firmware_device.h"
#include "dtg/hw/protocol/protocol_device.h"

namespace dtg::hw::hil {

struct FirmwareDeviceOptions {
  ChipOnStandOptions chip;
  double time_scale = 0.0;
  double reply_limit_s = 1000.0;  // chip time; the longest command (a stall, a spin-up) ~120 s
};

class FirmwareDevice : public protocol::ProtocolDevice {
 public:
  explicit FirmwareDevice(const FirmwareDeviceOptions& options);
  std::string Handle(const std::string& line) override;
  std::string LineTooLong(std::size_t limit_bytes) override;

  ChipOnStand& stand() { return stand_; }
  // What the chip's simulation cost: chip seconds run and the wall seconds they took.
  double ChipSeconds() const { return stand_.chip().seconds(); }
  double RunWallSeconds() const { return run_wall_s_; }

 private:
  std::string Exchange(const std::string& bytes);
  void CatchUp();
  bool RunSlice(std::uint64_t cycles);

  FirmwareDeviceOptions options_;
  ChipOnStand stand_;
  std::string out_;
  std::chrono::steady_clock::time_point wall0_;
  double chip0_s_ = 0.0;
  double run_wall_s_ = 0.0;
};

// The maker protocol::MakeFirmwareDevice calls (registered by the executables that link dtg_hil).
std::unique_ptr<protocol::ProtocolDevice> MakeFirmwareDevice(
    const protocol::FirmwareDeviceSpec& spec);

}  // namespace dtg::hw::hil
