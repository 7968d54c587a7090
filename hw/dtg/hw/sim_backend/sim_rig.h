// The sim backend: a Rig over a SimWorld, in device time with a time scale.
//
// Time: the world advances in steps of one sample period. With a finite time scale X (simulated
// seconds per wall second) device time follows the wall clock, t = X (wall - wall0), as a free-
// running device would: every call first catches the model up to that time, and a call that must
// wait (a move, a spin-up, samples not produced yet) sleeps until the wall clock gets there.
// With time scale `max` (0 here) time advances only on demand, as fast as the CPU allows (a Read
// produces as many samples as the caller takes at most).
//
// Samples go into a bounded buffer (buffer_s of data); Read discards what the caller no longer
// needs. Injected faults (hw/dtg/hw/sim_backend/fault_spec.h): wrong position code, stuck motor,
// rotor at stop.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "dtg/hw/rig.h"
#include "dtg/hw/sim_backend/fault_spec.h"
#include "dtg/hw/sim_backend/sim_world.h"
#include "dtg/request_checks.h"

namespace dtg::hw {

// Simulated seconds per wall second; 0: as fast as possible ("max").
inline constexpr Range kTimeScaleRange{0.0, std::numeric_limits<double>::infinity(), false, true};
// The device's sample rate, Hz: (0, 10000].
inline constexpr Range kSampleRateRange_hz{0.0, 10000.0, true, false};
// The device's buffer and its time limits, s: (0, 1 day].
inline constexpr Range kDeviceTimeRange_s{0.0, 86400.0, true, false};

struct SimRigOptions {
  double time_scale = 0.0;  // simulated s per wall s; 0: as fast as possible ("max")
  double sample_rate_hz = 100.0;
  double buffer_s = 600.0;        // device buffer of samples, s of data
  double move_timeout_s = 300.0;  // device time; a healthy 8-slot move takes 4 x 16.4 s
  double spin_up_timeout_s = 120.0;
  double stall_detect_s = 5.0;  // a stuck motor is reported after this long
  FaultSpec faults;
  std::string stand_serial = "SIM-STAND-1";
  // What the device tells its operator (its clock slipped: the time scale is more than the model
  // can compute), as a message whose request fields are tokens (dtg/error.h); empty: nobody.
  std::function<void(const std::string&)> note;
  // Throws dtg::Error (bad input, request.<field>) for a field outside its range and as
  // FaultSpec::Validate does; the SimRig calls it.
  void Validate() const;
};

// Parses "max" (0) or a positive number; throws dtg::Error (bad input, request.time_scale).
double ParseTimeScale(const std::string& text);

class SimRig : public Rig, private Stand, private GyroElectronics {
 public:
  SimRig(std::unique_ptr<SimWorld> world, std::string gyro_serial, SimRigOptions options);

  RigIdentity Identity() override;
  Stand& stand() override { return *this; }
  GyroElectronics& gyro() override { return *this; }
  RigTiming Timing() override;
  double DeviceTime_s() override;
  // True once a catch-up hit its compute bound and the device clock slipped (see CatchUp).
  bool ClockSlipped() const { return slipped_; }
  void SetBaseAzimuth(double azimuth_deg) override;

  // Stand and electronics queries (also used by the emulator).
  PositionCode ReadPositionCode() override;
  bool Locked() override;
  MotorState Motor(StandAxis axis) override;
  GyroStatus Status() override;
  std::vector<CurrentSample> Read(std::uint64_t first_seq, std::size_t min_count,
                                  std::size_t max_count) override;
  std::uint64_t NextSeq() override;
  double SampleRate_hz() override { return options_.sample_rate_hz; }
  // The device's buffer as the emulator's DATA:FETCH? states it (docs/protocol.md): how many
  // samples it holds at most, and the seq of the oldest one it still holds (NextSeq() when none).
  std::size_t BufferCapacity() const;
  std::uint64_t OldestHeldSeq();

  // The emulator's firmware serves commands through these. Like a real controller's interlock,
  // the device itself refuses an xi move with the drive on or the loop closed (dtg::Error,
  // hardware, "device.interlock"), so this path cannot break the safety rule either.
  void DeviceMove(StandAxis axis, int index) { Move(axis, index); }
  void DeviceSetDrive(bool on) { SetDrive(on); }
  void DeviceWaitSpunUp() { WaitSpunUp(); }
  void DeviceSetLoop(bool closed) { SetLoop(closed); }

  const SimWorld& world() const { return *world_; }
  int moves() const { return moves_; }

 private:
  void Move(StandAxis axis, int index) override;
  void SetDrive(bool on) override;
  void WaitSpunUp() override;
  void SetLoop(bool closed) override;

  void CatchUp();
  // Advances device time to t_s (sleeping first with a finite time scale).
  // How far a wait for the motors or the rotor advances the device per look.
  double PollInterval_s() const;
  void AdvanceTo(double t_s);
  void StepOnce();

  std::unique_ptr<SimWorld> world_;
  std::string gyro_serial_;
  SimRigOptions options_;
  std::chrono::steady_clock::time_point wall0_;
  double device0_s_ = 0.0;
  bool slipped_ = false;  // the clock was re-based because the model could not keep up
  std::deque<CurrentSample> buffer_;
  std::uint64_t next_seq_ = 0;
  int moves_ = 0;
  bool code_offset_ = false;  // wrong-code fault active
  bool stalled_ = false;
  bool rotor_stop_injected_ = false;
};

}  // namespace dtg::hw
