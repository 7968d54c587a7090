#include "dtg/sim/physics/physics_constants.h"

#include <cmath>
#include <string>

#include "dtg/error.h"

namespace dtg::sim::physics {

namespace {

void Positive(const char* id, const char* name, double v) {
  if (!(std::isfinite(v) && v > 0))
    ThrowBadInput(id, std::string(name) + " = " + ValueText(v) + ": must be finite and positive");
}

void InRange(const char* id, const char* name, double v, const Range& range) {
  if (!range.Contains(v))
    ThrowBadInput(id, std::string(name) + " = " + ValueText(v) + " is outside " + range.Text());
}

}  // namespace

void LoopConstants::Validate() const {
  const char* id = "physics.loop";
  Positive(id, "kinetic_moment_Nms", kinetic_moment_Nms);
  Positive(id, "nutation_frequency_hz", nutation_frequency_hz);
  Positive(id, "nutation_damping_time_s", nutation_damping_time_s);
  Positive(id, "loop_gain_per_s", loop_gain_per_s);
  Positive(id, "T1_s", T1_s);
  Positive(id, "T2_s", T2_s);
  Positive(id, "design_scale_deg_h_mA", design_scale_deg_h_mA);
  Positive(id, "max_precession_rate_deg_s", max_precession_rate_deg_s);
  Positive(id, "rotor_stop_deg", rotor_stop_deg);
}

void DriveConstants::Validate() const {
  const char* id = "physics.drive";
  Positive(id, "spin_frequency_hz", spin_frequency_hz);
  Positive(id, "spin_up_s", spin_up_s);
  Positive(id, "run_down_time_constant_s", run_down_time_constant_s);
  InRange(id, "caged_spin_fraction", caged_spin_fraction, kCagedSpinFractionRange);
}

void StandConstants::Validate() const {
  const char* id = "physics.stand";
  InRange(id, "geneva_slots", geneva_slots, kGenevaSlotsRange);
  Positive(id, "crank_rate_deg_s", crank_rate_deg_s);
  Positive(id, "gear_ratio", gear_ratio);
  Positive(id, "motor_time_constant_s", motor_time_constant_s);
  Positive(id, "brake_time_constant_s", brake_time_constant_s);
}

void PhysicsConstants::Validate() const {
  InRange("physics.constants", "loop_rate_hz", loop_rate_hz, kLoopRateRange_hz);
  // The feedback electronics sample the pickoff at the loop rate; a nutation above the Nyquist
  // frequency aliases onto the loop's band and destabilises it.
  if (loop.nutation_frequency_hz >= 0.45 * loop_rate_hz)
    ThrowBadInput("physics.constants",
                  "nutation frequency must stay below 0.45 x loop rate (aliasing)");
  loop.Validate();
  drive.Validate();
  stand.Validate();
}

}  // namespace dtg::sim::physics
