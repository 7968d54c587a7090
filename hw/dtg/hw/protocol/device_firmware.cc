#include "dtg/hw/protocol/device_firmware.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <optional>
#include <sstream>
#include <vector>

#include "dtg/error.h"
#include "dtg/hw/protocol/codec.h"
#include "dtg/text_number.h"

namespace dtg::hw::protocol {

namespace {

std::string Upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::vector<std::string> Arguments(const std::string& text) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ',')) {
    part.erase(0, part.find_first_not_of(' '));
    part.erase(part.find_last_not_of(' ') + 1);
    out.push_back(part);
  }
  return out;
}

std::optional<long> Integer(const std::string& text) { return ParseLong(text); }

std::string Number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9f", v);
  return text;
}

}  // namespace

std::string DeviceFirmware::Error(int code, const std::string& message) {
  // A message may quote what the client sent (an unknown header): bounded, so the queue of 16
  // stays small whatever the client sends.
  constexpr std::size_t kMaxMessage = 160;
  const std::string text =
      message.size() > kMaxMessage ? message.substr(0, kMaxMessage) + "..." : message;
  const std::string entry = std::to_string(code) + ",\"" + text + "\"";
  errors_.push_back(entry);
  if (errors_.size() > 16) {  // IEEE 488.2: the queue reports its own overflow
    errors_.pop_front();
    errors_.front() = "-350,\"Queue overflow\"";
  }
  return FrameLine("ERR " + entry);
}

std::string DeviceFirmware::LineTooLong(std::size_t limit_bytes) {
  return Error(-223, "Too much data; command line longer than " + std::to_string(limit_bytes) +
                         " bytes, discarded");
}

void DeviceFirmware::Reset() {
  pending_ = nullptr;
  rig_.DeviceSetLoop(false);
  rig_.DeviceSetDrive(false);
}

std::string DeviceFirmware::RunPending() {
  if (!pending_) return "";
  std::function<void()> op = std::move(pending_);
  pending_ = nullptr;
  try {
    op();
  } catch (const dtg::Error& e) {
    return Error(-240, "Hardware error; " + e.Render(NeutralField));
  }
  return "";
}

// *IDN?, *RST, *CLS and SYST:*.
std::optional<std::string> DeviceFirmware::SystemCommand(const std::string& header) {
  if (header == "*IDN?") {
    const RigIdentity id = rig_.Identity();
    return FrameLine("DTGLAB,DTG-STAND-EMU," + id.stand_serial + "," + id.gyro_serial);
  }
  if (header == "*RST") {
    Reset();
    return FrameLine("OK");
  }
  if (header == "*CLS") {
    errors_.clear();
    return FrameLine("OK");
  }
  if (header == "SYST:ERR?") {
    if (errors_.empty()) return FrameLine("0,\"No error\"");
    const std::string e = errors_.front();
    errors_.pop_front();
    return FrameLine(e);
  }
  if (header == "SYST:TIME?") return FrameLine(Number(rig_.DeviceTime_s()));
  if (header == "SYST:TIMING?") {
    const RigTiming t = rig_.Timing();
    return FrameLine(Number(t.index_step_s) + "," + Number(t.spin_up_s));
  }
  return std::nullopt;
}

