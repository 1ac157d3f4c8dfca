// Statistics over seeds (docs/results-layer.md): the mean and the sample standard
// deviation (n − 1) of the finite values, the one rule of summary.json ("averaged across
// all replications", paper §III-A), the report's tables and figures and the calibration of
// L̄_p. Units are those of the values (levels dB(A), averaged arithmetically in dB).
#pragma once

#include <limits>
#include <span>

namespace noisevsl::results {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A statistic over seeds: mean and sample standard deviation (n − 1) of n finite values.
struct MeanSd {
  double mean = kNaN;  // NaN without a finite value
  double sd = kNaN;    // NaN with fewer than two finite values
  int n = 0;
};

// Mean and sample sd (n − 1) of the finite values (NaN and ±inf are skipped), summed in
// the given order.
MeanSd ComputeMeanSd(std::span<const double> values);

}  // namespace noisevsl::results
