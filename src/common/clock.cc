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

}  // namespace noisevsl
