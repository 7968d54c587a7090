#include "dtg/hw/hil/firmware_device.h"

#include <thread>

#include "dtg/hw/protocol/codec.h"

namespace dtg::hw::hil {

namespace {
using Clock = std::chrono::steady_clock;
constexpr std::uint64_t kSliceCycles = SimulatedChip::kClock_hz / 1000;  // 1 ms of chip time
}  // namespace

FirmwareDevice::FirmwareDevice(const FirmwareDeviceOptions& options)
    : options_(options), stand_(options.chip) {
  stand_.chip().OnUartOutput([this](std::uint8_t byte) {
    out_.push_back(static_cast<char>(byte));
    if (protocol::ReplyFrameLength(out_) != 0) stand_.chip().Stop();
  });
  RunSlice(10 * kSliceCycles);
  wall0_ = Clock::now();
  chip0_s_ = ChipSeconds();
}

bool FirmwareDevice::RunSlice(std::uint64_t cycles) {
  const Clock::time_point start = Clock::now();
  const bool alive = stand_.chip().Run(cycles);
  run_wall_s_ += std::chrono::duration<double>(Clock::now() - start).count();
  return alive;
}

void FirmwareDevice::CatchUp() {
  if (!(options_.time_scale > 0.0)) return;
  const double due_s =
      chip0_s_ + options_.time_scale * std::chrono::duration<double>(Clock::now() - wall0_).count();
  while (ChipSeconds() < due_s)
    if (!RunSlice(kSliceCycles)) return;
}

std::string FirmwareDevice::Exchange(const std::string& bytes) {
  CatchUp();
  out_.clear();
  stand_.chip().SendToUart(bytes);
  const double start_s = ChipSeconds();
  for (;;) {
    const long frame = protocol::ReplyFrameLength(out_);
    if (frame != 0) {
      // a whole reply (or bytes that cannot be one: returned as they are, the host rejects them)
      const std::size_t n = frame > 0 ? static_cast<std::size_t>(frame) : out_.size();
      std::string reply = out_.substr(0, n);
      out_.erase(0, n);
      return reply;
    }
    if (ChipSeconds() - start_s > options_.reply_limit_s || !RunSlice(kSliceCycles)) return "";
    if (options_.time_scale > 0.0) {
      // no faster than the time scale
      const double ahead_s = (ChipSeconds() - chip0_s_) / options_.time_scale -
                             std::chrono::duration<double>(Clock::now() - wall0_).count();
      if (ahead_s > 0.002) std::this_thread::sleep_for(std::chrono::duration<double>(ahead_s));
    }
  }
}

std::string FirmwareDevice::Handle(const std::string& line) { return Exchange(line + "\n"); }

std::string FirmwareDevice::LineTooLong(std::size_t limit_bytes) {
  // The firmware counts the line's bytes itself: it gets one more than the limit (and answers at
  // once), then the '\n' that ends the line, as the client's line would have ended it.
  return Exchange(std::string(limit_bytes + 1, 'x') + "\n");
}

std::unique_ptr<protocol::ProtocolDevice> MakeFirmwareDevice(
    const protocol::FirmwareDeviceSpec& spec) {
  FirmwareDeviceOptions o;
  o.chip.elf = spec.elf;
  o.chip.physics = spec.physics;
  o.chip.stand_serial = spec.stand_serial;
  o.time_scale = spec.time_scale;
  return std::make_unique<FirmwareDevice>(o);
}

}  // namespace dtg::hw::hil
