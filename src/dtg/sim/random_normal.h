// Gaussian draws built on the raw 64-bit Mersenne Twister, so that a seed gives the same numbers
// on every platform and standard library (std::normal_distribution's algorithm is
// implementation-defined; std::mt19937_64's output sequence is fixed by the standard).
//
// Marsaglia's polar form of Box-Muller: two uniforms in (-1, 1) from the top 53 bits of two engine
// outputs, rejected outside the unit disc, give two independent N(0, 1) values; the second is
// kept for the next call.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace dtg::sim {

class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : engine_(seed) {}

  // One N(0, 1) draw.
  double Standard() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform01() - 1.0;
      v = 2.0 * Uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

  // N(0, sigma^2); no engine output is consumed when sigma is 0, so that switching an effect off
  // leaves the draws of the others unchanged only if it is off everywhere (documented in
  // docs/simulator.md: the draw order is part of the output).
  double Gaussian(double sigma) { return sigma == 0.0 ? 0.0 : sigma * Standard(); }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace dtg::sim
