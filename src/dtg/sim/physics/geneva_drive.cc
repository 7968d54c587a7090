#include "dtg/sim/physics/geneva_drive.h"

#include <cmath>

#include "dtg/error.h"
#include "dtg/units.h"

namespace dtg::sim::physics {

GenevaDrive::GenevaDrive(int slots)
    : slots_(slots),
      lambda_(std::sin(kPi / slots)),
      index_step_rad_(2.0 * kPi / slots),
      a_max_rad_(kPi / 2 - kPi / slots) {
  if (slots < 3) ThrowBadInput("geneva.slots", "a Geneva drive needs at least 3 slots");
}

double GenevaDrive::DwellCentre_rad(int index) { return -kPi + 2.0 * kPi * index; }

int GenevaDrive::CrankTurn(double crank_rad) {
  return static_cast<int>(std::floor((crank_rad + kPi) / (2.0 * kPi)));
}

double GenevaDrive::Local(double crank_rad, int* turn) const {
  *turn = CrankTurn(crank_rad);
  // Turn k spans c in [-pi + 2 pi k, pi + 2 pi k): its middle (a = 0) is the middle of the
  // stroke from index k to k + 1.
  return crank_rad - 2.0 * kPi * *turn;
}

double GenevaDrive::CrossAngle_rad(double crank_rad) const {
  int k;
  const double a = Local(crank_rad, &k);
  const double base = index_step_rad_ * k;
  if (a < -a_max_rad_) return base;
  if (a > a_max_rad_) return base + index_step_rad_;
  const double beta = std::atan2(lambda_ * std::sin(a), 1.0 - lambda_ * std::cos(a));
  return base + 0.5 * index_step_rad_ + beta;
}

double GenevaDrive::RateRatio(double crank_rad) const {
  int k;
  const double a = Local(crank_rad, &k);
  if (std::fabs(a) > a_max_rad_) return 0.0;
  const double c = std::cos(a);
  return lambda_ * (c - lambda_) / (1.0 - 2.0 * lambda_ * c + lambda_ * lambda_);
}

bool GenevaDrive::Locked(double crank_rad) const {
  int k;
  return std::fabs(Local(crank_rad, &k)) > a_max_rad_;
}

}  // namespace dtg::sim::physics
