// Which assessment period a clock time falls in (paper §III-C; docs/controller.md): the
// periods of control.target.periods start at start_h (local hour, ascending) and each runs
// to the next start, the last one across midnight to the first. clock_s is seconds since
// local midnight of day 1 and wraps every 24 h.
#pragma once

#include <cstddef>

#include "noisevsl/control/params.h"

namespace noisevsl::results {

// Index into spec.periods of the period containing clock_s (mod 24 h): the last period
// whose start is at or before the time of day; before the first start, the last period.
// A non-finite clock counts as midnight. spec.periods must not be empty.
std::size_t PeriodAtClock(const control::TargetSpec& spec, double clock_s);

}  // namespace noisevsl::results
