// common/clock.h: the one rule for which daily interval a clock time is in.
#include "noisevsl/common/clock.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace noisevsl {
namespace {

TEST(Clock, SecondOfDayWrapsBothWays) {
  EXPECT_EQ(SecondOfDay(0), 0);
  EXPECT_EQ(SecondOfDay(86400), 0);
  EXPECT_EQ(SecondOfDay(90000), 3600);
  EXPECT_EQ(SecondOfDay(-3600), 82800);
  EXPECT_EQ(SecondOfDay(-1e-20), 0);  // fmod of a tiny negative rounds up to 86400
  EXPECT_EQ(SecondOfDay(std::numeric_limits<double>::quiet_NaN()), 0);
}

TEST(Clock, PeriodsOfTheDayWithTheNightAcrossMidnight) {
  const std::array<double, 3> den = {7, 19, 23};
  EXPECT_EQ(DailyIntervalAt(den, 7 * 3600.0), 0u);
  EXPECT_EQ(DailyIntervalAt(den, 7 * 3600.0 - 1e-6), 2u);  // before the start: still night
  EXPECT_EQ(DailyIntervalAt(den, 7 * 3600.0 - 1e-9), 0u);  // a rounding error below: day
  EXPECT_EQ(DailyIntervalAt(den, 19 * 3600.0), 1u);
  EXPECT_EQ(DailyIntervalAt(den, 23.5 * 3600.0), 2u);
  EXPECT_EQ(DailyIntervalAt(den, 3 * 3600.0), 2u);
  EXPECT_EQ(DailyIntervalAt(den, 86400.0 + 8 * 3600.0), 0u);  // the next day
  EXPECT_EQ(DailyIntervalOfHour(den, 22), 1u);
  EXPECT_EQ(DailyIntervalOfHour(den, 6), 2u);
}

TEST(Clock, StartsInAnyOrder) {
  const std::array<double, 3> den = {14, 2, 6};  // D 14–02, E 02–06, N 06–14
  EXPECT_EQ(DailyIntervalOfHour(den, 15), 0u);
  EXPECT_EQ(DailyIntervalOfHour(den, 1), 0u);
  EXPECT_EQ(DailyIntervalOfHour(den, 2), 1u);
  EXPECT_EQ(DailyIntervalOfHour(den, 13), 2u);
  const std::array<double, 1> one = {5};
  EXPECT_EQ(DailyIntervalAt(one, 0), 0u);
  EXPECT_EQ(DailyIntervalAt(std::span<const double>(), 100), 0u);
}

// With ascending starts it is the rule every layer wrote before: the last start at or before
// the time of day, before the first start the last interval.
RC_GTEST_PROP(Clock, AscendingStartsAreTheLastStartAtOrBefore, ()) {
  const auto n = *rc::gen::inRange<std::size_t>(1, 6);
  std::vector<double> starts;
  double h = *rc::gen::inRange(0, 4);
  for (std::size_t i = 0; i < n && h < 24; ++i) {
    starts.push_back(h);
    h += *rc::gen::inRange(1, 6) * 0.5;
  }
  const double clock_s = *rc::gen::inRange(-172800, 259200) * 0.5;
  double t = std::fmod(clock_s, 86400.0);
  if (t < 0) t += 86400.0;
  std::size_t want = starts.size() - 1;
  for (std::size_t i = 0; i < starts.size(); ++i)
    if (starts[i] * 3600.0 <= t) want = i;
  RC_ASSERT(DailyIntervalAt(starts, clock_s) == want);
}

}  // namespace
}  // namespace noisevsl
