// The one rule for "a whole multiple" of a time step, with the run loop's tolerance
// (relative 1e-9, so 1/60 h holds 60 s): config checks the time grid with it at load time
// (docs/configuration.md), the run loop counts its steps with it.
#pragma once

#include <cmath>
#include <cstdint>

namespace noisevsl {

// interval_s / step_s when it is a whole number >= 1 (within the tolerance), else 0.
inline std::int64_t WholeSteps(double interval_s, double step_s) {
  const double k = interval_s / step_s;
  const double r = std::round(k);
  if (!(r >= 1) || std::fabs(k - r) > 1e-9 * r) return 0;
  return static_cast<std::int64_t>(r);
}

}  // namespace noisevsl
