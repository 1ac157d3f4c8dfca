// Tests of the time-varying target profile L_target(t) and its calibration.
#include "noisevsl/control/target.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "testing/fixtures.h"

namespace noisevsl::control {
namespace {

constexpr double kH = 3600.0;

TargetSpec PaperSpec() {
  TargetSpec s;
  s.periods = {{"day", 7, 89.54}, {"evening", 19, 88.10}, {"night", 23, 80.01}};
  return s;  // ΔL 1.5 dB, T_smooth 3600 s, night "night" (defaults)
}

TargetProfile Make(const TargetSpec& s, const std::vector<double>& means = {}) {
  auto r = TargetProfile::Create(s, means);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value();
}

std::string ErrorOf(const TargetSpec& s, const std::vector<double>& means = {}) {
  auto r = TargetProfile::Create(s, means);
  return r.ok() ? std::string("OK") : r.status().message();
}

TEST(TargetProfile, ValuesAtPeriodCentres) {
  TargetProfile t = Make(PaperSpec());
  EXPECT_DOUBLE_EQ(t.TargetDba(13 * kH), 89.54 - 1.5);
  EXPECT_DOUBLE_EQ(t.TargetDba(21 * kH), 88.10 - 1.5);
  EXPECT_DOUBLE_EQ(t.TargetDba(3 * kH), 80.01 - 1.5);
}

TEST(TargetProfile, ValuesAtBoundariesAndWindowEdges) {
  TargetProfile t = Make(PaperSpec());
  const double day = 88.04, eve = 86.60, night = 78.51;
  EXPECT_THAT(t.TargetDba(7 * kH), test::DbNear((night + day) / 2, 1e-12));
  EXPECT_THAT(t.TargetDba(19 * kH), test::DbNear((day + eve) / 2, 1e-12));
  EXPECT_THAT(t.TargetDba(23 * kH), test::DbNear((eve + night) / 2, 1e-12));
  // Ramp ends: b ± T_smooth hold the period targets.
  EXPECT_THAT(t.TargetDba(6 * kH), test::DbNear(night, 1e-12));
  EXPECT_THAT(t.TargetDba(8 * kH), test::DbNear(day, 1e-12));
  EXPECT_THAT(t.TargetDba(18 * kH), test::DbNear(day, 1e-12));
  EXPECT_THAT(t.TargetDba(20 * kH), test::DbNear(eve, 1e-12));
  EXPECT_THAT(t.TargetDba(22 * kH), test::DbNear(eve, 1e-12));
  EXPECT_THAT(t.TargetDba(0), test::DbNear(night, 1e-12));  // window 22:00–24:00 ends at midnight
  // Linear inside: a quarter of the way through the 07:00 ramp.
  EXPECT_THAT(t.TargetDba(6.5 * kH), test::DbNear(night + (day - night) / 4, 1e-12));
  EXPECT_THAT(t.TargetDba(23.5 * kH), test::DbNear(eve + 0.75 * (night - eve), 1e-12));
}

TEST(TargetProfile, PeriodicAndAnyClock) {
  TargetProfile t = Make(PaperSpec());
  for (double c : {0.0, 1234.5, 6.5 * kH, 23.9 * kH}) {
    EXPECT_DOUBLE_EQ(t.TargetDba(c), t.TargetDba(c + kSecondsPerDay));
    EXPECT_DOUBLE_EQ(t.TargetDba(c), t.TargetDba(c + 3 * kSecondsPerDay));
    EXPECT_THAT(t.TargetDba(c), test::DbNear(t.TargetDba(c - kSecondsPerDay), 1e-9));
  }
}

TEST(TargetProfile, PeriodIndexAndCoreNight) {
  TargetProfile t = Make(PaperSpec());
  EXPECT_EQ(t.PeriodIndex(0), 2);
  EXPECT_EQ(t.PeriodIndex(7 * kH - 1), 2);
  EXPECT_EQ(t.PeriodIndex(7 * kH), 0);
  EXPECT_EQ(t.PeriodIndex(19 * kH), 1);
  EXPECT_EQ(t.PeriodIndex(23 * kH), 2);
  EXPECT_EQ(t.PeriodIndex(31 * kH), 0);  // 07:00 on day 2
  // Defaults: core night 00:00–06:00.
  EXPECT_FALSE(t.InCoreNight(24 * kH - 1));
  EXPECT_TRUE(t.InCoreNight(0));
  EXPECT_TRUE(t.InCoreNight(24 * kH));
  EXPECT_TRUE(t.InCoreNight(6 * kH - 1));
  EXPECT_FALSE(t.InCoreNight(6 * kH));
  EXPECT_FALSE(t.InCoreNight(13 * kH));
  EXPECT_FALSE(t.InCoreNight(23.5 * kH));
}

TEST(TargetProfile, CoreNightCanBeDisabledAndZeroSmoothIsAStep) {
  TargetSpec s = PaperSpec();
  s.enforce_core_night = false;
  EXPECT_FALSE(Make(s).InCoreNight(3 * kH));
  s = PaperSpec();
  s.smooth_half_width_s = 0;
  TargetProfile t = Make(s);
  EXPECT_DOUBLE_EQ(t.TargetDba(7 * kH - 1e-6), 78.51);
  EXPECT_DOUBLE_EQ(t.TargetDba(7 * kH), 88.04);  // the new period's target at b
  EXPECT_TRUE(t.InCoreNight(23 * kH));
  EXPECT_FALSE(t.InCoreNight(7 * kH));
  EXPECT_EQ(t.max_slope_db_per_s(), 0);
}

TEST(TargetProfile, MeansFromCalibrationWhereConfigGivesNone) {
  TargetSpec s = PaperSpec();
  s.periods[1].mean_level_dba.reset();
  EXPECT_NE(ErrorOf(s).find("control.target.periods[1].mean_level_dba"), std::string::npos);
  TargetProfile t = Make(s, {0, 85.0, 0});  // entries 0 and 2 are ignored: config wins
  EXPECT_DOUBLE_EQ(t.TargetDba(21 * kH), 83.5);
  EXPECT_DOUBLE_EQ(t.TargetDba(13 * kH), 88.04);
  EXPECT_NE(ErrorOf(s, {85.0}).find("3 periods"), std::string::npos);
  EXPECT_NE(ErrorOf(s, {0, std::numeric_limits<double>::quiet_NaN(), 0}).find("mean_level_dba"),
            std::string::npos);
}

TEST(TargetProfile, ValidationErrors) {
  TargetSpec s = PaperSpec();
  s.smooth_half_width_s = 7200.5;  // evening lasts 4 h: 2·T_smooth must be <= 14400 s
  EXPECT_NE(ErrorOf(s).find("control.target.smooth_half_width_s"), std::string::npos);
  EXPECT_NE(ErrorOf(s).find("evening"), std::string::npos);
  s.smooth_half_width_s = 7200;  // windows touch: allowed
  EXPECT_EQ(ErrorOf(s), "OK");
  s.smooth_half_width_s = -1;
  EXPECT_NE(ErrorOf(s).find("smooth_half_width_s"), std::string::npos);
  s = PaperSpec();
  s.periods[2].start_h = 19;
  EXPECT_NE(ErrorOf(s).find("control.target.periods[2].start_h"), std::string::npos);
  s = PaperSpec();
  s.periods[0].start_h = 24;
  EXPECT_NE(ErrorOf(s).find("periods[0].start_h"), std::string::npos);
  s = PaperSpec();
  s.night_period = "nacht";
  EXPECT_NE(ErrorOf(s).find("control.target.night_period"), std::string::npos);
  s.enforce_core_night = false;
  EXPECT_EQ(ErrorOf(s), "OK");
  s.periods.clear();
  EXPECT_NE(ErrorOf(s).find("control.target.periods"), std::string::npos);
}

TEST(TargetProfile, TouchingWindowsStayContinuous) {
  TargetSpec s = PaperSpec();
  s.smooth_half_width_s = 7200;  // evening is all ramp: 17–21 up/down, 21–01 ...
  TargetProfile t = Make(s);
  EXPECT_THAT(t.TargetDba(21 * kH),
              test::DbNear(86.60, 1e-12));  // where the two evening ramps meet
  const double slope = t.max_slope_db_per_s();
  for (double c = 0; c < kSecondsPerDay; c += 10) {
    EXPECT_LE(std::abs(t.TargetDba(c + 10) - t.TargetDba(c)), slope * 10 + 1e-9) << c;
  }
  EXPECT_FALSE(t.InCoreNight(23 * kH + 7199));
  EXPECT_TRUE(t.InCoreNight(1 * kH));
  EXPECT_FALSE(t.InCoreNight(5 * kH));
}

// Random period tables: the profile is continuous with the advertised slope bound,
// periodic, and equals each period's target away from boundaries.
RC_GTEST_PROP(TargetProfileProp, ContinuousPeriodicPiecewiseLinear, ()) {
  const int n = *rc::gen::inRange(1, 6);
  auto starts = *rc::gen::unique<std::vector<int>>(n, rc::gen::inRange(0, 24));
  std::sort(starts.begin(), starts.end());
  TargetSpec s;
  for (int p = 0; p < n; ++p) {
    std::string name = "p";
    name += std::to_string(p);
    s.periods.push_back(
        {name, static_cast<double>(starts[p]), 60.0 + *rc::gen::inRange(0, 400) / 10.0});
  }
  s.night_period = "p0";
  int shortest_h = 24;
  for (int p = 0; p < n; ++p) {
    const int len =
        n == 1 ? 24 : (p + 1 < n ? starts[p + 1] - starts[p] : starts[0] + 24 - starts[p]);
    shortest_h = std::min(shortest_h, len);
  }
  s.smooth_half_width_s = *rc::gen::inRange(1, shortest_h * 1800 + 1);
  auto r = TargetProfile::Create(s, {});
  RC_ASSERT(r.ok());
  const TargetProfile& t = r.value();
  const double slope = t.max_slope_db_per_s();
  const double eps = *rc::gen::inRange(1, 600) / 10.0;
  for (int i = 0; i < 200; ++i) {
    const double c = *rc::gen::inRange(0, 86400 * 4) / 4.0;
    RC_ASSERT(std::abs(t.TargetDba(c + eps) - t.TargetDba(c)) <= slope * eps + 1e-9);
    RC_ASSERT(std::abs(t.TargetDba(c + kSecondsPerDay) - t.TargetDba(c)) <= 1e-9);
  }
  for (int p = 0; p < n; ++p) {
    // Just after each ramp ends the period's own target holds.
    const double c = t.period_start_s(p) + s.smooth_half_width_s;
    RC_ASSERT(std::abs(t.TargetDba(c) - t.period_target_dba(p)) <= 1e-9);
  }
}

TEST(CalibratePeriodMeans, ArithmeticAndEnergetic) {
  TargetSpec s = PaperSpec();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> clock = {8 * kH, 9 * kH, 10 * kH, 20 * kH, 2 * kH, 30 * kH, 3 * kH};
  std::vector<double> level = {80, 90, -inf, 70, 60, 100, 60};  // 30 h = 06:00 day 2: night
  auto a = CalibratePeriodMeans(s, clock, level);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_DOUBLE_EQ((*a)[0], 85);
  EXPECT_DOUBLE_EQ((*a)[1], 70);
  EXPECT_THAT((*a)[2], test::DbNear((60 + 100 + 60) / 3.0, 1e-12));
  auto e = CalibratePeriodMeans(s, clock, level, MeanKind::kEnergetic);
  ASSERT_TRUE(e.ok());
  EXPECT_THAT((*e)[0], test::DbNear(10 * std::log10((1e8 + 1e9) / 2), 1e-9));
  EXPECT_GT((*e)[2], (*a)[2]);  // energetic mean >= arithmetic mean of dB values
}

TEST(CalibratePeriodMeans, Errors) {
  TargetSpec s = PaperSpec();
  std::vector<double> clock = {8 * kH, 20 * kH};
  std::vector<double> level = {80, 70};
  auto r = CalibratePeriodMeans(s, clock, level);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("\"night\""), std::string::npos);
  clock.push_back(2 * kH);
  EXPECT_FALSE(CalibratePeriodMeans(s, clock, level).ok());  // size mismatch
  level.push_back(std::numeric_limits<double>::quiet_NaN());
  r = CalibratePeriodMeans(s, clock, level);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("sample 2"), std::string::npos);
  level.back() = 75;
  EXPECT_TRUE(CalibratePeriodMeans(s, clock, level).ok());
}

}  // namespace
namespace {

TargetSpec Periods(std::vector<std::pair<std::string, double>> starts) {
  TargetSpec spec;
  for (const auto& [name, h] : starts) {
    PeriodSpec p;
    p.name = name;
    p.start_h = h;
    spec.periods.push_back(p);
  }
  return spec;
}

// The period rule at its edges (common/clock.h DailyIntervalAt through control::PeriodIndex).
TEST(PeriodIndex, BoundariesAndMidnight) {
  const auto spec = Periods({{"day", 7}, {"evening", 19}, {"night", 23}});
  EXPECT_EQ(PeriodIndex(spec, 7 * 3600.0), 0);         // a period starts at its start
  EXPECT_EQ(PeriodIndex(spec, 7 * 3600.0 - 1e-6), 2);  // just before: night
  EXPECT_EQ(PeriodIndex(spec, 19 * 3600.0 - 1), 0);
  EXPECT_EQ(PeriodIndex(spec, 19 * 3600.0), 1);
  EXPECT_EQ(PeriodIndex(spec, 23 * 3600.0), 2);
  EXPECT_EQ(PeriodIndex(spec, 0.0), 2);  // night wraps midnight
  EXPECT_EQ(PeriodIndex(spec, 3 * 3600.0), 2);
  EXPECT_EQ(PeriodIndex(spec, 31 * 3600.0), 0);  // 07:00 on day 2
  EXPECT_EQ(PeriodIndex(spec, 24 * 3600.0 + 23 * 3600.0 + 1), 2);
  EXPECT_EQ(PeriodIndex(spec, -1.0), 2);  // 23:59:59 of the day before
  EXPECT_EQ(PeriodIndex(spec, NAN), 2);   // counts as midnight
  const auto from_midnight = Periods({{"a", 0}, {"b", 12}});
  EXPECT_EQ(PeriodIndex(from_midnight, 0.0), 0);
  EXPECT_EQ(PeriodIndex(from_midnight, -1e-12), 0);  // rounds to 24:00 = 00:00
  EXPECT_EQ(PeriodIndex(from_midnight, -1.0), 1);
  EXPECT_EQ(PeriodIndex(from_midnight, 86400.0), 0);
}

}  // namespace

}  // namespace noisevsl::control
