#include "noisevsl/traffic/stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace noisevsl::traffic {
namespace {

const std::array<LimitGroup, acoustics::kCategories> kGroups = {
    LimitGroup::kPassenger, LimitGroup::kHgv, LimitGroup::kHgv, LimitGroup::kPassenger,
    LimitGroup::kPassenger};

VehicleSample V(int h, acoustics::Category c, double v, double a) {
  VehicleSample s;
  s.handle = h;
  s.category = c;
  s.speed_mps = v;
  s.accel_mps2 = a;
  return s;
}

// A scripted speed trace: v = 30, 29, 28, 29, 30, 30 with a = 0, −1, −1, +1, +1, +0.05.
// mean 88/3, population variance 10/18 (sd 0.745356 m/s);
// max deceleration 1; signs (|a| >= 0.1): −, −, +, + → 1 reversal (0 and 0.05 ignored).
TEST(StabilityTest, ScriptedTrace) {
  StabilityTracker t(kGroups);
  const double v[] = {30, 29, 28, 29, 30, 30};
  const double a[] = {0, -1, -1, 1, 1, 0.05};
  for (int i = 0; i < 6; ++i) {
    t.Observe(100 + i, std::vector<VehicleSample>{V(7, acoustics::Category::k1, v[i], a[i])});
    EXPECT_EQ(t.DropStale(), 0);
  }
  EXPECT_DOUBLE_EQ(t.EntryTime(7), 100);
  ASSERT_TRUE(t.Finish(7, true));
  ASSERT_EQ(t.records().size(), 1u);
  const VehicleStability& r = t.records()[0];
  double mean = 0;
  for (double x : v) mean += x / 6;
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean) / 6;
  EXPECT_NEAR(r.speed_sd_mps, std::sqrt(var), 1e-12);
  EXPECT_NEAR(r.speed_sd_mps, 0.745356, 1e-6);  // sqrt(10/18)
  EXPECT_DOUBLE_EQ(r.max_decel_mps2, 1.0);
  EXPECT_EQ(r.reversals, 1);
  EXPECT_EQ(r.samples, 6);
  EXPECT_EQ(r.group, LimitGroup::kPassenger);
  EXPECT_DOUBLE_EQ(r.entry_time_s, 100);
}

TEST(StabilityTest, DeadBandNeitherCountsNorResets) {
  StabilityTracker t(kGroups, 0.1);
  // +0.5, −0.05, +0.5, −0.5, +0.2, −0.09 → signs +, +, −, + → 2 reversals.
  const double a[] = {0.5, -0.05, 0.5, -0.5, 0.2, -0.09};
  for (int i = 0; i < 6; ++i)
    t.Observe(i, std::vector<VehicleSample>{V(1, acoustics::Category::k3, 20, a[i])});
  ASSERT_TRUE(t.Finish(1, true));
  EXPECT_EQ(t.records()[0].reversals, 2);
  EXPECT_DOUBLE_EQ(t.records()[0].max_decel_mps2, 0.5);
  EXPECT_DOUBLE_EQ(t.records()[0].speed_sd_mps, 0.0);
  EXPECT_EQ(t.records()[0].group, LimitGroup::kHgv);
}

TEST(StabilityTest, ClassMeansStaleTracksAndUnrecorded) {
  StabilityTracker t(kGroups);
  t.Observe(0, std::vector<VehicleSample>{
                   V(1, acoustics::Category::k1, 30, -2), V(2, acoustics::Category::k1, 30, -4),
                   V(3, acoustics::Category::k2, 20, -1), V(4, acoustics::Category::k1, 30, -9)});
  // Vehicle 4 vanishes (teleport): dropped; vehicle 3 finishes but is not recorded.
  t.Observe(1, std::vector<VehicleSample>{V(1, acoustics::Category::k1, 30, 0),
                                          V(2, acoustics::Category::k1, 30, 0),
                                          V(3, acoustics::Category::k2, 20, 0)});
  EXPECT_EQ(t.DropStale(), 1);
  EXPECT_TRUE(t.Finish(1, true));
  EXPECT_TRUE(t.Finish(2, true));
  EXPECT_TRUE(t.Finish(3, false));
  EXPECT_FALSE(t.Finish(4, true));
  const ClassStability car = t.Summary(LimitGroup::kPassenger);
  EXPECT_EQ(car.vehicles, 2);
  EXPECT_DOUBLE_EQ(car.max_decel_mps2, 3.0);
  EXPECT_EQ(t.Summary(LimitGroup::kHgv).vehicles, 0);
  EXPECT_EQ(t.open_tracks(), 0u);
}

}  // namespace
}  // namespace noisevsl::traffic
