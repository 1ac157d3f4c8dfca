// The one rule for "which daily interval is this clock time in": clock times are seconds
// since local midnight of day 0 (any day, any sign); a day is split into intervals by
// ascending start hours in [0, 24) that repeat every day, the last one running past
// midnight to the first. Used by the control periods (paper §III-C), the result periods,
// the schedules of the comparators, the demand's hourly periods and the noise indicators'
// day/evening/night (Directive 2002/49/EC Annex I).
#pragma once

#include <cstddef>
#include <span>

namespace noisevsl {

inline constexpr double kSecondsPerDay = 86400.0;

// clock_s mod one day, in [0, 86400); a non-finite clock is midnight.
double SecondOfDay(double clock_s);

// The index of the interval containing clock_s: the last start at or before its time of day
// (within 1e-6 s: clock times on the step grid), before the first start the last interval.
// start_h ascending in [0, 24); empty: 0.
std::size_t DailyIntervalAt(std::span<const double> start_h, double clock_s);

// DailyIntervalAt at the start of a whole clock hour (0..23).
inline std::size_t DailyIntervalOfHour(std::span<const double> start_h, int hour) {
  return DailyIntervalAt(start_h, hour * 3600.0);
}

}  // namespace noisevsl
