// The one rule for "which daily interval is this clock time in": clock times are seconds
// since local midnight of day 0 (any day, any sign); a day is split into intervals by start
// hours in [0, 24) that repeat every day, the last one running past midnight to the first.
// Used by the control and result periods (paper §III-C), the comparators' schedules, the
// demand's hours and D/E/N periods, and the noise indicators' day/evening/night
// (Directive 2002/49/EC Annex I).
#pragma once

#include <cstddef>
#include <span>

namespace noisevsl {

inline constexpr double kSecondsPerDay = 86400.0;
// Clock times on the step grid may sit a rounding error below a start (ulp(86400 s) ≈
// 1.5e-11 s); the tolerance is far above that and far below any step.
inline constexpr double kClockToleranceS = 1e-7;

// clock_s mod one day, in [0, 86400); a non-finite clock is midnight.
double SecondOfDay(double clock_s);

// The index of the interval containing clock_s: the start most recently passed at its time
// of day, cyclically (within kClockToleranceS); with ascending starts, the last start at or
// before the time and, before the first start, the last interval. n intervals, start_h_of(i)
// the start hour of interval i (distinct, in [0, 24), in any order); n == 0: 0.
template <class StartHourOf>
std::size_t DailyIntervalAt(std::size_t n, StartHourOf start_h_of, double clock_s) {
  const double t = SecondOfDay(clock_s) + kClockToleranceS;
  std::size_t best = 0;
  double best_elapsed_s = kSecondsPerDay + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double elapsed_s = SecondOfDay(t - static_cast<double>(start_h_of(i)) * 3600.0);
    if (elapsed_s < best_elapsed_s) {
      best = i;
      best_elapsed_s = elapsed_s;
    }
  }
  return best;
}

inline std::size_t DailyIntervalAt(std::span<const double> start_h, double clock_s) {
  return DailyIntervalAt(
      start_h.size(), [&](std::size_t i) { return start_h[i]; }, clock_s);
}

// The interval of a whole clock hour (0..23), taken at the start of the hour.
inline std::size_t DailyIntervalOfHour(std::span<const double> start_h, int hour) {
  return DailyIntervalAt(start_h, hour * 3600.0);
}

}  // namespace noisevsl
