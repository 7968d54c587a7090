// Constants of the dynamic model: the GVK-6's rotor and rate-sensor loop, its drive, and the
// stand's motors. The seed gives the loop's structure (after its eq. 1) but no GVK-6 values;
// these are chosen to be plausible and consistent with what the seed does give (Kx ~ 75
// deg/h/mA, maximum precession rate 6 deg/s, rotor stop 0.5 deg, crank 22 deg/s, 250:1
// gearbox, 8-slot Geneva drive). data/gvk6_constants.md gives the reasoning for each.
#pragma once

#include "dtg/request_checks.h"

namespace dtg::sim::physics {

// The limits of the constants beside the rule that each is finite and above 0: the rotor speed
// below which the flexure holds the rotor, as a fraction of nominal; the slots of a Geneva drive;
// the rate of the loop's integration and electronics, Hz (a nutation above 0.45 of it aliases).
inline constexpr Range kCagedSpinFractionRange{0.0, 1.0, true, true};
inline constexpr Range kGenevaSlotsRange{3.0, 1000.0};
inline constexpr Range kLoopRateRange_hz{1e3, 1e6};

// Each Validate() throws dtg::Error (bad input: physics.loop, physics.drive, physics.stand,
// physics.constants) naming the constant out of range. Constants are the model's, not a
// request's: the messages name them as members.

// Rotor and feedback loop, seed (after eq. 1):
//   A (s - j w_n)(theta_dot + w) = M + M_torquer,   w_n = H / A
//   K W(s) = K (1 + T1 s) / (T1 s (1 + T2 s)^2)
struct LoopConstants {
  double kinetic_moment_Nms = 4.0e-3;      // H at nominal speed
  double nutation_frequency_hz = 250.0;    // w_n / 2 pi at nominal speed (H / A)
  double nutation_damping_time_s = 1.0;    // T_n of seed eq. 1 (gas damping); > 0
  double loop_gain_per_s = 129.6;          // K: rate command per rad of deflection, 1/s
  double T1_s = 0.0318;                    // lead / integrator time constant
  double T2_s = 0.00199;                   // double lag of the amplifier
  double design_scale_deg_h_mA = 75.0;     // scale factor the electronics' gain is set for
  double max_precession_rate_deg_s = 6.0;  // torquer amplifier limit (seed: 6 deg/s)
  double rotor_stop_deg = 0.5;             // mechanical stop of the rotor (seed)
  void Validate() const;
};

// Drive (hysteresis synchronous motor of the rotor) and its electronics.
struct DriveConstants {
  double spin_frequency_hz = 200.0;       // nominal spin, informational (12000 rpm)
  double spin_up_s = 20.0;                // constant-torque run-up, 0 -> synchronous speed
  double run_down_time_constant_s = 5.0;  // braked run-down: speed ~ exp(-t / tau)
  double caged_spin_fraction = 0.1;       // below: the flexure holds the rotor to the case
  void Validate() const;
};

// One stand axis: DC motor + 250:1 gearbox driving the Geneva crank.
struct StandConstants {
  int geneva_slots = 8;
  double crank_rate_deg_s = 22.0;       // crank rate at full motor speed (seed)
  double gear_ratio = 250.0;            // motor turns per crank turn (seed: 250)
  double motor_time_constant_s = 0.05;  // mechanical time constant, reflected load included
  double brake_time_constant_s = 0.03;  // motor shorted when switched off (dynamic braking)
  void Validate() const;
};

struct PhysicsConstants {
  LoopConstants loop;
  DriveConstants drive;
  StandConstants stand;
  double loop_rate_hz = 1000.0;  // integration and feedback-electronics rate, >= 1 kHz
  void Validate() const;
};

}  // namespace dtg::sim::physics
