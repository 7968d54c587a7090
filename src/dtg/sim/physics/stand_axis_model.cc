#include "dtg/sim/physics/stand_axis_model.h"

#include <cmath>

#include "dtg/error.h"
#include "dtg/units.h"

namespace dtg::sim::physics {

StandAxisModel::StandAxisModel(const StandConstants& c, int initial_index)
    : c_(c),
      geneva_(c.geneva_slots),
      crank_rad_(GenevaDrive::DwellCentre_rad(initial_index)),
      angle_rad_(geneva_.CrossAngle_rad(crank_rad_)) {
  c.Validate();
}

void StandAxisModel::SetMotor(int direction) {
  target_active_ = false;
  direction_ = direction > 0 ? 1 : direction < 0 ? -1 : 0;
}

void StandAxisModel::MoveToIndex(int index) {
  target_active_ = true;
  target_index_ = index;
}

int StandAxisModel::Index() const {
  return static_cast<int>(std::lround(angle_rad_ / geneva_.index_step_rad()));
}

int StandAxisModel::PositionCode() const {
  if (!Locked()) return kNoCode;
  const int n = geneva_.slots();
  return ((Index() % n) + n) % n;
}

void StandAxisModel::Step(double dt_s) {
  if (target_active_) {
    // Firmware: stop on the target's code, otherwise run towards it.
    if (Locked() && Index() == target_index_) {
      direction_ = 0;
      target_active_ = false;
    } else {
      direction_ = target_index_ * geneva_.index_step_rad() > angle_rad_ ? 1 : -1;
    }
  }
  const bool was_locked = Locked();
  const double tau = direction_ != 0 ? c_.motor_time_constant_s : c_.brake_time_constant_s;
  const double target = jammed_ ? 0.0 : direction_ * c_.crank_rate_deg_s * kDegToRad;
  const double decay = std::exp(-dt_s / tau);
  // Exact solution of r' = (target - r) / tau over the step, and its integral for the angle.
  const double r0 = jammed_ ? 0.0 : crank_rate_rad_s_;
  crank_rate_rad_s_ = target + (r0 - target) * decay;
  crank_rad_ += target * dt_s + (r0 - target) * tau * (1.0 - decay);
  // Below a micro-degree per second the braked motor has stopped (avoids an endless tail).
  if (direction_ == 0 && std::fabs(crank_rate_rad_s_) < 1e-8) crank_rate_rad_s_ = 0.0;
  const double before = angle_rad_;
  angle_rad_ = geneva_.CrossAngle_rad(crank_rad_);
  mean_rate_rad_s_ = (angle_rad_ - before) / dt_s;
  if (!was_locked && Locked()) ++lock_events_;
}

}  // namespace dtg::sim::physics
