// Counter-based seeding: the random stream of a trial is a pure function of (study seed, trial
// index), so results are bit-identical for any thread count and any shard split.
// SplitMix64 (Steele, Lea, Flood 2014) is a bijective 64-bit mixer with full avalanche; two
// rounds over the pair decorrelate neighbouring trials.
#pragma once

#include <cstdint>

namespace dtg::study {

inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

inline std::uint64_t TrialSeed(std::uint64_t study_seed, std::uint64_t trial_index) {
  return SplitMix64(SplitMix64(study_seed) ^ SplitMix64(trial_index + 0x632BE59BD9B4E019ull));
}

}  // namespace dtg::study
