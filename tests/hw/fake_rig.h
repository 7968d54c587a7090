// A scripted rig for the sequencer tests: a stand and electronics with no physics beyond state,
// faults injected from a seed, and an independent record of every xi motion together with the
// gyro's real state at that moment (the safety property checks this record, not the guard).
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/hw_error.h"
#include "dtg/hw/rig.h"

namespace dtg::hw::fake {

struct FakeFaults {
  double link_error_p = 0.0;        // any call throws a link error with this probability
  double ignore_drive_off_p = 0.0;  // a drive-off command is silently ignored
  double ignore_loop_open_p = 0.0;  // a loop-open command is silently ignored
  double wrong_code_p = 0.0;        // a move ends one platform slot off
  double stall_p = 0.0;             // a move stalls (throws)
  double rotor_stop_p = 0.0;        // per status read while the loop is closed
  std::uint64_t seed = 1;
};

// A session record with every required field, for tests that create sessions directly.
inline SessionRecord TestSession(const std::string& name) {
  SessionRecord s;
  s.name = name;
  s.plan_yaml = "-";
  s.plan_name = "test";
  s.site_json = "{}";
  s.operator_name = "test";
  s.software_version = "test";
  s.backend = "fake";
  s.backend_options_json = "{}";
  s.stand_serial = "ST1";
  s.gyro_serial = "G1";
  s.state = "new";
  return s;
}

// One planned position (1A of start s1, 10 samples), for tests about sessions, not plans.
inline std::vector<PositionRecord> OnePosition() {
  PositionRecord a;
  a.start_id = "s1";
  a.label = "1A";
  a.planned_samples = 10;
  return {a};
}

struct XiMotionRecord {
  bool drive_on = false, loop_closed = false;
};

class FakeRig : public Rig, private Stand, private GyroElectronics {
 public:
  explicit FakeRig(FakeFaults faults, double rate_hz = 10.0)
      : faults_(faults), rng_(faults.seed), rate_hz_(rate_hz) {}

  RigIdentity Identity() override { return {"FAKE-STAND", "FAKE-GYRO", "fake rig"}; }
  Stand& stand() override { return *this; }
  GyroElectronics& gyro() override { return *this; }
  RigTiming Timing() override { return {1.0, 1.0}; }
  double DeviceTime_s() override { return t_s_; }
  void SetBaseAzimuth(double azimuth_deg) override { base_deg_ = azimuth_deg; }

  PositionCode ReadPositionCode() override {
    MaybeLinkError();
    return code_;
  }
  bool Locked() override { return true; }
  MotorState Motor(StandAxis) override { return MotorState::kIdle; }
  GyroStatus Status() override {
    MaybeLinkError();
    if (loop_closed_ && Chance(faults_.rotor_stop_p)) rotor_at_stop_ = true;
    GyroStatus s;
    s.drive_on = drive_on_;
    s.spun_up = drive_on_;
    s.loop_closed = loop_closed_;
    s.rotor_at_stop = rotor_at_stop_;
    return s;
  }
  std::vector<CurrentSample> Read(std::uint64_t first_seq, std::size_t min_count,
                                  std::size_t max_count) override {
    MaybeLinkError();
    // `backlog` samples beyond the minimum are already waiting, as on a device the host fell
    // behind; samples from first_seq on can be fetched again (the device keeps them).
    const std::size_t n = std::min(max_count, min_count + backlog);
    std::vector<CurrentSample> out;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t seq = first_seq + i;
      if (seq >= next_seq_) {
        t_s_ += static_cast<double>(seq + 1 - next_seq_) / rate_hz_;
        next_seq_ = seq + 1;
      }
      const double j = loop_closed_ ? 0.1 + 0.01 * code_.z_index : 0.0;
      out.push_back({seq, t_s_ - static_cast<double>(next_seq_ - 1 - seq) / rate_hz_, j, -j});
    }
    return out;
  }
  std::uint64_t NextSeq() override { return next_seq_; }
  double SampleRate_hz() override { return rate_hz_; }

  std::size_t backlog = 0;  // samples the device holds beyond what the host asks for at least

  const std::vector<XiMotionRecord>& xi_motions() const { return xi_motions_; }
  int z_moves() const { return z_moves_; }
  int spin_ups() const { return spin_ups_; }
  bool drive_on() const { return drive_on_; }
  bool loop_closed() const { return loop_closed_; }

 private:
  bool Chance(double p) {
    return p > 0.0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p;
  }
  void MaybeLinkError() {
    if (Chance(faults_.link_error_p)) ThrowHardware("link.lost", "fake link error");
  }
  void Move(StandAxis axis, int index) override {
    MaybeLinkError();
    if (Chance(faults_.stall_p)) ThrowHardware("hw.motor-stalled", "fake stall");
    if (axis == StandAxis::kXi) {
      xi_motions_.push_back({drive_on_, loop_closed_});
      code_.xi_index = index;
    } else {
      ++z_moves_;
      code_.z_index = index;
    }
    if (Chance(faults_.wrong_code_p)) code_.z_index = (code_.z_index + 1) % kZIndexCount;
    t_s_ += 1.0;
  }
  void SetDrive(bool on) override {
    MaybeLinkError();
    if (!on && Chance(faults_.ignore_drive_off_p)) return;
    drive_on_ = on;
    if (!on) loop_closed_ = false;
  }
  void WaitSpunUp() override {
    MaybeLinkError();
    if (!drive_on_) ThrowHardware("hw.spin-up", "drive off");
    ++spin_ups_;
    t_s_ += 1.0;
  }
  void SetLoop(bool closed) override {
    MaybeLinkError();
    if (!closed && Chance(faults_.ignore_loop_open_p)) return;
    loop_closed_ = closed && drive_on_ && !rotor_at_stop_;
  }

  FakeFaults faults_;
  std::mt19937_64 rng_;
  double rate_hz_;
  double t_s_ = 0.0;
  double base_deg_ = 0.0;
  PositionCode code_;
  bool drive_on_ = false, loop_closed_ = false, rotor_at_stop_ = false;
  std::uint64_t next_seq_ = 0;
  std::vector<XiMotionRecord> xi_motions_;
  int z_moves_ = 0, spin_ups_ = 0;
};

}  // namespace dtg::hw::fake
