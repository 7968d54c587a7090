// Standard uncertainty of the mean of a correlated series by non-overlapping batch means
// (e.g. Law & Kelton, "Simulation Modeling and Analysis", sec. 9.5.3): split the N samples into
// B batches of equal length m, take the batch means y_b, then
//   mean  = the mean of all N samples
//   sigma = sqrt( sum_b (y_b - mean)^2 / (B (B - 1)) ).
// When the batch length is long against the noise's correlation time (the loop's time constants
// are ~0.1 s; a 60 s dwell split 16 ways gives 3.75 s batches) the batch means are nearly
// independent and sigma is honest for coloured noise, where sd/sqrt(N) would be far too small.
#pragma once

#include <vector>

namespace dtg::hw {

struct BatchMeanResult {
  double mean = 0.0;
  double sigma = 0.0;  // standard uncertainty of `mean`, same unit
  int batches = 0;
  long used = 0;  // samples in the batches (B m): up to B - 1 trailing ones only enter the mean
};

// `batches` >= 2; throws dtg::Error (unanswerable) with fewer than 2 samples per batch.
BatchMeanResult BatchMean(const std::vector<double>& x, int batches = 16);

}  // namespace dtg::hw
