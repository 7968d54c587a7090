#include "dtg/sim/static_simulator.h"

#include "dtg/request_checks.h"

#include <algorithm>
#include <cmath>

#include "dtg/current_model.h"
#include "dtg/dtg_model.h"
#include "dtg/measurement_visit.h"
#include "dtg/rotations.h"
#include "dtg/sim/current_adc.h"
#include "dtg/sim/row_sigma.h"
#include "dtg/units.h"

namespace dtg::sim {

Eigen::Vector2d SteadyStateCurrents_mA(const GyroParameters& gyro, const Eigen::Vector2d& w0_deg_h,
                                       double theta_rad, double phi_rad, double psi_rad,
                                       const std::array<double, 3>& angles_rad, const Site& site) {
  const Mat3<double> At = CaseFromGeo(theta_rad, phi_rad, psi_rad, angles_rad[kAlpha],
                                      angles_rad[kBeta], angles_rad[kGamma]);
  const CaseInputs<double> in = CaseInputsOf<double>(At, site.EarthRate_g_deg_h());
  return PredictCurrents_mA(gyro.scale_deg_h_mA.data(), gyro.gdrift_deg_h_g.data(),
                            gyro.wh_deg_h_g2, w0_deg_h.data(), in);
}

namespace {

// The drift random walk b(t) of one start, deg/h per axis, with E b(t)^2 = q^2 t.
struct DriftWalk {
  double q_deg_h_rts = 0.0;  // deg/h per sqrt(s)
  Eigen::Vector2d b_deg_h = Eigen::Vector2d::Zero();

  void Advance(double dt_s, NormalSource& rng) {
    const double s = q_deg_h_rts * std::sqrt(dt_s);
    b_deg_h(0) += rng.Gaussian(s);
    b_deg_h(1) += rng.Gaussian(s);
  }
  // Exact joint law of a Brownian path over [0, T] from b: end = b + s Z1 sqrt(T),
  // mean = b + (end - b) / 2 + s sqrt(T / 12) Z2 (Var mean = T/3, Cov(mean, end) = T/2).
  Eigen::Vector2d AdvanceReturningMean(double T_s, NormalSource& rng) {
    Eigen::Vector2d mean;
    for (int i = 0; i < 2; ++i) {
      const double step = rng.Gaussian(q_deg_h_rts * std::sqrt(T_s));
      mean(i) = b_deg_h(i) + 0.5 * step + rng.Gaussian(q_deg_h_rts * std::sqrt(T_s / 12.0));
      b_deg_h(i) += step;
    }
    return mean;
  }
};

// What runs on through the visits of one start: the drift walk and the time since turn-on.
struct StartClock {
  DriftWalk walk;
  double t_s = 0.0;
};

class Generator {
 public:
  Generator(const TestPlan& plan, const GyroDescription& gyro, const StandPassport& passport,
            const Site& site, NormalSource& rng, const StaticSimulationOptions& options)
      : plan_(plan),
        gyro_(gyro),
        passport_(passport),
        site_(site),
        rng_(rng),
        options_(options),
        adc_(gyro.noise.adc_bits, gyro.noise.adc_range_mA),
        Kinv_(gyro.parameters.K().inverse()) {}

  StaticSimulation Run() {
    StaticSimulation out;
    out.measurements.source = "simulated";
    out.measurements.rows.reserve(plan_.PositionCount());
    out.truth.visits.reserve(plan_.PositionCount());
    for (const PlannedStart& start : plan_.starts) RunStart(start, out);
    // A noise-free simulation has zero sigmas, which the contract does not allow: then the file
    // carries none (all rows or none, docs/formats.md) and the estimators fit the residual level.
    bool all_positive = true;
    for (const MeasurementRow& r : out.measurements.rows)
      all_positive = all_positive && (*r.sigma_J_mA)(0) > 0 && (*r.sigma_J_mA)(1) > 0;
    if (!all_positive)
      for (MeasurementRow& r : out.measurements.rows) r.sigma_J_mA.reset();
    out.truth.gyro = gyro_;
    out.truth.passport = passport_;
    out.truth.site = site_;
    return out;
  }

 private:
  void RunStart(const PlannedStart& start, StaticSimulation& out) {
    const GyroNoise& noise = gyro_.noise;
    StartTruth st{start.id, gyro_.w0_mean_deg_h};
    st.w0_deg_h(0) += rng_.Gaussian(noise.turn_on_spread_deg_h);
    st.w0_deg_h(1) += rng_.Gaussian(noise.turn_on_spread_deg_h);
    out.truth.starts.push_back(st);

    StartClock clock;
    clock.walk.q_deg_h_rts = noise.drift_random_walk_deg_h_per_rth / std::sqrt(kSecondsPerHour);
    for (const PlannedPosition& pos : start.positions)
      RunVisit(VisitOf(start, pos), st.w0_deg_h, clock, out);
  }

