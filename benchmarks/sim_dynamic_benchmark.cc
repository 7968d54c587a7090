// Dynamic model speed (issue 4 target: a full 8-position session at 1 kHz, 60 s dwell per
// position plus transitions, spin-ups and settling, at >= 1000x real time on one core).
// Counter realtime_factor = simulated seconds / wall seconds. Run:
//   build/benchmarks/sim_dynamic_benchmark
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "sim/dynamic_session.h"  // tests/sim: the seed's procedure on the dynamic model

namespace {

std::string SourceDir() {
  const std::string here = __FILE__;
  return here.substr(0, here.rfind("/benchmarks/"));
}

void BM_DynamicEightPositionSession(benchmark::State& state) {
  const dtg::TestPlan plan = dtg::ReadTestPlanYaml(SourceDir() + "/data/plans/eight-position.yaml");
  dtg::sim::physics::GyroOnStandConfig config;
  config.gyro = dtg::sim::ReadGyroDescriptionYaml(SourceDir() + "/data/gyros/table2.yaml");
  config.site = dtg::MakeSite(55.75, 150);
  config.constants.loop_rate_hz = 1000.0;
  double simulated_s = 0;
  for (auto _ : state) {
    dtg::sim::physics::GyroOnStand gyro(config);
    const dtg::sim::test::DynamicSession s = dtg::sim::test::RunDynamicSession(plan, gyro);
    simulated_s += s.simulated_s;
    benchmark::DoNotOptimize(s.set.rows.data());
  }
  state.counters["simulated_s_per_session"] = simulated_s / static_cast<double>(state.iterations());
  // kIsRate divides by the wall time: simulated seconds per wall second.
  state.counters["realtime_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DynamicEightPositionSession)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
