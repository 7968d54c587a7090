// Speed of the acquisition path: how fast the sim backend runs an eight-position plan (device
// seconds per wall second, both models), and how many 1 s sample chunks the archive commits per
// second with synchronous=FULL (each commit is an fsync: the bound on the sample rate the archive
// sustains while committing every chunk as it arrives).
#include <benchmark/benchmark.h>

#include "support/test_support.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include "hw/archive/archive.h"
#include "hw/sequencer/sequencer.h"
#include "hw/sequencer/session_setup.h"
#include "hw/sim/sim_backend.h"

namespace dtg::hw {
namespace {

TestPlan Plan() {
  // Default dwell 60 s and settle 30 s of PlannedPosition, as the original plan here had.
  return test::EightPositionTestPlan(100.0, PlannedPosition{}.dwell_s, PlannedPosition{}.settle_s);
}

SessionRecord Session() {
  SessionRecord s;
  s.name = "bench";
  s.plan_yaml = "-";
  s.plan_name = "eight";
  s.site_json = "{}";
  s.backend = "sim";
  s.backend_options_json = "{}";
  s.state = "new";
  return s;
}

std::string TempPath(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

void BM_SimEightPositionPlan(benchmark::State& state, const char* model) {
  double device_s = 0.0;
  for (auto _ : state) {
    const std::string path = TempPath("dtg_bench_sim.db");
    std::filesystem::remove(path);
    Archive archive(path, true);
    SimBackendOptions o;
    o.site = MakeSite(55.75, 0.0);
    o.model = model;
    std::unique_ptr<SimRig> rig = MakeSimRig(o, Plan());
    const std::int64_t id = CreatePlannedSession(archive, Session(), Plan(), *rig);
    Sequencer seq(*rig, archive, id);
    device_s += seq.Run().actual_s;
  }
  state.counters["device_s_per_wall_s"] =
      benchmark::Counter(device_s, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_SimEightPositionPlan, physics, "physics")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_SimEightPositionPlan, first_order, "first-order")
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ArchiveChunkCommit(benchmark::State& state) {
  const std::string path = TempPath("dtg_bench_chunks.db");
  std::filesystem::remove(path);
  Archive archive(path, true);
  const std::int64_t id = archive.CreateSession(Session(), {PositionRecord{}});
  const std::int64_t position = archive.Positions(id)[0].id;
  const std::string turn_on = archive.NewTurnOn(id, "");
  const std::int64_t m = archive.BeginMeasurement(position, turn_on);
  std::vector<CurrentSample> chunk(100);
  std::uint64_t seq = 0;
  for (auto _ : state) {
    for (CurrentSample& s : chunk) s.seq = seq++;
    archive.AppendChunk(m, chunk);
  }
  state.counters["chunks_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ArchiveChunkCommit)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace dtg::hw

BENCHMARK_MAIN();
