// The static generator: the fast path that turns a test plan into a measurements set with the
// truth behind it, for tests and sensitivity studies (no file I/O, no allocation beyond the
// result). The dynamic model (src/dtg/sim/physics) has the same steady state; this is its long-time
// average, drawn directly.
//
// At each visit of a stand position the gyro's steady-state currents are those of the shared
// model (seed eq. 2, docs/physics.md section 7, PredictCurrents_mA):
//   J = K^-1 (w_case - w0_start - b(t) - Wn n - wh nz n),
//   w_case = At w_g, n = At (0, 0, 1), At = E(passport + lock) A(theta, phi) R3(psi)
// with
//   w0_start = w0_mean + N(0, turn_on_spread^2)     per start and axis, deg/h
//   b(t)     random walk of the drift inside a start, b(0) = 0 at turn-on, E b(t)^2 = q^2 t
//   lock     extra (alpha, beta, gamma) per visit, N(0, lock_repeatability^2) each
//   psi      the start's base azimuth (plan)
// and each current sample, at the plan's sample rate, is J + N(0, noise_current_sigma^2) passed
// through the ADC (sim/current_adc.h).
//
// Time line of one start: turn-on at t = 0, then for each position in plan order settle_s, then
// dwell_s of sampling. (The time to turn the platform belongs to the dynamic model; the plan's
// settle time stands for it here.)
//
// The reported sigma_J of each row is the exact standard deviation of its mean under this noise
// model, about the steady state of the nominal position with the start's turn-on w0:
//   var = (sigma_w^2 + ADC) / N                            white noise and ADC, see CurrentAdc
//       + diag(K^-1 K^-T) q^2 (t_dwell_start + T_dwell / 3) random walk since turn-on, averaged
//       + diag(G G^T) sigma_lock^2                          lock repeatability, G = dJ/d(angles)
// It ignores the correlation of the random walk between the rows of one start, which makes it
// conservative for differences of rows (the seed's analytic solution) rather than optimistic.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/random_normal.h"
#include "dtg/site.h"

namespace dtg::sim {

struct StaticSimulationOptions {
  // kSamples simulates every current sample (needed for raw samples and for an ADC that is not
  // dithered by the noise). kMeans draws each mean from its exact distribution (white noise and
  // dithered ADC: N(0, (sigma^2 + q^2/12)/N); the random walk: the exact joint law of its dwell
  // mean and end value), about 100 times faster; it falls back to kSamples per row when the
  // ADC is not dithered (noise sigma below one step). The two give the same statistics, not
  // the same draws.
  enum class Level { kSamples, kMeans };
  Level level = Level::kSamples;
  // Fill StaticSimulation::samples: needs kSamples (the request's field `samples`).
  bool keep_samples = false;
  // Throws dtg::Error (bad input, request.level) for samples kept with kMeans: means drawn
  // directly have no samples.
  void Validate() const;
};

// One visit of a stand position, as simulated.
struct VisitTruth {
  int row = 0;                             // index into the measurement rows
  std::array<double, 3> lock_extra_rad{};  // random extra alpha, beta, gamma of this visit
  std::array<double, 3> angles_rad{};      // passport + extra: the angles At was built from
  Eigen::Vector2d J_steady_mA = Eigen::Vector2d::Zero();      // noise-free, start's w0, no walk
  Eigen::Vector2d walk_mean_deg_h = Eigen::Vector2d::Zero();  // mean of b(t) over the dwell
  double dwell_start_s = 0.0;                                 // since the start's turn-on
};

struct StartTruth {
  std::string id;
  Eigen::Vector2d w0_deg_h = Eigen::Vector2d::Zero();  // drawn at turn-on
};

struct StaticTruth {
  GyroDescription gyro;
  StandPassport passport;
  Site site;
  std::vector<StartTruth> starts;
  std::vector<VisitTruth> visits;  // one per measurement row, same order
};

// Raw current samples of one row (what the ADC reported), when kept.
struct RowSamples {
  int row = 0;
  double first_s = 0.0;  // time of the first sample since the start's turn-on
  double interval_s = 0.0;
  std::vector<Eigen::Vector2d> J_mA;
};

struct StaticSimulation {
  MeasurementSet measurements;
  StaticTruth truth;
  std::vector<RowSamples> samples;
};

// Simulates the whole plan. Randomness comes only from `rng`, in a fixed order (per start: w0;
// per visit: lock angles, then the drift walk and noise). Throws dtg::Error (bad input) on an
// invalid gyro description.
StaticSimulation SimulateStatic(const TestPlan& plan, const GyroDescription& gyro,
                                const StandPassport& passport, const Site& site, NormalSource& rng,
                                const StaticSimulationOptions& options = {});

// The noise-free steady-state currents at one stand orientation: PredictCurrents_mA with
// At = CaseFromGeo(theta, phi, psi, angles). The dynamic model's steady state is tested against
// this.
Eigen::Vector2d SteadyStateCurrents_mA(const GyroParameters& gyro, const Eigen::Vector2d& w0_deg_h,
                                       double theta_rad, double phi_rad, double psi_rad,
                                       const std::array<double, 3>& angles_rad, const Site& site);

}  // namespace dtg::sim
