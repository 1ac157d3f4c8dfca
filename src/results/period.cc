#include "noisevsl/results/period.h"

#include <cmath>

namespace noisevsl::results {

std::size_t PeriodAtClock(const control::TargetSpec& spec, double clock_s) {
  constexpr double kDayS = 24 * 3600.0;
  double t = std::isfinite(clock_s) ? std::fmod(clock_s, kDayS) : 0.0;
  if (t < 0) t += kDayS;
  if (t >= kDayS) t = 0.0;                     // fmod of tiny negatives can round up to 86400
  std::size_t best = spec.periods.size() - 1;  // before the first start: the last period
  for (std::size_t p = 0; p < spec.periods.size(); ++p) {
    if (spec.periods[p].start_h * 3600.0 <= t) best = p;
  }
  return best;
}

}  // namespace noisevsl::results
