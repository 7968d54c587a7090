// Runs the trials of a study: each trial draws its truth (stand misalignment, passport error,
// noise) from its own counter-based stream (trial_seed.h), simulates the plan with the static
// generator (sim/static_simulator.h) and solves the same data with every method of the study.
// Trials are independent, so they run in parallel (oneTBB) and any shard split gives the same
// rows.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dtg/parameters.h"
#include "dtg/request_checks.h"
#include "dtg/site.h"
#include "dtg/study/study_spec.h"

namespace dtg::study {

// The gyro parameters a study scores: the seed's, the first kSeedParameterCount entries of the
// parameter table (dtg/parameters.h), whose order every scored array below follows.
inline constexpr std::array<const char*, kSeedParameterCount> kScoredParameters = [] {
  std::array<const char*, kSeedParameterCount> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = kGyroParameterTable[i].name;
  return names;
}();
using ScoredValues = std::array<double, kSeedParameterCount>;

struct MethodOutcome {
  std::string status = "ok";   // ok, diverged, singular, unobservable, failed
  int iterations = 0;          // iterative only
  double spectral_radius = 0;  // iterative only
  ScoredValues error{};        // estimate - truth, parameter's unit
  std::array<std::optional<double>, kSeedParameterCount> sigma{};  // reported 1-sigma
};

struct TrialRow {
  long trial = 0;
  int point = 0;
  std::vector<MethodOutcome> methods;  // in StudySpec::methods order
};

// Worker threads of a study: 0 (every core) to 1024.
inline constexpr Range kStudyThreadsRange{0.0, 1024.0};

struct RunOptions {
  long first_trial = 0;  // [first, last) of the global trial index; >= 0
  long last_trial = -1;  // -1: all; else >= first_trial
  int threads = 0;       // 0: all cores; kStudyThreadsRange
  bool sigmas = true;    // propagate sigmas for the seed's methods (joint always has them)
  // Called from worker threads with the number of trials finished so far.
  std::function<void(long done)> progress;
  // Throws dtg::Error (bad input: request.threads; study.range for the trial range).
  void Validate() const;
};

// The global trial range of shard k of n (1-based k): contiguous blocks.
std::pair<long, long> ShardRange(long total, int k, int n);

std::vector<TrialRow> RunTrials(const StudySpec& spec, const RunOptions& options);

// What every trial of one grid point shares: its gyro, plan and sites, made once.
struct PointSetup {
  sim::GyroDescription gyro;
  TestPlan plan;  // with the grid's dwell, repeats and true base azimuth
  double azimuth_error_deg = 0.0;
  double misalignment_rad = 0.0;
  double passport_sigma_rad = 0.0;
  Site site_true, site_told;
};
std::vector<PointSetup> PreparePoints(const StudySpec& spec);

// One trial (at point `points[trial / trials_per_point]`), exposed for tests and benchmarks.
TrialRow RunTrial(const StudySpec& spec, const std::vector<PointSetup>& points, long trial,
                  bool sigmas);

}  // namespace dtg::study
