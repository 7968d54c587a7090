// Static generator speed (issue 4 target: >= 100,000 positions per second on one core).
// items_per_second = simulated positions per second. Run:
//   build/benchmarks/sim_static_benchmark
#include <benchmark/benchmark.h>

#include <string>

#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/site.h"

namespace {

// The checkout, from this file's path (benchmarks/ has no source-dir definition of its own).
std::string SourceDir() {
  const std::string here = __FILE__;
  return here.substr(0, here.rfind("/benchmarks/"));
}

using dtg::sim::StaticSimulationOptions;

void Simulate(benchmark::State& state, StaticSimulationOptions::Level level) {
  const dtg::TestPlan plan = dtg::ReadTestPlanYaml(SourceDir() + "/data/plans/eight-position.yaml");
  const dtg::sim::GyroDescription gyro =
      dtg::sim::ReadGyroDescriptionYaml(SourceDir() + "/data/gyros/table2.yaml");
  const dtg::Site site = dtg::MakeSite(55.75, 150);
  StaticSimulationOptions options;
  options.level = level;
  dtg::sim::NormalSource rng(1);
  for (auto _ : state) {
    dtg::sim::StaticSimulation s = dtg::sim::SimulateStatic(plan, gyro, {}, site, rng, options);
    benchmark::DoNotOptimize(s.measurements.rows.data());
  }
  state.SetItemsProcessed(state.iterations() * plan.PositionCount());
}

// Each mean drawn from its exact distribution: the fast path for studies.
void BM_StaticMeans(benchmark::State& state) {
  Simulate(state, StaticSimulationOptions::Level::kMeans);
}
// Every sample of 60 s at 100 Hz simulated: what `dtgcal simulate` does by default.
void BM_StaticSamples(benchmark::State& state) {
  Simulate(state, StaticSimulationOptions::Level::kSamples);
}

BENCHMARK(BM_StaticMeans);
BENCHMARK(BM_StaticSamples);

}  // namespace

BENCHMARK_MAIN();
