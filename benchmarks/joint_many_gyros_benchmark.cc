// Joint fit of N gyros sharing one stand (issue 3): each gyro measured on 8 positions x 4 base
// azimuths (0/90/180/270 deg, two starts per azimuth), passport estimated with 10- or 900-arcsec
// tilt priors or none (the third argument; 0: the fit holds the start tilts by inner
// constraints); 24 parameters per gyro + 24 angles. Times the whole JointCalibration (solve,
// Jacobian, covariance and observability); reports peak resident memory of the process (getrusage),
// so run one size per process for a clean figure (the second argument: JointOptions::num_threads):
//   build/benchmarks/joint_many_gyros_benchmark --benchmark_filter='gyros:1000/threads:2'
// The data are generated here with the shared model (PredictCurrents_mA) and a fixed seed.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <random>

#include "dtg/dtg_model.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg {
namespace {

struct Scenario {
  MeasurementSet set;
  StandPassport priors;
};

Scenario MakeScenario(int gyros, double prior_arcsec, const Site& site) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> tilt(0.0, 10.0 * kArcsecToRad), noise(0.0, 3e-4);
  std::uniform_real_distribution<double> gamma(-0.05 * kDegToRad, 0.05 * kDegToRad), scale(60, 90),
      small(-3, 3);
  const char* letters = "ABCD";
  std::map<std::string, std::array<double, 3>> truth;
  Scenario s;
  for (int group = 1; group <= 2; ++group)
    for (int k = 0; k < 4; ++k) {
      const std::string label = std::to_string(group) + letters[k];
      truth[label] = {tilt(rng), tilt(rng), gamma(rng)};
      PassportEntry& e = s.priors.positions[label];
      // 0: no prior, the fit holds the tilts the data do not give by inner constraints.
      if (prior_arcsec > 0) e.sigma_rad[0] = e.sigma_rad[1] = prior_arcsec * kArcsecToRad;
    }
  for (int g = 0; g < gyros; ++g) {
    GyroParameters p;
    p.scale_deg_h_mA = {scale(rng), small(rng), small(rng), scale(rng)};
    p.gdrift_deg_h_g = {small(rng), small(rng), small(rng), small(rng)};
    for (int az = 0; az < 4; ++az)
      for (int group = 1; group <= 2; ++group) {
        const double w0[2] = {small(rng), small(rng)};
        for (int k = 0; k < 4; ++k) {
          MeasurementRow r;
          r.gyro = "g" + std::to_string(g);
          r.start = "s" + std::to_string(group) + "a" + std::to_string(az);
          r.position = std::to_string(group) + letters[k];
          r.theta_deg = group == 1 ? 0.0 : 90.0;
          r.phi_deg = 90.0 * k;
          r.base_azimuth_deg = 90.0 * az;
          const auto& e = truth[r.position];
          const Mat3<double> At = CaseFromGeo(r.theta_deg * kDegToRad, r.phi_deg * kDegToRad,
                                              r.base_azimuth_deg * kDegToRad, e[0], e[1], e[2]);
          const CaseInputs<double> in = CaseInputsOf(At, site.EarthRate_g_deg_h());
          r.J_mA =
              PredictCurrents_mA(p.scale_deg_h_mA.data(), p.gdrift_deg_h_g.data(), 0.0, w0, in) +
              Eigen::Vector2d(noise(rng), noise(rng));
          r.sigma_J_mA = Eigen::Vector2d::Constant(3e-4);
          s.set.rows.push_back(r);
        }
      }
  }
  return s;
}

void BM_JointManyGyros(benchmark::State& state) {
  const Site site = MakeSite(55.75, 150.0);
  const Scenario s =
      MakeScenario(static_cast<int>(state.range(0)), static_cast<double>(state.range(2)), site);
  JointOptions o;
  o.estimate_passport = true;
  o.num_threads = static_cast<int>(state.range(1));
  int parameters = 0;
  for (auto _ : state) {
    const CalibrationResult r = JointCalibration(s.set, s.priors, site, o);
    parameters = r.parameter_count;
    benchmark::DoNotOptimize(r.gyros.data());
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["parameters"] = parameters;
  state.counters["rows"] = static_cast<double>(s.set.rows.size());
  state.counters["peak_rss_MB"] = u.ru_maxrss / 1024.0;
}
BENCHMARK(BM_JointManyGyros)
    ->ArgNames({"gyros", "threads", "prior_arcsec"})
    ->ArgsProduct({{10, 100, 1000, 10000}, {1, 2}, {10, 900, 0}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace dtg

BENCHMARK_MAIN();
