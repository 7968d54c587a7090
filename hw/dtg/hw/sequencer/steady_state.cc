#include "dtg/hw/sequencer/steady_state.h"

#include <algorithm>
#include <cmath>

namespace dtg::hw {

void SteadyStateOptions::Validate() const {
  CheckInRange("request.min_settle_s", "min_settle_s", min_settle_s, kSettleRange_s, "s");
  CheckInRange("request.block_s", "block_s", block_s, kSteadyBlockRange_s, "s");
  CheckInRange("request.window_blocks", "window_blocks", window_blocks, kCountRange, "");
  CheckInRange("request.threshold_sigmas", "threshold_sigmas", threshold_sigmas,
               kSteadyThresholdRange_sigmas, "sigma");
}

SteadyStateDetector::SteadyStateDetector(double sample_rate_hz, const SteadyStateOptions& options)
    : rate_hz_(sample_rate_hz),
      options_((options.Validate(), options)),
      block_size_(std::max(1L, std::lround(options.block_s * sample_rate_hz))) {}

void SteadyStateDetector::Add(const CurrentSample& s) {
  ++count_;
  sum_x_ += s.Jx_mA;
  sum_y_ += s.Jy_mA;
  if (++in_block_ == block_size_) {
    blocks_x_.push_back(sum_x_ / static_cast<double>(block_size_));
    blocks_y_.push_back(sum_y_ / static_cast<double>(block_size_));
    sum_x_ = sum_y_ = 0.0;
    in_block_ = 0;
  }
}

namespace {
bool WindowsAgree(const std::vector<double>& b, int w, double k) {
  const std::size_t n = b.size();
  double mean_a = 0.0, mean_b = 0.0;
  for (int i = 0; i < w; ++i) {
    mean_a += b[n - 1 - i];
    mean_b += b[n - 1 - w - i];
  }
  mean_a /= w;
  mean_b /= w;
  double ss = 0.0;
  for (int i = 0; i < w; ++i) {
    ss += (b[n - 1 - i] - mean_a) * (b[n - 1 - i] - mean_a);
    ss += (b[n - 1 - w - i] - mean_b) * (b[n - 1 - w - i] - mean_b);
  }
  const double sd = std::sqrt(ss / (2.0 * (w - 1)));  // pooled within-window sd of block means
  // The floor keeps a noise-free signal (a test's ideal gyro) from needing exact equality.
  return std::abs(mean_a - mean_b) <= k * sd * std::sqrt(2.0 / w) + 1e-9;
}
}  // namespace

bool SteadyStateDetector::Steady() const {
  const int w = options_.window_blocks;
  if (Elapsed_s() < options_.min_settle_s) return false;
  if (static_cast<int>(blocks_x_.size()) < 2 * w) return false;
  return WindowsAgree(blocks_x_, w, options_.threshold_sigmas) &&
         WindowsAgree(blocks_y_, w, options_.threshold_sigmas);
}

}  // namespace dtg::hw
