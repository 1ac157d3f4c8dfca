#include "noisevsl/results/stats.h"

#include <cmath>

namespace noisevsl::results {

MeanSd ComputeMeanSd(std::span<const double> values) {
  MeanSd out;
  double sum = 0;
  int n = 0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  out.n = n;
  if (n == 0) return out;
  out.mean = sum / n;
  if (n < 2) return out;
  double ss = 0;
  for (double v : values) {
    if (std::isfinite(v)) ss += (v - out.mean) * (v - out.mean);
  }
  out.sd = std::sqrt(ss / (n - 1));
  return out;
}

}  // namespace noisevsl::results
