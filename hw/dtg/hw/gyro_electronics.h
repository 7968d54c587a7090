// The gyro's service electronics as the sequencer sees it (docs/physics.md section 13): the drive
// that spins the rotor, the rate-sensor feedback loop, and the stream of torquer currents.
//
// Switching the drive and the loop is protected: only SafetyGuard may do it (the loop must never
// be closed or the drive switched on while the frame turns about xi).
#pragma once

#include <cstdint>
#include <vector>

namespace dtg::hw {

// One torquer-current sample. `seq` counts samples since the device started (no gaps, no
// repeats: the sequencer uses it to store every sample exactly once across reconnections).
struct CurrentSample {
  std::uint64_t seq = 0;
  double t_s = 0.0;    // device time
  double Jx_mA = 0.0;  // torquer current about the case x axis
  double Jy_mA = 0.0;
};

struct GyroStatus {
  bool drive_on = false;
  bool spun_up = false;  // rotor at its nominal speed
  bool loop_closed = false;
  bool rotor_at_stop = false;   // the rotor hit its 0.5 deg stop: the gyro is lost
  bool loop_saturated = false;  // the torquer current is at its limit
};

class GyroElectronics {
 public:
  virtual ~GyroElectronics() = default;
  virtual GyroStatus Status() = 0;
  // Samples with seq >= first_seq, at least `min_count` of them (blocks until the device has
  // produced them, bounded by the backend's timeout) and at most `max_count`. Samples older than
  // first_seq are discarded by the device.
  virtual std::vector<CurrentSample> Read(std::uint64_t first_seq, std::size_t min_count,
                                          std::size_t max_count) = 0;
  // Sequence number of the next sample the device will produce.
  virtual std::uint64_t NextSeq() = 0;
  // Nominal sample rate, Hz.
  virtual double SampleRate_hz() = 0;

 protected:
  friend class SafetyGuard;
  virtual void SetDrive(bool on) = 0;
  // Returns once the rotor is spun up (drive on) or throws dtg::Error (hardware) on timeout.
  virtual void WaitSpunUp() = 0;
  virtual void SetLoop(bool closed) = 0;
};

}  // namespace dtg::hw
