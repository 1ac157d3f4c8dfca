#include "noisevsl/results/period.h"

#include "noisevsl/control/target.h"

namespace noisevsl::results {

std::size_t PeriodAtClock(const control::TargetSpec& spec, double clock_s) {
  return static_cast<std::size_t>(control::PeriodIndex(spec, clock_s));
}

}  // namespace noisevsl::results
