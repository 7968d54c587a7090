// Speed of the noise analysis (issue 13 target: 1e6 samples in under 0.05 s in process). One
// series of white noise; the whole analysis of `dtgcal allan` for it: the overlapping Allan
// deviation at every octave tau, the noise identification, the EDF and both intervals at each, the
// IEEE 952 terms. items_per_second = samples per second. Run:
//   build/benchmarks/allan_benchmark
#include <benchmark/benchmark.h>

#include "dtg/allan/allan_series.h"
#include "dtg/sim/random_normal.h"

namespace {

dtg::allan::RateSeries WhiteSeries(std::size_t n) {
  dtg::sim::NormalSource rng(1);
  dtg::allan::RateSeries s;
  static_cast<dtg::allan::SeriesInfo&>(s) = {"s1", "1A", "x", "mA", 100.0};
  s.y.resize(n);
  for (double& v : s.y) v = 12.0 + rng.Gaussian(0.01);
  return s;
}

void BM_AllanSeries(benchmark::State& state, dtg::allan::TauSelection taus) {
  const dtg::allan::RateSeries s = WhiteSeries(static_cast<std::size_t>(state.range(0)));
  dtg::allan::AllanOptions options;
  options.taus = taus;
  for (auto _ : state) {
    dtg::allan::AllanSeries a = dtg::allan::AnalyseSeries(s, options, "benchmark");
    benchmark::DoNotOptimize(a.points.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_AllanOctave(benchmark::State& state) {
  BM_AllanSeries(state, dtg::allan::TauSelection::kOctave);
}
void BM_AllanDecade(benchmark::State& state) {
  BM_AllanSeries(state, dtg::allan::TauSelection::kDecade);
}

}  // namespace

BENCHMARK(BM_AllanOctave)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AllanDecade)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
