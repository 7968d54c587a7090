#include "dtg/allan/allan_curve.h"

#include <algorithm>
#include <cmath>

#include "dtg/allan/confidence_interval.h"
#include "dtg/allan/equivalent_dof.h"
#include "dtg/error.h"

namespace dtg::allan {

void AllanOptions::Validate() const {
  if (taus != TauSelection::kAll && taus != TauSelection::kOctave && taus != TauSelection::kDecade)
    ThrowBadField("request.taus", RequestField("taus") + " is not one of all, octave, decade",
                  {"taus", std::to_string(static_cast<int>(taus)), "all, octave, decade", "", {}});
}

std::vector<AllanPoint> AllanCurve(const std::vector<double>& y, double rate_hz,
                                   const AllanOptions& options, const std::string& what) {
  if (y.size() < kMinSamples)
    ThrowUnanswerable(
        "allan.too-short",
        what + ": " + std::to_string(y.size()) + " sample(s); the Allan deviation needs at least " +
            std::to_string(kMinSamples) + " (averaging factors 1, 2, 4 with four averages each)");
  for (double v : y)
    if (!std::isfinite(v)) ThrowBadInput("allan.not-finite", what + ": a sample is not finite");
  const std::vector<double> x = CenteredRunningSum(y);
  std::vector<AllanPoint> curve;
  for (long m : AveragingFactors(y.size(), options.taus)) {
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) / rate_hz;
    p.adev = std::sqrt(OverlappingAllanVariance(x, m));
    p.terms = OverlappingTerms(y.size(), m);
    p.noise = IdentifyNoise(x, m);
    // A sum of independent power laws only reddens with tau (the term with the smallest alpha
    // rises fastest), so no point may be bluer than the one before. Both tests err the other way
    // on few averages (lag-1 on 30-60 reads white rate as flicker phase, B1 on 4-16 as white
    // phase), and a bluer type has a far larger EDF: intervals too narrow by a factor of 2-10.
    if (!curve.empty()) p.noise.alpha = std::min(p.noise.alpha, curve.back().noise.alpha);
    p.edf = OverlappingAvarEdf(p.noise.alpha, m, y.size());
    p.ci68 = DeviationInterval(p.adev, p.edf, kOneSigmaLevel);
    p.ci95 = DeviationInterval(p.adev, p.edf, k95Level);
    curve.push_back(p);
  }
  return curve;
}

}  // namespace dtg::allan
