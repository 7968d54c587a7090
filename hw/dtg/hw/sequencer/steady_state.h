// Steady state of the torquer currents after the loop closes or the platform turns, detected
// from the data (issue 5): the currents are averaged in blocks of `block_s`; the signal is steady
// when, on both axes, the mean of the last W blocks differs from the mean of the W blocks before
// by less than 3 standard errors, the standard error taken from the scatter of the block means
// inside the two windows (so the test adapts to the gyro's noise level). While the loop still
// settles the scatter is dominated by the trend itself and the test fails, as it should.
// Never steady before `min_settle_s` (the plan's settle_s).
#pragma once

#include <vector>

#include "dtg/hw/gyro_electronics.h"
#include "dtg/request_checks.h"

namespace dtg::hw {

// A settle time, s: [0, 1e6], as a plan bounds it.
inline constexpr Range kSettleRange_s{0.0, 1e6};
// A block of the detector, s: (0, 1 h].
inline constexpr Range kSteadyBlockRange_s{0.0, 3600.0, true, false};
// The test's threshold, standard errors: (0, 100].
inline constexpr Range kSteadyThresholdRange_sigmas{0.0, 100.0, true, false};

struct SteadyStateOptions {
  double min_settle_s = 30.0;  // the plan's settle time, s
  double block_s = 1.0;        // block length, s
  int window_blocks = 5;       // W (kCountRange; two windows of W blocks are compared)
  double threshold_sigmas = 3.0;
  // Throws dtg::Error (bad input, request.<field>) for a field outside its range; the detector
  // calls it.
  void Validate() const;
};

class SteadyStateDetector {
 public:
  SteadyStateDetector(double sample_rate_hz, const SteadyStateOptions& options);
  void Add(const CurrentSample& sample);
  bool Steady() const;
  // Seconds of data seen.
  double Elapsed_s() const { return static_cast<double>(count_) / rate_hz_; }

 private:
  double rate_hz_;
  SteadyStateOptions options_;
  long block_size_;
  long count_ = 0;
  long in_block_ = 0;
  double sum_x_ = 0.0, sum_y_ = 0.0;
  std::vector<double> blocks_x_, blocks_y_;
};

}  // namespace dtg::hw
