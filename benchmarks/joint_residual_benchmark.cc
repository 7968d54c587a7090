// The joint fit's measurement residual with its Jacobian: closed form (what the fit uses) against
// Ceres' autodiff of the templated model (size-14 Jets), and the in-process cost of the fit on
// the problem of benchmarks/compare_scipy.py (seed plan x 4 runs x 8 base azimuths: 256 rows,
// 160 parameters, passport estimated with 10-arcsec tilt priors), without process start-up.
//   build/benchmarks/joint_residual_benchmark
#include <benchmark/benchmark.h>

#include <memory>
#include <random>

#include "dtg/estimators/joint/current_residual.h"
#include "dtg/estimators/joint/joint_estimator.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

template <typename Residual>
void BM_Residual(benchmark::State& state) {
  const Eigen::Vector3d w_g(0, 8.4652, 12.4328);
  const Eigen::Matrix3d A = SetPosition(kPi / 2, kPi / 4) * R3(0.3);
  std::unique_ptr<ceres::CostFunction> f(
      Residual::Create(A, w_g, Eigen::Vector2d(0.1, -0.05), Eigen::Vector2d(1e3, 1e3)));
  double scale[4] = {75, 1.5, -1.4, 74}, gdrift[4] = {2.05, 2.07, 0.28, 0.26}, wh[1] = {0.0},
         w0[2] = {-1.1, -0.87}, angles[3] = {1e-5, -2e-5, 3e-4};
  const double* p[5] = {scale, gdrift, wh, w0, angles};
  double r[2], j0[8], j1[8], j2[2], j3[4], j4[6];
  double* jac[5] = {j0, j1, j2, j3, j4};
  for (auto _ : state) {
    f->Evaluate(p, r, jac);
    benchmark::DoNotOptimize(j4);
  }
}
BENCHMARK_TEMPLATE(BM_Residual, WhitenedCurrentResidual);
BENCHMARK_TEMPLATE(BM_Residual, WhitenedCurrentResidualAutoDiff);

void BM_JointScipyProblem(benchmark::State& state) {
  const Site site = MakeSite(55.75, 150.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 2e-4);
  MeasurementSet set;
  StandPassport priors;
  for (int az = 0; az < 8; ++az)
    for (int run = 0; run < 4; ++run) {
      const std::string suffix = "a" + std::to_string(az) + "r" + std::to_string(run);
      const std::vector<test::SyntheticPosition> plan = test::EightPositionPlan(45.0 * az, suffix);
      const MeasurementSet part = test::SyntheticMeasurements(
          plan, test::Table2Gyro(),
          {{"s1" + suffix, {-1.1, -0.87}}, {"s2" + suffix, {-1.05, -0.9}}}, StandPassport{}, site);
      for (MeasurementRow row : part.rows) {
        row.J_mA += Eigen::Vector2d(noise(rng), noise(rng));
        row.sigma_J_mA = Eigen::Vector2d(2e-4, 2e-4);
        set.rows.push_back(row);
        PassportEntry& e = priors.positions[row.position];
        e.sigma_rad[kAlpha] = e.sigma_rad[kBeta] = 10.0 * kArcsecToRad;
      }
    }
  JointOptions o;
  o.estimate_passport = true;
  for (auto _ : state) benchmark::DoNotOptimize(JointCalibration(set, priors, site, o));
  state.counters["rows"] = static_cast<double>(set.rows.size());
}
BENCHMARK(BM_JointScipyProblem)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dtg

BENCHMARK_MAIN();
