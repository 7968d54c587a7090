// Study throughput (issue 6 target: >= 100,000 analytic trials per second per core, data
// generation included): one trial = draw the stand's truth, simulate the 8-position plan with the
// static generator (position means drawn from their exact law), solve.
//   build/benchmarks/study_benchmark
#include <benchmark/benchmark.h>

#include "dtg/study/study_runner.h"
#include "dtg/study/study_spec.h"
#include "support/test_support.h"

namespace dtg::study {
namespace {

StudySpec SpecWith(const std::string& methods) {
  test::ScratchDir dir;
  const std::string data = std::string(DTG_SOURCE_DIR) + "/data/";
  dir.Write("s.yaml", "format: dtg-study/1\nname: bench\nseed: 1\ntrials: 1000000\nplan: " + data +
                          "plans/eight-position.yaml\ngyro: " + data +
                          "gyros/table2-white.yaml\nlatitude_deg: 55.75\nmethods: [" + methods +
                          "]\nvary:\n  misalignment_deg: [2]\n");
  return ReadStudySpec(dir.File("s.yaml"));
}

void RunMethod(benchmark::State& state, const std::string& methods, bool sigmas) {
  const StudySpec spec = SpecWith(methods);
  const std::vector<PointSetup> points = PreparePoints(spec);
  long t = 0;
  for (auto _ : state) benchmark::DoNotOptimize(RunTrial(spec, points, t++, sigmas));
  state.SetItemsProcessed(state.iterations());
}

void BM_TrialAnalytic(benchmark::State& s) { RunMethod(s, "analytic-passport", false); }
void BM_TrialAnalyticWithSigmas(benchmark::State& s) { RunMethod(s, "analytic-passport", true); }
void BM_TrialIterative(benchmark::State& s) { RunMethod(s, "iterative", false); }
void BM_TrialJoint(benchmark::State& s) { RunMethod(s, "joint", true); }
void BM_TrialJointPassport(benchmark::State& s) { RunMethod(s, "joint-passport", true); }
BENCHMARK(BM_TrialAnalytic);
BENCHMARK(BM_TrialAnalyticWithSigmas);
BENCHMARK(BM_TrialIterative);
BENCHMARK(BM_TrialJoint);
BENCHMARK(BM_TrialJointPassport);

}  // namespace
}  // namespace dtg::study

BENCHMARK_MAIN();
