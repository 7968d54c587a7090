#include "dtg/allan/allan_series.h"

namespace dtg::allan {

AllanSeries AnalyseSeries(const RateSeries& s, const AllanOptions& options,
                          const std::string& source) {
  AllanSeries a;
  static_cast<SeriesInfo&>(a) = s;
  a.samples = s.y.size();
  a.points = AllanCurve(
      s.y, s.rate_hz, options,
      source + ": start '" + s.start + "', position '" + s.position + "', axis " + s.axis);
  // kMinSamples guarantees m = 1, 2, 4 under every selection, so there are always two points.
  a.terms = ReadNoiseTerms(a.points);
  a.bottom = FindBottom(a.points);
  return a;
}

}  // namespace dtg::allan