// STAND:*: position, lock, motors, moves (pending until *OPC?) and the base.
std::optional<std::string> DeviceFirmware::StandCommand(const std::string& header,
                                                        const std::vector<std::string>& args) {
  if (header == "STAND:POS?") {
    const PositionCode c = rig_.ReadPositionCode();
    return FrameLine(std::to_string(c.xi_index) + "," + std::to_string(c.z_index));
  }
  if (header == "STAND:LOCK?") return FrameLine(rig_.Locked() ? "1" : "0");
  if (header == "STAND:MOT?") {
    if (args.size() != 1 || (Upper(args[0]) != "XI" && Upper(args[0]) != "Z"))
      return Error(-109, "Missing parameter; STAND:MOT? XI|Z");
    return FrameLine(
        MotorStateName(rig_.Motor(Upper(args[0]) == "XI" ? StandAxis::kXi : StandAxis::kZ)));
  }
  if (header == "STAND:MOVE") {
    if (args.size() != 2) return Error(-109, "Missing parameter; STAND:MOVE XI|Z,INDEX");
    const std::string axis_name = Upper(args[0]);
    const std::optional<long> index = Integer(args[1]);
    if ((axis_name != "XI" && axis_name != "Z") || !index)
      return Error(-104, "Data type error; STAND:MOVE XI|Z,INDEX");
    const StandAxis axis = axis_name == "XI" ? StandAxis::kXi : StandAxis::kZ;
    if ((axis == StandAxis::kXi && (*index < kXiIndexMin || *index > kXiIndexMax)) ||
        (axis == StandAxis::kZ && (*index < 0 || *index >= kZIndexCount)))
      return Error(-222, "Data out of range; index");
    const GyroStatus s = rig_.Status();
    if (axis == StandAxis::kXi && (s.drive_on || s.loop_closed))
      return Error(-221, "Settings conflict; xi move refused with the drive on or loop closed");
    const int target = static_cast<int>(*index);
    pending_ = [this, axis, target] { rig_.DeviceMove(axis, target); };
    return FrameLine("OK");
  }
  if (header == "STAND:BASE" && base_command_) {
    const std::optional<double> deg = args.size() == 1 ? ParseFiniteDouble(args[0]) : std::nullopt;
    if (!deg) return Error(-104, "Data type error; STAND:BASE DEG");
    rig_.SetBaseAzimuth(*deg);
    return FrameLine("OK");
  }
  return std::nullopt;
}

// GYRO:*: drive (spin-up pending until *OPC?), loop, status.
std::optional<std::string> DeviceFirmware::GyroCommand(const std::string& header,
                                                       const std::vector<std::string>& args) {
  if (header == "GYRO:DRIVE") {
    const std::string v = args.size() == 1 ? Upper(args[0]) : "";
    if (v != "ON" && v != "OFF") return Error(-104, "Data type error; GYRO:DRIVE ON|OFF");
    rig_.DeviceSetDrive(v == "ON");
    if (v == "ON") pending_ = [this] { rig_.DeviceWaitSpunUp(); };
    return FrameLine("OK");
  }
  if (header == "GYRO:LOOP") {
    const std::string v = args.size() == 1 ? Upper(args[0]) : "";
    if (v != "CLOSED" && v != "OPEN") return Error(-104, "Data type error; GYRO:LOOP CLOSED|OPEN");
    rig_.DeviceSetLoop(v == "CLOSED");
    return FrameLine("OK");
  }
  if (header == "GYRO:STAT?") {
    const GyroStatus s = rig_.Status();
    auto b = [](bool v) { return v ? std::string("1") : std::string("0"); };
    return FrameLine(b(s.drive_on) + "," + b(s.spun_up) + "," + b(s.loop_closed) + "," +
                     b(s.rotor_at_stop) + "," + b(s.loop_saturated));
  }
  return std::nullopt;
}

