// The Allan deviation curve of one rate series: at each averaging factor m of the selection
// (allan_variance.h), the overlapping deviation, the noise type identified there
// (noise_identification.h), its equivalent degrees of freedom (equivalent_dof.h) and the 68.3 %
// and 95 % chi-square intervals (confidence_interval.h). The type at each tau is limited to no
// bluer than the previous tau's: a sum of independent power laws can only redden with tau, and
// the tests on few averages often mistake white rate for flicker or white phase, whose EDF is
// several times larger (docs/allan.md, section 3).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dtg/allan/allan_variance.h"
#include "dtg/allan/noise_identification.h"

namespace dtg::allan {

// Fewest samples analysed: m = 1, 2, 4 with at least four averages at m = 4.
constexpr std::size_t kMinSamples = 16;

struct AllanOptions {
  TauSelection taus = TauSelection::kOctave;
  // Throws dtg::Error (bad input, request.taus) for a value outside the enumeration.
  void Validate() const;
};

struct AllanPoint {
  long m = 0;                            // averaging factor
  double tau_s = 0.0;                    // m / rate
  double adev = 0.0;                     // overlapping Allan deviation, the series' unit
  long terms = 0;                        // second differences averaged (N - 2m + 1)
  double edf = 0.0;                      // equivalent degrees of freedom for the identified noise
  std::array<double, 2> ci68{}, ci95{};  // [lo, hi] of the deviation
  NoiseIdentification noise;
};

// The curve of `y` sampled at `rate_hz`. Throws dtg::Error (unanswerable, `allan.too-short`)
// naming `what` when y has fewer than kMinSamples samples, (bad input, `allan.not-finite`) when a
// sample is not finite.
std::vector<AllanPoint> AllanCurve(const std::vector<double>& y, double rate_hz,
                                   const AllanOptions& options, const std::string& what);

}  // namespace dtg::allan
