#include "dtg/sim/static_simulator.h"

#include "dtg/request_checks.h"

#include <algorithm>
#include <cmath>

#include "dtg/current_model.h"
#include "dtg/dtg_model.h"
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

    DriftWalk walk;
    walk.q_deg_h_rts = noise.drift_random_walk_deg_h_per_rth / std::sqrt(kSecondsPerHour);
    const double psi_rad = start.base_azimuth_deg * kDegToRad;
    double t_s = 0.0;
    for (const PlannedPosition& pos : start.positions) {
      VisitTruth visit;
      visit.row = static_cast<int>(out.measurements.rows.size());
      const std::array<double, 3> passport_rad = passport_.AnglesRad(pos.label);
      const double lock_sigma_rad = noise.lock_repeatability_arcsec * kArcsecToRad;
      for (int k = 0; k < 3; ++k) {
        visit.lock_extra_rad[k] = rng_.Gaussian(lock_sigma_rad);
        visit.angles_rad[k] = passport_rad[k] + visit.lock_extra_rad[k];
      }
      const double theta_rad = pos.theta_deg * kDegToRad, phi_rad = pos.phi_deg * kDegToRad;
      visit.J_steady_mA = SteadyStateCurrents_mA(gyro_.parameters, st.w0_deg_h, theta_rad, phi_rad,
                                                 psi_rad, visit.angles_rad, site_);

      walk.Advance(pos.settle_s, rng_);
      t_s += pos.settle_s;
      visit.dwell_start_s = t_s;
      const long n = std::max(1L, std::lround(pos.dwell_s * plan_.sample_rate_hz));
      const double interval_s = pos.dwell_s / static_cast<double>(n);

      const bool sample_level = options_.keep_samples ||
                                options_.level == StaticSimulationOptions::Level::kSamples ||
                                !adc_.Dithered(noise.noise_current_sigma_mA);
      Eigen::Vector2d mean_mA;
      if (sample_level) {
        RowSamples raw{visit.row, t_s + interval_s, interval_s, {}};
        if (options_.keep_samples) raw.J_mA.reserve(static_cast<size_t>(n));
        Eigen::Vector2d sum_mA = Eigen::Vector2d::Zero(), walk_sum = Eigen::Vector2d::Zero();
        for (long i = 0; i < n; ++i) {
          walk.Advance(interval_s, rng_);
          walk_sum += walk.b_deg_h;
          // The model is linear in the drift: a drift b shifts the currents by -K^-1 b.
          const Eigen::Vector2d J = visit.J_steady_mA - Kinv_ * walk.b_deg_h;
          Eigen::Vector2d reading;
          for (int a = 0; a < 2; ++a)
            reading(a) = adc_.Convert(J(a) + rng_.Gaussian(noise.noise_current_sigma_mA));
          sum_mA += reading;
          if (options_.keep_samples) raw.J_mA.push_back(reading);
        }
        mean_mA = sum_mA / static_cast<double>(n);
        visit.walk_mean_deg_h = walk_sum / static_cast<double>(n);
        if (options_.keep_samples) out.samples.push_back(std::move(raw));
      } else {
        visit.walk_mean_deg_h = walk.AdvanceReturningMean(pos.dwell_s, rng_);
        const double sigma_mean_mA =
            std::sqrt((noise.noise_current_sigma_mA * noise.noise_current_sigma_mA +
                       adc_.step_mA() * adc_.step_mA() / 12.0) /
                      static_cast<double>(n));
        mean_mA = visit.J_steady_mA - Kinv_ * visit.walk_mean_deg_h;
        mean_mA(0) += rng_.Gaussian(sigma_mean_mA);
        mean_mA(1) += rng_.Gaussian(sigma_mean_mA);
      }
      t_s += pos.dwell_s;

      MeasurementRow row;
      row.gyro = gyro_.id;
      row.start = start.id;
      row.position = pos.label;
      row.theta_deg = pos.theta_deg;
      row.phi_deg = pos.phi_deg;
      row.base_azimuth_deg = start.base_azimuth_deg;
      row.J_mA = mean_mA;
      row.sigma_J_mA = SigmaOfMean_mA(theta_rad, phi_rad, psi_rad, passport_rad, st.w0_deg_h, n,
                                      visit.dwell_start_s, pos.dwell_s);
      row.samples = n;
      row.duration_s = pos.dwell_s;
      out.measurements.rows.push_back(row);
      out.truth.visits.push_back(visit);
    }
  }

  // The exact sigma of a row's mean (header: three independent contributions).
  Eigen::Vector2d SigmaOfMean_mA(double theta_rad, double phi_rad, double psi_rad,
                                 const std::array<double, 3>& passport_rad,
                                 const Eigen::Vector2d& /*w0_deg_h*/, long n, double dwell_start_s,
                                 double dwell_s) const {
    return RowVarianceOfMean(gyro_, site_, theta_rad, phi_rad, psi_rad, passport_rad,
                             {n, dwell_start_s, dwell_s})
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