  // One visit: its lock angles, the settle, the dwell's mean currents, its row and its truth.
  void RunVisit(const StandVisit& v, const Eigen::Vector2d& w0_deg_h, StartClock& clock,
                StaticSimulation& out) {
    const GyroNoise& noise = gyro_.noise;
    VisitTruth visit;
    visit.row = static_cast<int>(out.measurements.rows.size());
    const std::array<double, 3> passport_rad = passport_.AnglesRad(v.label);
    const double lock_sigma_rad = noise.lock_repeatability_arcsec * kArcsecToRad;
    for (int k = 0; k < 3; ++k) {
      visit.lock_extra_rad[k] = rng_.Gaussian(lock_sigma_rad);
      visit.angles_rad[k] = passport_rad[k] + visit.lock_extra_rad[k];
    }
    visit.J_steady_mA = SteadyStateCurrents_mA(
        gyro_.parameters, w0_deg_h, v.theta_deg * kDegToRad, v.phi_deg * kDegToRad,
        v.base_azimuth_deg * kDegToRad, visit.angles_rad, site_);

    clock.walk.Advance(v.settle_s, rng_);
    clock.t_s += v.settle_s;
    visit.dwell_start_s = clock.t_s;
    const long n = std::max(1L, std::lround(v.dwell_s * plan_.sample_rate_hz));
    const bool sample_level = options_.keep_samples ||
                              options_.level == StaticSimulationOptions::Level::kSamples ||
                              !adc_.Dithered(noise.noise_current_sigma_mA);
    const Eigen::Vector2d mean_mA = sample_level ? SampledMean_mA(v, n, clock, visit, out)
                                                 : DrawnMean_mA(v, n, clock.walk, visit);
    clock.t_s += v.dwell_s;

    MeasurementRow row = RowAt(v, gyro_.id, &names_);
    row.J_mA = mean_mA;
    row.sigma_J_mA = SigmaOfMean_mA(v, passport_rad, n, visit.dwell_start_s);
    row.samples = n;
    row.duration_s = v.dwell_s;
    out.measurements.rows.push_back(row);
    out.truth.visits.push_back(visit);
  }

  // The mean of the dwell's n samples, each drawn through the ADC (kept in `out` when asked).
  Eigen::Vector2d SampledMean_mA(const StandVisit& v, long n, StartClock& clock, VisitTruth& visit,
                                 StaticSimulation& out) {
    const GyroNoise& noise = gyro_.noise;
    const double interval_s = v.dwell_s / static_cast<double>(n);
    RowSamples raw{visit.row, clock.t_s + interval_s, interval_s, {}};
    if (options_.keep_samples) raw.J_mA.reserve(static_cast<size_t>(n));
    Eigen::Vector2d sum_mA = Eigen::Vector2d::Zero(), walk_sum = Eigen::Vector2d::Zero();
    for (long i = 0; i < n; ++i) {
      clock.walk.Advance(interval_s, rng_);
      walk_sum += clock.walk.b_deg_h;
      // The model is linear in the drift: a drift b shifts the currents by -K^-1 b.
      const Eigen::Vector2d J = visit.J_steady_mA - Kinv_ * clock.walk.b_deg_h;
      Eigen::Vector2d reading;
      for (int a = 0; a < 2; ++a)
        reading(a) = adc_.Convert(J(a) + rng_.Gaussian(noise.noise_current_sigma_mA));
      sum_mA += reading;
      if (options_.keep_samples) raw.J_mA.push_back(reading);
    }
    visit.walk_mean_deg_h = walk_sum / static_cast<double>(n);
    if (options_.keep_samples) out.samples.push_back(std::move(raw));
    return sum_mA / static_cast<double>(n);
  }

  // The dwell's mean drawn from its exact law (a dithered ADC: header, kMeans).
  Eigen::Vector2d DrawnMean_mA(const StandVisit& v, long n, DriftWalk& walk, VisitTruth& visit) {
    const GyroNoise& noise = gyro_.noise;
    visit.walk_mean_deg_h = walk.AdvanceReturningMean(v.dwell_s, rng_);
    const double sigma_mean_mA =
        std::sqrt((noise.noise_current_sigma_mA * noise.noise_current_sigma_mA +
                   adc_.step_mA() * adc_.step_mA() / 12.0) /
                  static_cast<double>(n));
    Eigen::Vector2d mean_mA = visit.J_steady_mA - Kinv_ * visit.walk_mean_deg_h;
    mean_mA(0) += rng_.Gaussian(sigma_mean_mA);
    mean_mA(1) += rng_.Gaussian(sigma_mean_mA);
    return mean_mA;
  }

  // The exact sigma of a row's mean (header: three independent contributions).
  Eigen::Vector2d SigmaOfMean_mA(const StandVisit& v, const std::array<double, 3>& passport_rad,
                                 long n, double dwell_start_s) const {
    return RowVarianceOfMean(gyro_, site_, v.theta_deg * kDegToRad, v.phi_deg * kDegToRad,
                             v.base_azimuth_deg * kDegToRad, passport_rad,
                             {n, dwell_start_s, v.dwell_s})
        .Total_mA2()
        .cwiseSqrt();
  }

  const TestPlan& plan_;
  const GyroDescription& gyro_;
  const StandPassport& passport_;
  const Site& site_;
  NormalSource& rng_;
  const StaticSimulationOptions& options_;
  const CurrentAdc adc_;
  const Eigen::Matrix2d Kinv_;
  LabelPool names_;  // the rows' names: one text per start, position and gyro
};

}  // namespace

void StaticSimulationOptions::Validate() const {
  CheckNeeds("request.level", "samples", keep_samples, {{"level", "samples"}},
             level == Level::kSamples);
}

StaticSimulation SimulateStatic(const TestPlan& plan, const GyroDescription& gyro,
                                const StandPassport& passport, const Site& site, NormalSource& rng,
                                const StaticSimulationOptions& options) {
  options.Validate();
  ValidateGyroDescription(gyro, "gyro '" + gyro.id + "'");
  return Generator(plan, gyro, passport, site, rng, options).Run();
}

}  // namespace dtg::sim
