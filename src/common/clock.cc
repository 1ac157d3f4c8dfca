// Clock times of day (common/clock.h).
#include "noisevsl/common/clock.h"

#include <cmath>

namespace noisevsl {

double SecondOfDay(double clock_s) {
  if (!std::isfinite(clock_s)) return 0.0;
  double t = std::fmod(clock_s, kSecondsPerDay);
  if (t < 0) t += kSecondsPerDay;
  if (t >= kSecondsPerDay) t = 0.0;  // fmod of tiny negatives can round up to 86400
  return t;
}

std::size_t DailyIntervalAt(std::span<const double> start_h, double clock_s) {
  if (start_h.empty()) return 0;
  constexpr double kToleranceS = 1e-6;
  const double t = SecondOfDay(clock_s);
  std::size_t in_force = start_h.size() - 1;  // before the first start: the last interval
  for (std::size_t i = 0; i < start_h.size(); ++i) {
    if (start_h[i] * 3600.0 <= t + kToleranceS) in_force = i;
  }
  return in_force;
}

}  // namespace noisevsl
