#include "dtg/hw/sim_backend/sim_rig.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/hw_error.h"
#include "dtg/text_number.h"

namespace dtg::hw {

void SimRigOptions::Validate() const {
  CheckInRange("request.time_scale", "time_scale", time_scale, kTimeScaleRange, "");
  CheckInRange("request.sample_rate_hz", "sample_rate_hz", sample_rate_hz, kSampleRateRange_hz,
               "Hz");
  CheckInRange("request.buffer_s", "buffer_s", buffer_s, kDeviceTimeRange_s, "s");
  CheckInRange("request.move_timeout_s", "move_timeout_s", move_timeout_s, kDeviceTimeRange_s, "s");
  CheckInRange("request.spin_up_timeout_s", "spin_up_timeout_s", spin_up_timeout_s,
               kDeviceTimeRange_s, "s");
  CheckInRange("request.stall_detect_s", "stall_detect_s", stall_detect_s, kDeviceTimeRange_s, "s");
  faults.Validate();
}

double ParseTimeScale(const std::string& text) {
  if (text == "max") return 0.0;
  const std::optional<double> v = ParseFiniteDouble(text);
  if (!v || *v <= 0.0)
    ThrowBadField("request.time_scale",
                  RequestField("time_scale") +
                      " must be 'max' or a positive number of simulated seconds per wall second, "
                      "not '" +
                      text + "'",
                  {"time_scale", text, "max or (0, inf)", "", {}});
  return *v;
}

SimRig::SimRig(std::unique_ptr<SimWorld> world, std::string gyro_serial, SimRigOptions options)
    : world_(std::move(world)),
      gyro_serial_(std::move(gyro_serial)),
      options_(std::move(options)),
      wall0_(std::chrono::steady_clock::now()),
      device0_s_(world_->Time_s()) {
  options_.Validate();
}

RigIdentity SimRig::Identity() {
  return {options_.stand_serial, gyro_serial_, world_->Description()};
}

RigTiming SimRig::Timing() { return {world_->IndexStep_s(), world_->SpinUp_s()}; }

void SimRig::StepOnce() {
  world_->Step(1.0 / options_.sample_rate_hz);
  if (options_.faults.rotor_stop_at_s && world_->Time_s() >= *options_.faults.rotor_stop_at_s)
    rotor_stop_injected_ = true;
  const Eigen::Vector2d J = world_->Currents_mA();
  buffer_.push_back({next_seq_++, world_->Time_s(), J(0), J(1)});
  while (buffer_.size() > BufferCapacity()) buffer_.pop_front();
}

std::size_t SimRig::BufferCapacity() const {
  return static_cast<std::size_t>(std::max(1.0, options_.buffer_s * options_.sample_rate_hz));
}

void SimRig::AdvanceTo(double t_s) {
  if (options_.time_scale > 0.0) {
    const auto due =
        wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>((t_s - device0_s_) / options_.time_scale));
    std::this_thread::sleep_until(due);
  }
  const double half_step = 0.5 / options_.sample_rate_hz;
  while (world_->Time_s() < t_s - half_step) StepOnce();
}

void SimRig::CatchUp() {
  if (options_.time_scale <= 0.0) return;
  const auto now = std::chrono::steady_clock::now();
  const double wall_s = std::chrono::duration<double>(now - wall0_).count();
  const double target_s = device0_s_ + wall_s * options_.time_scale;
  // A time scale above what the model can compute would leave the device ever further behind
  // its own clock, in ever longer bursts during which the host can neither react (Ctrl-C,
  // faults) nor read, so that the bursts overrun the sample buffer by themselves. So one
  // catch-up computes for at most kMaxCatchUp and stops when the unread buffer is 3/4 full; if
  // the device is still behind, its clock slips (re-based to now): it runs as fast as it can,
  // like `max`, and says so once. (A real device has no such bursts: it samples while the host
  // reads, and only a host slower than the device loses samples.)
  constexpr auto kMaxCatchUp = std::chrono::milliseconds(200);
  const double half_step = 0.5 / options_.sample_rate_hz;
  const std::size_t fill_limit = 3 * BufferCapacity() / 4;
  for (long steps = 1; world_->Time_s() < target_s - half_step; ++steps) {
    StepOnce();
    if (buffer_.size() >= fill_limit ||
        (steps % 256 == 0 && std::chrono::steady_clock::now() - now > kMaxCatchUp)) {
      wall0_ = std::chrono::steady_clock::now();
      device0_s_ = world_->Time_s();
      if (!slipped_ && options_.note)
        options_.note("the simulated device cannot keep " +
                      RequestField("time_scale", ValueText(options_.time_scale)) +
                      " (one catch-up would exceed 0.2 s of computing or fill its sample buffer); "
                      "its clock slips and it runs as fast as it can");
      slipped_ = true;
      return;
    }
  }
}

double SimRig::DeviceTime_s() {
  CatchUp();
  return world_->Time_s();
}