// DATA:*: sample rate, next sequence number, buffer depth, sample blocks.
std::optional<std::string> DeviceFirmware::DataCommand(const std::string& header,
                                                       const std::vector<std::string>& args) {
  if (header == "DATA:RATE?") return FrameLine(Number(rig_.SampleRate_hz()));
  if (header == "DATA:NEXT?") return FrameLine(std::to_string(rig_.NextSeq()));
  // The ring's capacity (docs/protocol.md, DATA:DEPTH?): what a fetch's MIN may be at most.
  if (header == "DATA:DEPTH?") return FrameLine(std::to_string(rig_.BufferCapacity()));
  if (header == "DATA:FETCH?") {
    std::optional<long> first, min_count, max_count;
    if (args.size() == 3) {
      first = Integer(args[0]);
      min_count = Integer(args[1]);
      max_count = Integer(args[2]);
    }
    if (!first || !min_count || !max_count || *first < 0 || *min_count < 0 ||
        *max_count < *min_count || *max_count > 100000)
      return Error(-222, "Data out of range; DATA:FETCH? FIRST,MIN,MAX (MAX <= 100000)");
    // A FIRST far beyond the next sample would have the device produce (and the emulator
    // simulate) everything up to it before replying: at most one MAX ahead.
    if (static_cast<std::uint64_t>(*first) > rig_.NextSeq() + 100000)
      return Error(-222, "Data out of range; DATA:FETCH? FIRST beyond NEXT + 100000");
    return Fetch(static_cast<std::uint64_t>(*first), static_cast<std::size_t>(*min_count),
                 static_cast<std::size_t>(*max_count));
  }
  return std::nullopt;
}

// DATA:FETCH?'s contract (docs/protocol.md): a block holds FIRST, FIRST+1, ... without a gap, at
// least MIN and at most MAX records, or the reply is an error that says why not. Refused before
// anything is produced or discarded: a MIN the buffer can never hold at once (the device would
// overwrite FIRST while waiting for the last), and a FIRST the buffer no longer holds.
std::string DeviceFirmware::Fetch(std::uint64_t first, std::size_t min_count,
                                  std::size_t max_count) {
  const std::size_t capacity = rig_.BufferCapacity();
  if (min_count > capacity)
    return Error(-222, "Data out of range; DATA:FETCH? MIN above the buffer of " +
                           std::to_string(capacity) + " samples");
  const std::uint64_t oldest = rig_.OldestHeldSeq();
  if (first < oldest) return Stale(first, oldest);
  const std::vector<CurrentSample> samples = rig_.Read(first, min_count, max_count);
  // The buffer may have moved on while the device waited for MIN (a host asking for the oldest
  // sample held): still a gap, said as one.
  if (!samples.empty() && samples.front().seq != first) return Stale(first, samples.front().seq);
  if (samples.size() < min_count)
    return Error(-240, "Hardware error; " + std::to_string(samples.size()) + " samples of MIN " +
                           std::to_string(min_count) + " produced");
  return FrameBlock(EncodeSamples(samples));
}

std::string DeviceFirmware::Stale(std::uint64_t first, std::uint64_t oldest) {
  return Error(-230, "Data corrupt or stale; samples " + std::to_string(first) + ".." +
                         std::to_string(oldest - 1) + " no longer held, oldest held " +
                         std::to_string(oldest));
}

std::string DeviceFirmware::Handle(const std::string& raw) {
  std::string line = raw;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  const std::size_t space = line.find(' ');
  const std::string header = Upper(line.substr(0, space));
  const std::string args_text = space == std::string::npos ? "" : line.substr(space + 1);
  const std::vector<std::string> args = Arguments(args_text);

  if (header == "*OPC?") {
    const std::string failure = RunPending();
    return failure.empty() ? FrameLine("1") : failure;
  }
  // Any other command: a pending operation completes first (see the header).
  const std::string failure = RunPending();
  if (!failure.empty() && header != "SYST:ERR?") return failure;

  try {
    // Each family of headers in its own function; nullopt: not one of its headers.
    if (std::optional<std::string> reply = SystemCommand(header)) return *reply;
    if (std::optional<std::string> reply = StandCommand(header, args)) return *reply;
    if (std::optional<std::string> reply = GyroCommand(header, args)) return *reply;
    if (std::optional<std::string> reply = DataCommand(header, args)) return *reply;
  } catch (const dtg::Error& e) {
    return Error(-240, "Hardware error; " + e.Render(NeutralField));
  }
  return Error(-113, "Undefined header; " + header);
}

}  // namespace dtg::hw::protocol
