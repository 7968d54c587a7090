// Raw samples -> the rate series the Allan analysis reads: one per (start, position, axis), in mA
// as measured, or in deg/h through the scale-factor matrix K of a calibration (seed eq. 2: the
// rate the torquer currents command is K J, so axis x is Kx Jx + Kxy Jy; the offsets w0 + Wn n
// are constant during a visit and drop out of every Allan variance).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dtg/samples_csv.h"

namespace dtg::allan {

// What a series is: of which visit (its start and position label: all a raw-samples file says of
// the visit), which axis, in which unit, at which rate. The series and its analysis (AllanSeries)
// share it rather than copy it field by field.
struct SeriesInfo {
  std::string start, position, axis;  // axis "x" or "y"
  std::string unit;                   // "mA" or "deg/h"
  double rate_hz = 0.0;               // from the block's first and last sample times
};

struct RateSeries : SeriesInfo {
  std::vector<double> y;
};

// The largest departure of one sample interval from the block's median interval that is still
// "evenly spaced" (timing jitter); a larger one is a gap or a repeat the analysis cannot bridge.
constexpr double kMaxIntervalDeviation = 0.1;

// Two series per block (x then y). Throws dtg::Error (bad input): `allan.uneven` naming the
// sample (file:line when the block has lines, else its index in `source`) where an interval
// departs from the median by more than kMaxIntervalDeviation (the rate is then (n - 1) over the
// block's duration); `allan.too-short` (unanswerable)
// for a block of fewer than 2 samples (no rate).
std::vector<RateSeries> RateSeriesOf(const std::vector<SampleBlock>& blocks,
                                     const std::optional<Eigen::Matrix2d>& K_deg_h_mA,
                                     const std::string& source);

}  // namespace dtg::allan
