// The analysis of one rate series: its Allan curve (allan_curve.h), the IEEE 952 noise terms read
// from it and the tau where it bottoms out (noise_terms.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "dtg/allan/allan_curve.h"
#include "dtg/allan/noise_terms.h"
#include "dtg/allan/rate_series.h"

namespace dtg::allan {

struct AllanSeries : SeriesInfo {
  std::size_t samples = 0;
  std::vector<AllanPoint> points;
  std::vector<NoiseTerm> terms;
  CurveBottom bottom;
  std::string Label() const { return start + "/" + position + "/" + axis; }
};

// Throws as AllanCurve does, naming the series in `source`.
AllanSeries AnalyseSeries(const RateSeries& series, const AllanOptions& options,
                          const std::string& source);

}  // namespace dtg::allan