void SimRig::SetBaseAzimuth(double azimuth_deg) {
  CatchUp();
  world_->SetBaseAzimuth(azimuth_deg);
}

PositionCode SimRig::ReadPositionCode() {
  CatchUp();
  PositionCode code = world_->Code();
  if (code_offset_) code.z_index = (code.z_index + 1) % kZIndexCount;
  return code;
}

bool SimRig::Locked() {
  CatchUp();
  return world_->Locked() && !stalled_;
}

MotorState SimRig::Motor(StandAxis axis) {
  CatchUp();
  if (stalled_) return MotorState::kStalled;
  return world_->Motor(axis);
}

GyroStatus SimRig::Status() {
  CatchUp();
  GyroStatus s = world_->Status();
  if (rotor_stop_injected_ && s.drive_on) {
    s.rotor_at_stop = true;
    s.loop_closed = false;
  }
  return s;
}

std::uint64_t SimRig::NextSeq() {
  CatchUp();
  return next_seq_;
}

std::uint64_t SimRig::OldestHeldSeq() {
  CatchUp();
  return buffer_.empty() ? next_seq_ : buffer_.front().seq;
}

std::vector<CurrentSample> SimRig::Read(std::uint64_t first_seq, std::size_t min_count,
                                        std::size_t max_count) {
  CatchUp();
  while (!buffer_.empty() && buffer_.front().seq < first_seq) buffer_.pop_front();
  const std::uint64_t have_from = buffer_.empty() ? next_seq_ : buffer_.front().seq;
  // With time scale max nothing ties the device to the wall clock, so it may as well have the
  // most the host takes (at most a buffer full): a host that stores what it gets in one
  // transaction then commits less often.
  const std::size_t produce = options_.time_scale > 0.0
                                  ? min_count
                                  : std::max(min_count, std::min(max_count, BufferCapacity()));
  const std::uint64_t wanted_end = std::max(have_from, first_seq) + produce;
  if (next_seq_ < wanted_end) {
    const double missing_s = static_cast<double>(wanted_end - next_seq_) / options_.sample_rate_hz;
    AdvanceTo(world_->Time_s() + missing_s);
    while (next_seq_ < wanted_end) StepOnce();  // rounding of the time target
  }
  std::vector<CurrentSample> out;
  for (const CurrentSample& s : buffer_) {
    if (s.seq < first_seq) continue;
    if (out.size() == max_count) break;
    out.push_back(s);
  }
  return out;
}

void SimRig::Move(StandAxis axis, int index) {
  CatchUp();
  const GyroStatus s = Status();
  if (axis == StandAxis::kXi && (s.drive_on || s.loop_closed))
    ThrowHardware("device.interlock", "the device refuses to turn the frame (xi) with the " +
                                          std::string(s.loop_closed ? "loop closed" : "drive on"));
  ++moves_;
  if (options_.faults.stuck_move && moves_ == *options_.faults.stuck_move) {
    AdvanceTo(world_->Time_s() + options_.stall_detect_s);
    stalled_ = true;
    ThrowHardware("hw.motor-stalled", std::string("the ") + AxisName(axis) +
                                          " motor stalled (no microswitch change within " +
                                          std::to_string(options_.stall_detect_s) + " s)");
  }
  world_->CommandMove(axis, index);
  const double deadline_s = world_->Time_s() + options_.move_timeout_s;
  const double poll_s = PollInterval_s();
  while (world_->Motor(axis) != MotorState::kIdle) {
    if (world_->Time_s() > deadline_s)
      ThrowHardware("hw.move-timeout", std::string("the ") + AxisName(axis) +
                                           " axis did not reach index " + std::to_string(index));
    AdvanceTo(world_->Time_s() + poll_s);
  }
  if (options_.faults.wrong_code_move && moves_ == *options_.faults.wrong_code_move)
    code_offset_ = true;
}

void SimRig::SetDrive(bool on) {
  CatchUp();
  world_->SetDrive(on);
}

void SimRig::WaitSpunUp() {
  CatchUp();
  const double deadline_s = world_->Time_s() + options_.spin_up_timeout_s;
  while (!world_->Status().spun_up) {
    if (!world_->Status().drive_on)
      ThrowHardware("hw.spin-up", "the drive is off: the rotor cannot spin up");
    if (world_->Time_s() > deadline_s)
      ThrowHardware("hw.spin-up-timeout", "the rotor did not spin up within " +
                                              std::to_string(options_.spin_up_timeout_s) + " s");
    AdvanceTo(world_->Time_s() + PollInterval_s());
  }
}

double SimRig::PollInterval_s() const {
  // At least one sample period: AdvanceTo moves the device by whole samples, so a shorter step
  // at a slow rate (5 Hz and below) would never move it and the wait would never end.
  return std::max(0.1, 1.0 / options_.sample_rate_hz);
}

void SimRig::SetLoop(bool closed) {
  CatchUp();
  if (closed && rotor_stop_injected_) return;
  world_->SetLoop(closed);
}

}  // namespace dtg::hw
