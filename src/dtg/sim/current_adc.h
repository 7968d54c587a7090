// The ADC of the torquer-current channels: a mid-tread quantiser with 2^bits codes over
// [-range, +range) mA, step q = 2 range / 2^bits, codes clipped at the ends (the converter
// saturates, it does not wrap). bits = 0 is an ideal channel.
#pragma once

#include <cmath>

namespace dtg::sim {

class CurrentAdc {
 public:
  CurrentAdc(int bits, double range_mA)
      : step_mA_(bits > 0 ? 2.0 * range_mA / std::ldexp(1.0, bits) : 0.0),
        max_code_(bits > 0 ? std::ldexp(1.0, bits - 1) - 1.0 : 0.0) {}

  double step_mA() const { return step_mA_; }

  // The current the converter reports for the analogue value `J_mA`.
  double Convert(double J_mA) const {
    if (step_mA_ == 0.0) return J_mA;
    const double code = std::nearbyint(J_mA / step_mA_);
    return std::fmin(std::fmax(code, -max_code_ - 1.0), max_code_) * step_mA_;
  }

  // Variance, mA^2, that quantisation adds to the mean of `samples` samples when the white noise
  // before the converter has sigma `noise_sigma_mA`. With noise of at least one step the
  // quantisation error is uniform and independent from sample to sample (Widrow's condition:
  // for Gaussian input with sigma >= q the error's mean is below 1e-8 q), so it averages down as
  // q^2 / 12 / N. With less noise the error of every sample is nearly the same unknown value in
  // [-q/2, q/2]: it does not average down, and q^2 / 12 is what an honest sigma must carry.
  double MeanVariance_mA2(double noise_sigma_mA, long samples) const {
    const double v = step_mA_ * step_mA_ / 12.0;
    return noise_sigma_mA >= step_mA_ ? v / static_cast<double>(samples) : v;
  }

  // True when the mean of dithered samples can be drawn without simulating each one.
  bool Dithered(double noise_sigma_mA) const { return noise_sigma_mA >= step_mA_; }

 private:
  double step_mA_;
  double max_code_;
};

}  // namespace dtg::sim
