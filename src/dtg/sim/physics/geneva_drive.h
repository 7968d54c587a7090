// Geneva (Maltese-cross) drive kinematics, seed eq. 3 (docs/physics.md section 13).
//
// A crank of radius r turns at a constant rate; its pin enters one of the n slots of the cross
// (centre distance c, lambda = r / c = sin(pi / n)), turns the cross by 360/n deg, leaves the slot
// and the locking disc holds the cross still until the next turn of the crank.
//
// The crank angle `a` is measured here from the line of centres, pointing at the cross: the pin
// is in a slot for |a| <= a_max = pi/2 - pi/n (67.5 deg of crank either side for n = 8, so 135 deg
// of motion and 225 deg of locked dwell per crank turn). In the slot
//   beta(a)      = atan(lambda sin a / (1 - lambda cos a))          cross angle from mid-stroke
//   dbeta / da   = lambda (cos a - lambda) / (1 - 2 lambda cos a + lambda^2)
// The seed prints the same law with the crank angle measured from the opposite ray
// (cos a + lambda), and with the crank rate's dot lost in printing. Peak at a = 0:
//   dbeta/dt max = lambda / (1 - lambda) * crank rate = 13.6 deg/s at n = 8, 22 deg/s (seed).
//
// For a crank that keeps turning, the crank angle is unwrapped: the crank angle
// c = -pi + 2 pi k is the middle of the dwell at index k (cross angle k * 360/n), so the cross
// angle is a continuous, monotonic function of c and one crank turn is one index.
#pragma once

namespace dtg::sim::physics {

class GenevaDrive {
 public:
  explicit GenevaDrive(int slots = 8);

  int slots() const { return slots_; }
  double lambda() const { return lambda_; }
  double index_step_rad() const { return index_step_rad_; }
  double engaged_half_angle_rad() const { return a_max_rad_; }  // a_max

  // Cross angle, rad, for the unwrapped crank angle c (c = -pi + 2 pi k: locked at index k).
  double CrossAngle_rad(double crank_rad) const;
  // d(cross angle) / d(crank angle), dimensionless; 0 while locked.
  double RateRatio(double crank_rad) const;
  // True while the pin is outside every slot: the locking disc holds the cross.
  bool Locked(double crank_rad) const;
  // Crank angle at the middle of the dwell of `index`.
  static double DwellCentre_rad(int index);
  // The index whose dwell (or, while moving, whose stroke start) the crank is in:
  // floor((c + pi) / 2 pi).
  static int CrankTurn(double crank_rad);

  // Peak cross rate per unit crank rate, lambda / (1 - lambda).
  double PeakRateRatio() const { return lambda_ / (1.0 - lambda_); }

 private:
  // Local crank angle a in [-pi, pi) from the line of centres, and the turn it belongs to.
  double Local(double crank_rad, int* turn) const;

  int slots_;
  double lambda_;
  double index_step_rad_;
  double a_max_rad_;
};

}  // namespace dtg::sim::physics
