#include "dtg/sim/physics/physics_constants.h"

#include <cmath>

namespace dtg::hw::physics {

namespace {
bool Fail(std::string* why, const char* text) {
  if (why) *why = text;
  return false;
}
bool Positive(double v) { return std::isfinite(v) && v > 0; }
}  // namespace

bool LoopConstants::Validate(std::string* why) const {
  if (!Positive(kinetic_moment_Nms) || !Positive(nutation_frequency_hz) ||
      !Positive(nutation_damping_time_s) || !Positive(loop_gain_per_s) || !Positive(T1_s) ||
      !Positive(T2_s) || !Positive(design_scale_deg_h_mA) || !Positive(max_precession_rate_deg_s) ||
      !Positive(rotor_stop_deg))
    return Fail(why, "loop constants must be finite and positive");
  return true;
}

bool DriveConstants::Validate(std::string* why) const {
  if (!Positive(spin_frequency_hz) || !Positive(spin_up_s) || !Positive(run_down_time_constant_s))
    return Fail(why, "drive constants must be finite and positive");
  if (!(caged_spin_fraction > 0 && caged_spin_fraction < 1))
    return Fail(why, "caged_spin_fraction must lie in (0, 1)");
  return true;
}

bool StandConstants::Validate(std::string* why) const {
  if (geneva_slots < 3) return Fail(why, "a Geneva drive needs at least 3 slots");
  if (!Positive(crank_rate_deg_s) || !Positive(gear_ratio) || !Positive(motor_time_constant_s) ||
      !Positive(brake_time_constant_s))
    return Fail(why, "stand constants must be finite and positive");
  return true;
}

bool PhysicsConstants::Validate(std::string* why) const {
  if (!(loop_rate_hz >= 1000.0 && loop_rate_hz <= 1e6))
    return Fail(why, "loop_rate_hz must lie in [1 kHz, 1 MHz]");
  // The feedback electronics sample the pickoff at the loop rate; a nutation above the Nyquist
  // frequency aliases onto the loop's band and destabilises it.
  if (loop.nutation_frequency_hz >= 0.45 * loop_rate_hz)
    return Fail(why, "nutation frequency must stay below 0.45 x loop rate (aliasing)");
  return loop.Validate(why) && drive.Validate(why) && stand.Validate(why);
}

}  // namespace dtg::hw::physics
