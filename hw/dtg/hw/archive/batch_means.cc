#include "dtg/hw/archive/batch_means.h"

#include <cmath>
#include <string>

#include "dtg/error.h"

namespace dtg::hw {

BatchMeanResult BatchMean(const std::vector<double>& x, int batches) {
  if (batches < 2 || x.size() < 2 * static_cast<std::size_t>(batches))
    ThrowUnanswerable("export.too-few-samples", std::to_string(x.size()) + " samples cannot give " +
                                                    std::to_string(batches) +
                                                    " batch means of at least 2 samples");
  const std::size_t m = x.size() / static_cast<std::size_t>(batches);
  BatchMeanResult r;
  r.batches = batches;
  r.used = static_cast<long>(m * batches);
  std::vector<double> y(batches, 0.0);
  double total = 0.0;
  for (int b = 0; b < batches; ++b) {
    for (std::size_t i = 0; i < m; ++i) y[b] += x[b * m + i];
    total += y[b];
    y[b] /= static_cast<double>(m);
  }
  const double batched_mean = total / static_cast<double>(r.used);
  double ss = 0.0;
  for (double v : y) ss += (v - batched_mean) * (v - batched_mean);
  double all = 0.0;
  for (double v : x) all += v;
  r.mean = all / static_cast<double>(x.size());
  r.sigma = std::sqrt(ss / (static_cast<double>(batches) * (batches - 1)));
  return r;
}

}  // namespace dtg::hw
