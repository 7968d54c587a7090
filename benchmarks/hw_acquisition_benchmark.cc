// Speed of the acquisition path: how fast the sim backend runs an eight-position plan (device
// seconds per wall second, both models), and how many 1 s sample chunks the archive stores per
// second with synchronous=FULL, one chunk per transaction (each commit is an fsync) or many.
#include <benchmark/benchmark.h>

#include "support/test_support.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/sequencer/sequencer.h"
#include "dtg/hw/sequencer/session_setup.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "hw/fake_rig.h"  // tests/hw: the session record the tests use

namespace dtg::hw {
namespace {

TestPlan Plan() {
  // Default dwell 60 s and settle 30 s of PlannedPosition, as the original plan here had.
  return test::EightPositionTestPlan(100.0, PlannedPosition{}.dwell_s, PlannedPosition{}.settle_s);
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
    const std::int64_t id = CreatePlannedSession(archive, fake::TestSession("bench"), Plan(), *rig);
    Sequencer seq(*rig, archive, id);
    device_s += seq.Run().actual_s;
  }
  state.counters["device_s_per_wall_s"] = benchmark::Counter(device_s, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_SimEightPositionPlan, physics, "physics")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SimEightPositionPlan, first_order, "first-order")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Arg: chunks per transaction (1: one fsync per chunk; 60: what the sequencer commits at once
// when the device is a minute ahead).
void BM_ArchiveChunkCommit(benchmark::State& state) {
  const std::string path = TempPath("dtg_bench_chunks.db");
  std::filesystem::remove(path);
  Archive archive(path, true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("bench"), {PositionRecord{}});
  const std::int64_t position = archive.Positions(id)[0].id;
  const std::string turn_on = archive.NewTurnOn(id, "");
  const std::int64_t m = archive.BeginMeasurement(position, turn_on);
  const std::size_t per_commit = static_cast<std::size_t>(state.range(0));
  std::vector<CurrentSample> batch(100 * per_commit);
  std::uint64_t seq = 0;
  for (auto _ : state) {
    for (CurrentSample& s : batch) s.seq = seq++;
    archive.AppendChunks(m, batch, 100);
  }
  state.counters["chunks_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * per_commit), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ArchiveChunkCommit)->Arg(1)->Arg(60)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace dtg::hw

BENCHMARK_MAIN();
